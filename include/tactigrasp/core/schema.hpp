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
// One key everywhere (YAML, JSON, --set). Values are SI in the struct. Lengths and angles
// take either spelling of their key, the same way in every file: `standoff` in metres or
// `standoff_mm` in millimetres, `roll` in radians or `roll_deg` in degrees (not both). A
// field declared with a _deg / _mm key (unit::deg, unit::mm) is written that way; its SI
// spelling is the key without the suffix. A key that was renamed fails naming the new one.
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
//       d.list("runs", &Opts::runs, run_schema(), "one block per run");
//       d.renamed("budget", "max_evaluations");
//       return d;
//     }();
//     return s;
//   }
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <tuple>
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
/// The other spelling of a length or angle key and its unit's to_si: `x` (m) and `x_mm`,
/// `roll` (rad) and `roll_deg`; ("", 1) for other units. Throws when a key declared in
/// millimetres or degrees does not end in _mm / _deg.
std::pair<std::string, double> alias_of(const std::string& key, Unit u);
/// "mm" for "m" and back, "deg" for "rad" and back.
std::string other_unit(const std::string& symbol);
/// One row of a reference table; `default_value` null for a block.
std::string markdown_row(const std::string& key, const std::string& type, const std::string& unit,
                         const nlohmann::json* default_value, const std::string& doc);
}  // namespace schema_detail

