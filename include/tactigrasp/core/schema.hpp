#pragma once
// One description per options struct. A Schema<S> lists S's fields once: key, type,
// unit, one-line doc (the default comes from a default-constructed S). From it come
//   read(node, s)       the YAML reader: keys absent keep their value, unknown keys fail
//                       naming the file, line and the valid keys (tg::YamlNode errors);
//   to_json(s)          every field under its key (results and checkpoints record all);
//   from_json(j, s)     the inverse, through the same per-type parsing as YAML;
//   set(s, "a.b=v")     a command-line override: a dotted key into nested blocks, the
//                       value parsed as YAML by the same per-type parsing;
//   markdown()          the reference page (key, type, unit, default, description).
// One key everywhere (YAML, JSON, --set). Values are SI in the struct; a field entered in
// degrees or millimetres has a key ending in _deg / _mm and a Unit that converts.
//
// Describing a struct (in the manner of Ceres' and Pinocchio's option tables); a schema is
// an immutable table built once, the first time it is asked for:
//   const Schema<Opts>& opts_schema() {
//     static const Schema<Opts> s = [] {
//       Schema<Opts> d("Opts", "What these options control.");
//       d.field("mu", &Opts::mu, unit::none, "Coulomb coefficient");
//       d.field("shake_deg", &Opts::shake_angle, unit::deg, "shake amplitude");
//       d.field("count", [](auto& o) -> auto& { return o.inner.count; }, "...");  // any accessor
//       d.choice("kind", &Opts::kind, {{"a", Kind::a}, {"b", Kind::b}}, "...");
//       d.block("lift", &Opts::lift, lift_schema(), "lift-test settings");
//       return d;
//     }();
//     return s;
//   }
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "tactigrasp/core/units.hpp"
#include "tactigrasp/core/yaml.hpp"

namespace tg {

/// The unit a key's value is written in; struct value = written value * to_si.
struct Unit {
  const char* symbol = "";  ///< as printed ("" for a pure number)
  double to_si = 1.0;
};
namespace unit {
inline constexpr Unit none{"", 1.0};
inline constexpr Unit m{"m", 1.0};
inline constexpr Unit rad{"rad", 1.0};
inline constexpr Unit N{"N", 1.0};
inline constexpr Unit N_m{"N m", 1.0};
inline constexpr Unit s{"s", 1.0};
inline constexpr Unit kg{"kg", 1.0};
/// Entered in degrees (keys end in _deg), radians in the struct.
inline constexpr Unit deg{"deg", kPi / 180.0};
/// Entered in millimetres (keys end in _mm), metres in the struct.
inline constexpr Unit mm{"mm", 1e-3};
}  // namespace unit

namespace schema_detail {
/// JSON of a value written in a person's unit: 15 significant digits, so that a
/// default of 60 deg is written 60 (not 59.99999999999999) and reads back as itself.
nlohmann::json person_unit_json(double value);
/// A path in a file, absolute against the file's folder (relative ones stay relative when
/// the value came from the command line).
std::string path_relative_to(const YamlNode& node);
/// The value of `--set key=value` as a node named "--set" at field path `key`.
YamlNode set_value_node(const std::string& key, const std::string& value);
/// A JSON document as a YAML node (JSON is read by the YAML per-type parsing).
YamlNode json_node(const nlohmann::json& j, const std::string& name);
std::string join(const std::vector<std::string>& keys);
/// One row of a reference table; `default_value` null for a block.
std::string markdown_row(const std::string& key, const std::string& type, const std::string& unit,
                         const nlohmann::json* default_value, const std::string& doc);
}  // namespace schema_detail

template <class S>
class Schema {
  // The field an accessor (a member pointer or a callable S& -> V&) designates, and its type.
  template <class A>
  static decltype(auto) get(const A& access, S& s) {
    if constexpr (std::is_member_object_pointer_v<A>) return (s.*access);
    else return access(s);
  }
  template <class A>
  static decltype(auto) get(const A& access, const S& s) {
    if constexpr (std::is_member_object_pointer_v<A>) return (s.*access);
    else return access(s);
  }
  template <class A>
  using Value = std::remove_cvref_t<decltype(get(std::declval<const A&>(), std::declval<S&>()))>;

 public:
  struct Field {
    std::string key, type, unit, doc;
    std::function<void(S&, const YamlNode&)> read;
    std::function<nlohmann::json(const S&)> write;
    /// Blocks only: a --set below this key (rest: the key after "key.").
    std::function<void(S&, const std::string& rest, const std::string& value)> set_below;
    /// Blocks only: the nested table's rows, dotted under `prefix`, defaults from `s`.
    std::function<std::string(const S&, const std::string& prefix)> rows_below;
    std::function<std::vector<std::string>(const std::string& prefix)> keys_below;
  };

