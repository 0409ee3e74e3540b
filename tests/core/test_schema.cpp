// One description per options struct (core/schema.hpp): YAML, JSON, --set and the
// reference page from it, on a toy struct with every kind of field and on the lift options
// and the closed-loop problem described with it.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "test_files.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/schema.hpp"
#include "tactigrasp/experiments/closed_loop.hpp"
#include "tactigrasp/physics/lift_yaml.hpp"

namespace tg {
namespace {

enum class Colour { red, green };

struct Inner {
  int count = 3;
  double length = 0.25;  // m
};

struct Toy {
  bool flag = false;
  std::uint64_t seed = 7;
  double angle = 0.5;  // rad, entered in degrees
  double gap = 2e-3;   // m, entered in millimetres
  std::string name = "toy";
  std::string file;
  Colour colour = Colour::red;
  std::vector<std::string> tags;
  Eigen::VectorXd limits;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  Inner inner;
  std::vector<Inner> parts;
  std::pair<double, double> range{0.0, 1.0};  // m
};

const Schema<Inner>& inner_schema() {
  static const Schema<Inner> s = [] {
    Schema<Inner> d("inner", "A nested block.");
    d.field("count", &Inner::count, "how many");
    d.field("length", &Inner::length, unit::m, "how long");
    return d;
  }();
  return s;
}

const Schema<Toy>& toy_schema() {
  static const Schema<Toy> s = [] {
    Schema<Toy> d("Toy options", "Every kind of field.");
    d.field("flag", &Toy::flag, "a switch");
    d.field("seed", &Toy::seed, "a seed");
    d.field("angle_deg", &Toy::angle, unit::deg, "an angle");
    d.field("gap_mm", [](auto& t) -> auto& { return t.gap; }, unit::mm, "a gap | with a bar");
    d.field("name", &Toy::name, "a name");
    d.path("file", &Toy::file, "a file");
    d.choice("colour", &Toy::colour, {{"red", Colour::red}, {"green", Colour::green}}, "a colour");
    d.field("tags", &Toy::tags, "labels");
    d.field("limits", &Toy::limits, "numbers");
    d.field("axis", &Toy::axis, "a direction");
    d.block("inner", &Toy::inner, inner_schema(), "nested");
    d.list("parts", &Toy::parts, inner_schema(), "nested, many");
    d.custom(
        "range", "[lo, hi]", unit::m,
        [](Toy& t, const YamlNode& n, double k) {
          const auto v = n.as_numbers(2);
          if (v[0] > v[1]) n.fail("expected lo <= hi");
          t.range = {v[0] * k, v[1] * k};
        },
        [](const Toy& t, double k) { return std::vector<double>{t.range.first / k, t.range.second / k}; }, "an interval");
    d.renamed("title", "name");
    d.renamed("gap_in", "gap_mm", "millimetres, not inches");
    return d;
  }();
  return s;
}

YamlNode load(const std::string& name, const std::string& text) {
  const std::string path = test::temp_file("schema", name);
  std::ofstream(path) << text;
  return load_yaml_file(path);
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(Schema, ReadsYamlInItsUnitsAndRoundTripsThroughJson) {
  const YamlNode n = load("toy.yaml",
                          "flag: true\nseed: 18446744073709551615\nangle_deg: 90\ngap_mm: 3\nname: box\n"
                          "file: sub/x.txt\ncolour: green\ntags: [a, b]\nlimits: [1.5, 2]\n"
                          "inner: {count: 4}\n");
  Toy t;
  toy_schema().read(n, t);
  EXPECT_TRUE(t.flag);
  EXPECT_EQ(t.seed, 18446744073709551615ull);
  EXPECT_DOUBLE_EQ(t.angle, M_PI / 2);
  EXPECT_DOUBLE_EQ(t.gap, 3e-3);
  EXPECT_EQ(t.name, "box");
  EXPECT_EQ(t.file, (std::filesystem::path(n.file()).parent_path() / "sub/x.txt").string());
  EXPECT_EQ(t.colour, Colour::green);
  EXPECT_EQ(t.tags, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(t.limits.size(), 2);
  EXPECT_EQ(t.limits[0], 1.5);
  EXPECT_EQ(t.inner.count, 4);
  EXPECT_EQ(t.inner.length, 0.25);  // absent: kept
  toy_schema().read(load("null.yaml", "name:\ninner: {count: ~}\n"), t);
  EXPECT_EQ(t.name, "box");  // null: kept, as absent
  EXPECT_EQ(t.inner.count, 4);

  const nlohmann::json j = toy_schema().to_json(t);
  EXPECT_EQ(j.at("angle_deg"), 90.0);  // one key everywhere, in the key's unit
  EXPECT_EQ(j.at("gap_mm"), 3.0);
  EXPECT_EQ(j.at("colour"), "green");
  EXPECT_EQ(j.at("inner").at("count"), 4);
  EXPECT_EQ(j.size(), toy_schema().keys().size());
  Toy back;
  toy_schema().from_json(j, back);
  EXPECT_EQ(toy_schema().to_json(back), j);
  EXPECT_EQ(back.angle, t.angle);
  EXPECT_EQ(back.gap, t.gap);
  EXPECT_EQ(back.file, t.file);
  EXPECT_EQ(back.seed, t.seed);
}

TEST(Schema, LengthsAndAnglesTakeEitherSpelling) {
  Toy t;
  toy_schema().read(load("si.yaml", "angle: 0.25\ngap: 0.004\ninner: {length_mm: 120}\nrange_mm: [10, 20]\n"), t);
  EXPECT_EQ(t.angle, 0.25);
  EXPECT_EQ(t.gap, 0.004);
  EXPECT_DOUBLE_EQ(t.inner.length, 0.12);
  EXPECT_DOUBLE_EQ(t.range.first, 0.01);
  EXPECT_DOUBLE_EQ(t.range.second, 0.02);
  const nlohmann::json j = toy_schema().to_json(t);  // written in the declared spelling
  EXPECT_DOUBLE_EQ(j.at("gap_mm").get<double>(), 4.0);
  EXPECT_FALSE(j.contains("gap"));
  EXPECT_EQ(j.at("range"), nlohmann::json({0.01, 0.02}));
  toy_schema().set(t, "inner.length_mm=5");
  toy_schema().set(t, "angle=1");
  EXPECT_DOUBLE_EQ(t.inner.length, 0.005);
  EXPECT_EQ(t.angle, 1.0);
  const std::string both = error_of([&] { toy_schema().read(load("both.yaml", "gap_mm: 1\ngap: 0.001\n"), t); });
  EXPECT_NE(both.find("both.yaml:2: field 'gap': give 'gap_mm' or 'gap', not both"), std::string::npos) << both;
  const std::string bad = error_of([&] { toy_schema().read(load("range.yaml", "range: [2, 1]\n"), t); });
  EXPECT_NE(bad.find("range.yaml:1: field 'range': expected lo <= hi"), std::string::npos) << bad;
  // A unit's suffix is part of its key.
  EXPECT_NE(error_of([] {
              Schema<Toy> d("bad", "");
              d.field("angle", &Toy::angle, unit::deg, "");
            }).find("must end in _deg"),
            std::string::npos);
}

TEST(Schema, RenamedKeysNameTheirNewKey) {
  Toy t;
  const std::string e = error_of([&] { toy_schema().read(load("old.yaml", "flag: true\ntitle: box\n"), t); });
  EXPECT_NE(e.find("old.yaml:2: field 'title': 'title' is now 'name'"), std::string::npos) << e;
  const std::string how = error_of([&] { toy_schema().read(load("old2.yaml", "gap_in: 1\n"), t); });
  EXPECT_NE(how.find("'gap_in' is now 'gap_mm' (millimetres, not inches)"), std::string::npos) << how;
  EXPECT_FALSE(t.flag);  // nothing read from a file that fails
}

TEST(Schema, ListsOfBlocksAndDirections) {
  Toy t;
  t.parts.resize(5);
  toy_schema().read(load("list.yaml", "axis: [0, 0, 1]\nparts:\n  - {count: 1}\n  - {length: 2}\n"), t);
  EXPECT_EQ(t.axis, Eigen::Vector3d::UnitZ());
  ASSERT_EQ(t.parts.size(), 2u);  // the file's list replaces the default one
  EXPECT_EQ(t.parts[0].count, 1);
  EXPECT_EQ(t.parts[0].length, 0.25);  // each element starts from its defaults
  EXPECT_EQ(t.parts[1].count, 3);
  EXPECT_EQ(t.parts[1].length, 2.0);
  const nlohmann::json j = toy_schema().to_json(t);
  EXPECT_EQ(j.at("parts").size(), 2u);
  EXPECT_EQ(j.at("axis"), nlohmann::json({0.0, 0.0, 1.0}));
  Toy back;
  toy_schema().from_json(j, back);
  EXPECT_EQ(toy_schema().to_json(back), j);
  for (const char* text : {"parts: {count: 1}\n", "parts: [{cnt: 1}]\n", "axis: [1, 0]\n"}) {
    const std::string e = error_of([&] { toy_schema().read(load("badlist.yaml", text), t); });
    EXPECT_NE(e.find("badlist.yaml:1:"), std::string::npos) << text << " -> " << e;
  }
}

TEST(Schema, UnknownKeysAreRejectedWithTheValidOnes) {
  const YamlNode n = load("unknown.yaml", "flag: true\ninner:\n  count: 2\n  lenght: 1\n");
  const std::string e = error_of([&] {
    Toy t;
    toy_schema().read(n, t);
  });
  EXPECT_NE(e.find("unknown.yaml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("'inner'"), std::string::npos) << e;
  EXPECT_NE(e.find("'lenght'"), std::string::npos) << e;
  EXPECT_NE(e.find("count, length"), std::string::npos) << e;
}

TEST(Schema, TypeErrorsNameFileLineAndFieldPath) {
  struct Case {
    const char* text;
    const char* where;
  };
  for (const Case& c : {Case{"flag: true\ninner: {count: 2.5}\n", "types.yaml:2: field 'inner.count': expected an integer"},
                        Case{"angle_deg: .nan\n", "types.yaml:1: field 'angle_deg': expected a finite number"},
                        Case{"colour: blue\n", "types.yaml:1: field 'colour': expected one of: red, green, got 'blue'"},
                        Case{"flag: maybe\n", "types.yaml:1: field 'flag': expected true or false"},
                        Case{"seed: -1\n", "types.yaml:1: field 'seed': expected an integer"},
                        Case{"inner: 3\n", "types.yaml:1: field 'inner': expected a map"},
                        Case{"limits: [1, x]\n", "types.yaml:1: field 'limits[1]': expected a finite number"}}) {
    const YamlNode n = load("types.yaml", c.text);
    const std::string e = error_of([&] {
      Toy t;
      toy_schema().read(n, t);
    });
    EXPECT_NE(e.find(c.where), std::string::npos) << c.text << " -> " << e;
  }
}

TEST(Schema, SetOverridesDottedKeysWithTheSameParsing) {
  Toy t;
  toy_schema().set(t, "inner.count=9");
  toy_schema().set(t, "angle_deg=45");
  toy_schema().set(t, "tags=[x, y, z]");
  toy_schema().set(t, "name=a=b");  // the first '=' splits
  EXPECT_EQ(t.inner.count, 9);
  EXPECT_DOUBLE_EQ(t.angle, M_PI / 4);
  EXPECT_EQ(t.tags.size(), 3u);
  EXPECT_EQ(t.name, "a=b");
  const std::string unknown = error_of([&] { toy_schema().set(t, "inner.colour=red"); });
  EXPECT_NE(unknown.find("unknown key 'inner.colour'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("inner.count, inner.length"), std::string::npos) << unknown;
  const std::string top = error_of([&] { toy_schema().set(t, "flagg=true"); });
  EXPECT_NE(top.find("'flagg'"), std::string::npos) << top;
  EXPECT_NE(top.find("inner.length"), std::string::npos) << top;  // every key, dotted
  const std::string type = error_of([&] { toy_schema().set(t, "inner.count=many"); });
  EXPECT_NE(type.find("--set: field 'inner.count': expected an integer, got 'many'"), std::string::npos) << type;
  EXPECT_NE(error_of([&] { toy_schema().set(t, "flag"); }).find("expected key=value"), std::string::npos);
  EXPECT_NE(error_of([&] { toy_schema().set(t, "name.x=1"); }).find("unknown key 'name.x'"), std::string::npos);
  EXPECT_EQ(t.inner.count, 9);  // failed overrides leave the struct as it was
}

// The default column of the reference page, by key.
std::map<std::string, nlohmann::json> markdown_defaults(const std::string& page) {
  std::map<std::string, nlohmann::json> out;
  std::istringstream in(page);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::size_t pos = 1;
    while (pos < line.size()) {
      std::size_t bar = pos;
      while (bar < line.size() && !(line[bar] == '|' && line[bar - 1] != '\\')) ++bar;
      cells.push_back(line.substr(pos + 1, bar - pos - 2));
      pos = bar + 1;
    }
    const std::string key = cells.at(0).substr(1, cells.at(0).size() - 2);
    const std::string def = cells.at(3);
    if (!def.empty()) out[key] = nlohmann::json::parse(def.substr(1, def.size() - 2));
  }
  return out;
}

// Every leaf of `j`, by dotted key.
void flatten(const nlohmann::json& j, const std::string& prefix, std::map<std::string, nlohmann::json>& out) {
  for (const auto& [k, v] : j.items()) {
    if (v.is_object()) flatten(v, prefix + k + ".", out);
    else out[prefix + k] = v;
  }
}

TEST(Schema, ReferencePageShowsTheStructDefaults) {
  const std::string page = toy_schema().markdown();
  EXPECT_EQ(page.rfind("# Toy options\n\nEvery kind of field.\n", 0), 0u) << page;
  EXPECT_NE(page.find("| `angle_deg` | number | deg (`angle`: rad) | `28.6478897565412` | an angle |"), std::string::npos)
      << page;
  EXPECT_NE(page.find("| `parts[].length` | number | m (`length_mm`: mm) | `0.25` | how long |"), std::string::npos)
      << page;
  EXPECT_NE(page.find("a gap \\| with a bar"), std::string::npos) << page;
  std::map<std::string, nlohmann::json> expected;
  flatten(toy_schema().to_json(Toy{}), "", expected);
  std::map<std::string, nlohmann::json> shown = markdown_defaults(page);
  // A list's element rows show the element's defaults.
  EXPECT_EQ(shown.at("parts[].count"), 3);
  shown.erase("parts[].count"), shown.erase("parts[].length");
  EXPECT_EQ(shown, expected);

  std::map<std::string, nlohmann::json> lift;
  flatten(physics::lift_options_schema().to_json(physics::LiftOptions{}), "", lift);
  EXPECT_EQ(markdown_defaults(physics::lift_options_schema().markdown()), lift);
  EXPECT_EQ(lift.at("shake_deg"), 60.0);
  EXPECT_EQ(lift.at("slip_distance_mm"), 2.0);
  EXPECT_EQ(lift.at("slip_angle_deg"), 2.0);
}

TEST(Schema, LiftOptionsRoundTripAndKeepTheirDefaults) {
  physics::LiftOptions o;
  physics::lift_options_schema().read(
      load("lift.yaml", "{shake_deg: 45, slip_distance_mm: 1.5, worm_lock: true, link_contacts: 3, seed: 12, "
                        "squeeze_limits: [0.5, 2], record_interval: 0.01}\n"),
      o);
  EXPECT_DOUBLE_EQ(o.shake_angle, M_PI / 4);
  EXPECT_DOUBLE_EQ(o.slip_distance, 1.5e-3);
  EXPECT_EQ(o.seed, 12u);
  EXPECT_EQ(o.squeeze_limits.size(), 2);
  const nlohmann::json j = physics::lift_options_schema().to_json(o);
  physics::LiftOptions back;
  physics::lift_options_schema().from_json(j, back);
  EXPECT_EQ(physics::lift_options_schema().to_json(back), j);
  EXPECT_EQ(back.shake_angle, o.shake_angle);
  EXPECT_EQ(back.slip_distance, o.slip_distance);
  EXPECT_TRUE(back.worm_lock);
  // The defaults in people's units read back as the same doubles.
  physics::LiftOptions d;
  physics::lift_options_schema().from_json(physics::lift_options_schema().to_json(physics::LiftOptions{}), d);
  EXPECT_EQ(d.shake_angle, physics::LiftOptions{}.shake_angle);
  EXPECT_EQ(d.slip_angle, physics::LiftOptions{}.slip_angle);
  EXPECT_EQ(d.slip_distance, physics::LiftOptions{}.slip_distance);
}

TEST(Schema, ClosedLoopProblemTakesOverrides) {
  const std::string p = test::temp_file("schema", "p.yaml");
  std::ofstream(p) << "trials: 5\nlift: {worm_lock: true}\nadjust: {k: 10}\n";
  const experiments::ClosedLoopSpec s =
      experiments::load_closed_loop_spec(p, {"trials=3", "lift.worm_lock=false", "adjust.t1=0.02", "mode=ground_truth"});
  EXPECT_EQ(s.trials, 3);
  EXPECT_FALSE(s.options.lift.worm_lock);
  EXPECT_EQ(s.options.adjust.k, 10);
  EXPECT_EQ(s.options.adjust.t1, 0.02);
  EXPECT_EQ(s.options.mode, pipeline::Mode::ground_truth);
  const std::string e = error_of([&] { experiments::load_closed_loop_spec(p, {"lift.worm_locks=true"}); });
  EXPECT_NE(e.find("unknown key 'lift.worm_locks'"), std::string::npos) << e;
  EXPECT_NE(e.find("lift.worm_lock,"), std::string::npos) << e;
  // Overrides are validated like the file.
  const std::string range = error_of([&] { experiments::load_closed_loop_spec(p, {"trials=0"}); });
  EXPECT_NE(range.find("trials"), std::string::npos) << range;
}

}  // namespace
}  // namespace tg