/// The accessor of a block whose keys live in the struct itself: the file groups them
/// (`planner: {...}`), the struct does not. The block's schema describes the same struct.
inline constexpr auto same_struct = [](auto& s) -> auto& { return s; };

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
    /// Reads a value spelled in a unit of `to_si` SI units (the key's own, or the alias's).
    std::function<void(S&, const YamlNode&, double to_si)> read;
    std::function<nlohmann::json(const S&)> write;
    /// Blocks only: a --set below this key (rest: the key after "key.").
    std::function<void(S&, const std::string& rest, const std::string& value)> set_below;
    /// Blocks only: the nested table's rows, dotted under `prefix`, defaults from `s`.
    std::function<std::string(const S&, const std::string& prefix)> rows_below;
    std::function<std::vector<std::string>(const std::string& prefix)> keys_below;
    bool list = false;  ///< a list of blocks: its rows are dotted under key[]
    double to_si = 1.0;        ///< of the key's own spelling
    std::string alias;         ///< the other spelling of a length or angle ("" if none)
    double alias_to_si = 1.0;  ///< of the alias's spelling
  };

  Schema(std::string title, std::string summary) : title_(std::move(title)), summary_(std::move(summary)) {}

  /// A bool, int, uint64, string, list of strings or list of numbers (Eigen::VectorXd).
  template <class A>
  Schema& field(const std::string& key, A access, const std::string& doc) {
    using V = Value<A>;
    static_assert(!std::is_same_v<V, double>, "a number needs its Unit");
    Field f = make_field(key, "", "", doc);
    if constexpr (std::is_same_v<V, bool>) {
      f.type = "bool";
      f.read = [access](S& s, const YamlNode& n, double) { get(access, s) = n.as<bool>(); };
    } else if constexpr (std::is_same_v<V, int>) {
      f.type = "int";
      f.read = [access](S& s, const YamlNode& n, double) { get(access, s) = n.as<int>("an integer"); };
    } else if constexpr (std::is_same_v<V, std::uint64_t>) {
      f.type = "uint64";
      f.read = [access](S& s, const YamlNode& n, double) { get(access, s) = n.as<std::uint64_t>("an integer"); };
    } else if constexpr (std::is_same_v<V, std::string>) {
      f.type = "string";
      f.read = [access](S& s, const YamlNode& n, double) { get(access, s) = n.as<std::string>(); };
    } else if constexpr (std::is_same_v<V, std::vector<std::string>>) {
      f.type = "list of strings";
      f.read = [access](S& s, const YamlNode& n, double) {
        get(access, s) = n.as<std::vector<std::string>>("a list of strings");
      };
    } else if constexpr (std::is_same_v<V, Eigen::Vector3d>) {
      f.type = "3 numbers";
      f.read = [access](S& s, const YamlNode& n, double) {
        const std::vector<double> v = n.as_numbers(3);
        get(access, s) = Eigen::Vector3d(v[0], v[1], v[2]);
      };
      f.write = [access](const S& s) {
        const Eigen::Vector3d& v = get(access, s);
        return nlohmann::json({v.x(), v.y(), v.z()});
      };
    } else if constexpr (std::is_same_v<V, Eigen::VectorXd>) {
      f.type = "list of numbers";
      f.read = [access](S& s, const YamlNode& n, double) {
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
    Field f = make_field(key, "number", u.symbol, doc);
    f.read = [access](S& s, const YamlNode& n, double k) { get(access, s) = n.as_finite() * k; };
    const double k = u.to_si;
    if (k == 1.0)
      f.write = [access](const S& s) { return nlohmann::json(get(access, s)); };
    else
      f.write = [access, k](const S& s) { return schema_detail::person_unit_json(get(access, s) / k); };
    return add(std::move(f), u);
  }

  /// A field of any type read and written by the caller's functions: `read(s, node,
  /// to_si)` gets the factor of the spelling used (1 unless `u` is a length or angle),
  /// `write(s, to_si)` writes in the key's own unit. `type` is shown in the reference.
  template <class Read, class Write>
  Schema& custom(const std::string& key, const std::string& type, Unit u, Read read, Write write,
                 const std::string& doc) {
    Field f = make_field(key, type, u.symbol, doc);
    f.read = std::move(read);
    const double k = u.to_si;
    f.write = [write, k](const S& s) { return nlohmann::json(write(s, k)); };
    return add(std::move(f), u);
  }

  /// A file path: relative ones are taken against the folder of the file that names them.
  template <class A>
  Schema& path(const std::string& key, A access, const std::string& doc) {
    static_assert(std::is_same_v<Value<A>, std::string>, "a path is a string");
    Field f = make_field(key, "path", "", doc);
    f.read = [access](S& s, const YamlNode& n, double) { get(access, s) = schema_detail::path_relative_to(n); };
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
    Field f = make_field(key, "one of: " + schema_detail::join(list), "", doc);
    auto table = std::make_shared<const std::vector<std::pair<std::string, V>>>(std::move(names));
    f.read = [access, table, list](S& s, const YamlNode& n, double) {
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
    Field f = make_field(key, "block", "", doc);
    f.read = [access, n](S& s, const YamlNode& node, double) { n->read(node, get(access, s)); };
    f.write = [access, n](const S& s) { return n->to_json(get(access, s)); };
    f.set_below = [access, n, key](S& s, const std::string& rest, const std::string& value) {
      n->set_key(get(access, s), rest, value, key + ".");
    };
    f.rows_below = [access, n](const S& s, const std::string& prefix) { return n->rows(get(access, s), prefix); };
    f.keys_below = [n](const std::string& prefix) { return n->dotted_keys(prefix); };
    return add(std::move(f));
  }

  /// A list of nested structs (a YAML sequence of maps, a JSON array); element i is read
  /// over `start(s, i)` (by default a default-constructed element), so elements may take
  /// their defaults from fields described before the list. The reference shows the
  /// element's keys under `key[]`.
  template <class A, class Start = std::nullptr_t>
  Schema& list(const std::string& key, A access, const Schema<typename Value<A>::value_type>& nested,
               const std::string& doc, Start start = nullptr) {
    using E = typename Value<A>::value_type;
    const auto* n = &nested;
    Field f = make_field(key, "list of blocks", "", doc);
    f.read = [access, n, start](S& s, const YamlNode& node, double) {
      if (!node.is_sequence()) node.fail("expected a list of maps (" + n->title() + ")");
      std::vector<E> v;
      for (std::size_t i = 0; i < node.size(); ++i) {
        if constexpr (std::is_null_pointer_v<Start>) {
          (void)start;  // captured for the other branch
          v.emplace_back();
        }
        else v.push_back(start(static_cast<const S&>(s), i));
        n->read(node[i], v.back());
      }
      get(access, s) = std::move(v);
    };
    f.write = [access, n](const S& s) {
      nlohmann::json j = nlohmann::json::array();
      for (const E& e : get(access, s)) j.push_back(n->to_json(e));
      return j;
    };
    f.rows_below = [n](const S&, const std::string& prefix) { return n->rows(E{}, prefix); };
    f.list = true;
    return add(std::move(f));
  }

  /// A key this format no longer takes: reading it fails naming `now` (and `how`, e.g. a
  /// change of unit), so old files say what to write instead of being misread.
  Schema& renamed(const std::string& old_key, const std::string& now, const std::string& how = "") {
    renamed_.push_back({old_key, "'" + old_key + "' is now '" + now + "'" + (how.empty() ? "" : " (" + how + ")")});
    return *this;
  }

  /// Reads the map `node` into `s`, field by field in the order described (so a field may
  /// build on one described before it); keys absent (or null, `key:` alone) keep their value.
  void read(const YamlNode& node, S& s) const {
    if (!node.is_map()) node.fail("expected a map (" + title_ + ")");
    std::vector<std::string> allowed = keys();
    for (const Field& f : fields_)
      if (!f.alias.empty()) allowed.push_back(f.alias);
    for (const auto& [old_key, message] : renamed_) {
      if (node.has(old_key)) node[old_key].fail(message);
      allowed.push_back(old_key);
    }
    node.check_keys(allowed);
    for (const Field& f : fields_) {
      const bool own = node.has(f.key), other = !f.alias.empty() && node.has(f.alias);
      if (own && other) node[f.alias].fail("give '" + f.key + "' or '" + f.alias + "', not both");
      if (own) f.read(s, node[f.key], f.to_si);
      if (other) f.read(s, node[f.alias], f.alias_to_si);
    }
  }
  /// One key of the map (for files that take a few of S's keys among their own).
  void read_key(const std::string& key, const YamlNode& value, S& s) const {
    const Field* f = find(key);
    if (!f) value.fail("unknown key '" + key + "' (expected one of: " + schema_detail::join(keys()) + ")");
    f->read(s, value, key == f->key ? f->to_si : f->alias_to_si);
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
           "\n\nA length or an angle takes either spelling of its key (the unit column gives both): metres, "
           "or millimetres with `_mm`; radians, or degrees with `_deg`.\n"
           "\n| key | type | unit | default | description |\n|---|---|---|---|---|\n" + rows(S{}, "");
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
      f->read(s, schema_detail::set_value_node(prefix + key, value), head == f->key ? f->to_si : f->alias_to_si);
  }

  std::string rows(const S& defaults, const std::string& prefix) const {
    std::string out;
    for (const Field& f : fields_) {
      // A block's default is its rows'; a map's is not shown either.
      nlohmann::json def = !f.rows_below || f.list ? f.write(defaults) : nlohmann::json();
      const bool shown = !def.is_null() && !def.is_object();
      const std::string unit =
          f.alias.empty() ? f.unit : f.unit + " (`" + f.alias + "`: " + schema_detail::other_unit(f.unit) + ")";
      out += schema_detail::markdown_row(prefix + f.key, f.type, unit, shown ? &def : nullptr, f.doc);
      if (f.rows_below) out += f.rows_below(defaults, prefix + f.key + (f.list ? "[]." : "."));
    }
    return out;
  }

 private:
  static Field make_field(std::string key, std::string type, std::string unit, std::string doc) {
    Field f;
    f.key = std::move(key), f.type = std::move(type), f.unit = std::move(unit), f.doc = std::move(doc);
    return f;
  }
  // A length or an angle also takes the key's other spelling (schema_detail::alias_of).
  Schema& add(Field f, Unit u = unit::none) {
    f.to_si = u.to_si;
    std::tie(f.alias, f.alias_to_si) = schema_detail::alias_of(f.key, u);
    if (find(f.key) || (!f.alias.empty() && find(f.alias)))
      throw Error("schema " + title_ + ": key '" + f.key + "' described twice");
    fields_.push_back(std::move(f));
    return *this;
  }
  const Field* find(const std::string& key) const {
    for (const Field& f : fields_)
      if (f.key == key || (!f.alias.empty() && f.alias == key)) return &f;
    return nullptr;
  }

  std::string title_, summary_;
  std::vector<Field> fields_;
  std::vector<std::pair<std::string, std::string>> renamed_;  ///< old key, message
};

/// Reads the problem file `path` into a default S, applies `overrides` ("key=value",
/// Schema::set) and then S::validate() when S has one, its errors prefixed by the file: the
/// loader of every problem-file format.
template <class S>
S load_problem_file(const Schema<S>& schema, const std::string& path, const std::vector<std::string>& overrides = {}) {
  S s;
  schema.read(load_yaml_file(path), s);
  for (const std::string& o : overrides) schema.set(s, o);
  if constexpr (requires { s.validate(); }) {
    try {
      s.validate();
    } catch (const Error& e) {
      throw Error(path + ": " + e.what());
    }
  }
  return s;
}

}  // namespace tg