  Schema(std::string title, std::string summary) : title_(std::move(title)), summary_(std::move(summary)) {}

  /// A bool, int, uint64, string, list of strings or list of numbers (Eigen::VectorXd).
  template <class A>
  Schema& field(const std::string& key, A access, const std::string& doc) {
    using V = Value<A>;
    static_assert(!std::is_same_v<V, double>, "a number needs its Unit");
    Field f{key, "", "", doc, {}, {}, {}, {}, {}};
    if constexpr (std::is_same_v<V, bool>) {
      f.type = "bool";
      f.read = [access](S& s, const YamlNode& n) { get(access, s) = n.as<bool>(); };
    } else if constexpr (std::is_same_v<V, int>) {
      f.type = "int";
      f.read = [access](S& s, const YamlNode& n) { get(access, s) = n.as<int>("an integer"); };
    } else if constexpr (std::is_same_v<V, std::uint64_t>) {
      f.type = "uint64";
      f.read = [access](S& s, const YamlNode& n) { get(access, s) = n.as<std::uint64_t>("an integer"); };
    } else if constexpr (std::is_same_v<V, std::string>) {
      f.type = "string";
      f.read = [access](S& s, const YamlNode& n) { get(access, s) = n.as<std::string>(); };
    } else if constexpr (std::is_same_v<V, std::vector<std::string>>) {
      f.type = "list of strings";
      f.read = [access](S& s, const YamlNode& n) {
        get(access, s) = n.as<std::vector<std::string>>("a list of strings");
      };
    } else if constexpr (std::is_same_v<V, Eigen::VectorXd>) {
      f.type = "list of numbers";
      f.read = [access](S& s, const YamlNode& n) {
        const std::vector<double> v = n.as_numbers();
        get(access, s) = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
      };
      f.write = [access](const S& s) {
        const Eigen::VectorXd& v = get(access, s);
        return nlohmann::json(std::vector<double>(v.data(), v.data() + v.size()));
      };
    } else {
      static_assert(sizeof(V) == 0, "unsupported field type");
    }
    if (!f.write) f.write = [access](const S& s) { return nlohmann::json(get(access, s)); };
    return add(std::move(f));
  }

  /// A finite number in `u` (SI in the struct).
  template <class A>
  Schema& field(const std::string& key, A access, Unit u, const std::string& doc) {
    static_assert(std::is_same_v<Value<A>, double>, "a Unit is for numbers");
    Field f{key, "number", u.symbol, doc, {}, {}, {}, {}, {}};
    const double k = u.to_si;
    f.read = [access, k](S& s, const YamlNode& n) { get(access, s) = n.as_finite() * k; };
    if (k == 1.0)
      f.write = [access](const S& s) { return nlohmann::json(get(access, s)); };
    else
      f.write = [access, k](const S& s) { return schema_detail::person_unit_json(get(access, s) / k); };
    return add(std::move(f));
  }

  /// A file path: relative ones are taken against the folder of the file that names them.
  template <class A>
  Schema& path(const std::string& key, A access, const std::string& doc) {
    static_assert(std::is_same_v<Value<A>, std::string>, "a path is a string");
    Field f{key, "path", "", doc, {}, {}, {}, {}, {}};
    f.read = [access](S& s, const YamlNode& n) { get(access, s) = schema_detail::path_relative_to(n); };
    f.write = [access](const S& s) { return nlohmann::json(get(access, s)); };
    return add(std::move(f));
  }

  /// An enum written by name.
  template <class A>
  Schema& choice(const std::string& key, A access, std::vector<std::pair<std::string, Value<A>>> names,
                 const std::string& doc) {
    using V = Value<A>;
    std::vector<std::string> list;
    for (const auto& [name, v] : names) list.push_back(name);
    Field f{key, "one of: " + schema_detail::join(list), "", doc, {}, {}, {}, {}, {}};
    auto table = std::make_shared<const std::vector<std::pair<std::string, V>>>(std::move(names));
    f.read = [access, table, list](S& s, const YamlNode& n) {
      const std::string name = n.as<std::string>("a name");
      for (const auto& [nm, v] : *table)
        if (nm == name) {
          get(access, s) = v;
          return;
        }
      n.fail("expected one of: " + schema_detail::join(list));
    };
    f.write = [access, table](const S& s) {
      for (const auto& [nm, v] : *table)
        if (v == get(access, s)) return nlohmann::json(nm);
      return nlohmann::json(nullptr);
    };
    return add(std::move(f));
  }

  /// A nested struct described by its own schema (a YAML map, a JSON object).
  template <class A>
  Schema& block(const std::string& key, A access, const Schema<Value<A>>& nested, const std::string& doc) {
    const auto* n = &nested;  // schemas are static: they outlive every use
    Field f{key, "block", "", doc, {}, {}, {}, {}, {}};
    f.read = [access, n](S& s, const YamlNode& node) { n->read(node, get(access, s)); };
    f.write = [access, n](const S& s) { return n->to_json(get(access, s)); };
    f.set_below = [access, n, key](S& s, const std::string& rest, const std::string& value) {
      n->set_key(get(access, s), rest, value, key + ".");
    };
    f.rows_below = [access, n](const S& s, const std::string& prefix) { return n->rows(get(access, s), prefix); };
    f.keys_below = [n](const std::string& prefix) { return n->dotted_keys(prefix); };
    return add(std::move(f));
  }

  /// Reads the map `node` into `s`; keys absent (or null, `key:` alone) keep their value.
  void read(const YamlNode& node, S& s) const {
    if (!node.is_map()) node.fail("expected a map (" + title_ + ")");
    node.check_keys(keys());
    for (const std::string& k : node.keys())
      if (node.has(k)) find(k)->read(s, node[k]);
  }
  /// One key of the map (for files that take a few of S's keys among their own).
  void read_key(const std::string& key, const YamlNode& value, S& s) const {
    const Field* f = find(key);
    if (!f) value.fail("unknown key '" + key + "' (expected one of: " + schema_detail::join(keys()) + ")");
    f->read(s, value);
  }
  nlohmann::json to_json(const S& s) const {
    nlohmann::json j = nlohmann::json::object();
    for (const Field& f : fields_) j[f.key] = f.write(s);
    return j;
  }
  /// Inverse of to_json (keys absent keep their value); `name` stands for the document.
  void from_json(const nlohmann::json& j, S& s, const std::string& name = "JSON") const {
    read(schema_detail::json_node(j, name), s);
  }
  /// `key=value`, key dotted into blocks (`lift.worm_lock=true`).
  void set(S& s, const std::string& assignment) const {
    const std::size_t eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
      throw Error("--set '" + assignment + "': expected key=value (keys: " + schema_detail::join(dotted_keys("")) +
                  ")");
    set_key(s, assignment.substr(0, eq), assignment.substr(eq + 1), "");
  }

  /// The reference page: title, summary and one table, nested blocks as dotted keys.
  std::string markdown() const {
    return "# " + title_ + "\n\n" + summary_ +
           "\n\n| key | type | unit | default | description |\n|---|---|---|---|---|\n" + rows(S{}, "");
  }

  const std::vector<Field>& fields() const { return fields_; }
  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (const Field& f : fields_) out.push_back(f.key);
    return out;
  }
  /// Every key, blocks' keys dotted under theirs.
  std::vector<std::string> dotted_keys(const std::string& prefix) const {
    std::vector<std::string> out;
    for (const Field& f : fields_) {
      if (f.keys_below) {
        for (auto& k : f.keys_below(prefix + f.key + ".")) out.push_back(std::move(k));
      } else {
        out.push_back(prefix + f.key);
      }
    }
    return out;
  }
  const std::string& title() const { return title_; }

  void set_key(S& s, const std::string& key, const std::string& value, const std::string& prefix) const {
    const std::size_t dot = key.find('.');
    const std::string head = key.substr(0, dot);
    const Field* f = find(head);
    if (!f || (dot != std::string::npos && !f->set_below))
      throw Error("--set: unknown key '" + prefix + key + "' (expected one of: " +
                  schema_detail::join(dotted_keys(prefix)) + ")");
    if (dot != std::string::npos)
      f->set_below(s, key.substr(dot + 1), value);
    else
      f->read(s, schema_detail::set_value_node(prefix + key, value));
  }

  std::string rows(const S& defaults, const std::string& prefix) const {
    std::string out;
    for (const Field& f : fields_) {
      const nlohmann::json def = f.rows_below ? nlohmann::json() : f.write(defaults);
      out += schema_detail::markdown_row(prefix + f.key, f.type, f.unit, f.rows_below ? nullptr : &def, f.doc);
      if (f.rows_below) out += f.rows_below(defaults, prefix + f.key + ".");
    }
    return out;
  }

 private:
  Schema& add(Field f) {
    if (find(f.key)) throw Error("schema " + title_ + ": key '" + f.key + "' described twice");
    fields_.push_back(std::move(f));
    return *this;
  }
  const Field* find(const std::string& key) const {
    for (const Field& f : fields_)
      if (f.key == key) return &f;
    return nullptr;
  }

  std::string title_, summary_;
  std::vector<Field> fields_;
};

}  // namespace tg
