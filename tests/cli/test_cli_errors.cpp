// End-to-end tests of the tactigrasp binary: bad input exits 2 with an "error:" line that
// names the file and the field or line; the main success paths give the expected JSON.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/run_command.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kBinary = TG_BINARY_DIR "/bin/tactigrasp";
const std::string kBarrett = TG_SOURCE_DIR "/models/hands/barrett_bh8_280";

struct RunResult {
  std::string command;  // for failure messages
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << p;
}

// A temporary directory per test, removed afterwards; the binary runs inside it.
class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(kBinary)) << kBinary << " is not built";
    std::string tmpl = (fs::temp_directory_path() / "tg_cli_test_XXXXXX").string();
    ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  fs::path file(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    write_text(p, text);
    return p;
  }

  RunResult run(const std::vector<std::string>& args) {
    // Appended piece by piece: GCC 12 gives a false -Wrestrict for "literal" + string&&.
    std::string cmd = "cd ";
    cmd += shell_quote(dir_.string());
    cmd += " && ";
    cmd += shell_quote(kBinary);
    for (const auto& a : args) {
      cmd += ' ';
      cmd += shell_quote(a);
    }
    cmd += " 2>";
    cmd += shell_quote((dir_ / "stderr.txt").string());
    const tg::test::CommandResult c = tg::test::run_command(cmd);
    if (c.exit_code == -1) ADD_FAILURE() << "popen failed: " << cmd;
    return {cmd, c.exit_code, c.out, read_text(dir_ / "stderr.txt")};
  }

  // A copy of the Barrett hand directory with `from` replaced by `to` in hand.yaml; `line`
  // receives the 1-based line of the replacement.
  fs::path copy_hand(const std::string& name) {
    const fs::path d = dir_ / name;
    fs::copy(kBarrett, d, fs::copy_options::recursive);
    return d;
  }

  fs::path broken_hand(const std::string& name, const std::string& from, const std::string& to,
                       int* line = nullptr) {
    const fs::path d = copy_hand(name);
    std::string yaml = read_text(d / "hand.yaml");
    const auto at = yaml.find(from);
    EXPECT_NE(at, std::string::npos) << "'" << from << "' not in hand.yaml";
    if (at == std::string::npos) return d;
    if (line) *line = 1 + static_cast<int>(std::count(yaml.begin(), yaml.begin() + at, '\n'));
    yaml.replace(at, from.size(), to);
    write_text(d / "hand.yaml", yaml);
    return d;
  }

  fs::path dir_;
};

// The last "error: ..." line of stderr, or "" when there is none.
std::string error_line(const std::string& err) {
  std::istringstream in(err);
  std::string line, found;
  while (std::getline(in, line))
    if (line.rfind("error: ", 0) == 0) found = line;
  return found;
}

// Bad input: exit code 2 and an error line containing every one of `needles`.
void expect_input_error(const RunResult& r, std::initializer_list<std::string> needles) {
  SCOPED_TRACE(r.command);
  EXPECT_EQ(r.exit_code, 2) << "stderr:\n" << r.err;
  const std::string e = error_line(r.err);
  ASSERT_FALSE(e.empty()) << "no 'error:' line in stderr:\n" << r.err;
  for (const auto& n : needles) EXPECT_NE(e.find(n), std::string::npos) << "'" << n << "' not in: " << e;
}

const char* kTetOff =
    "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

struct BadMesh {
  std::string name, text, detail;  // detail: extra text the error must contain ("" for none)
};

std::vector<BadMesh> bad_meshes() {
  std::string nan = kTetOff, bad_index = kTetOff;
  nan.replace(nan.find("1 0 0"), 5, "nan 0 0");
  bad_index.replace(bad_index.rfind("3 1 2 3"), 7, "3 1 2 7");
  return {
      {"empty.off", "", ""},
      {"empty.stl", "", ""},
      {"nan_vertex.off", nan, ""},
      {"bad_index.off", bad_index, ""},
      // Three triangles on the edge (0,1).
      {"non_manifold.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 -1 0\n3 0 1 2\n3 0 1 3\n3 0 1 4\n",
       "non-manifold edge"},
      {"tet.xyz", kTetOff, "'.xyz'"},
  };
}

// ---------------------------------------------------------------- meshes

TEST_F(Cli, MalformedMeshesAreInputErrorsNamingTheFile) {
  for (const auto& m : bad_meshes()) {
    SCOPED_TRACE(m.name);
    const std::string path = file(m.name, m.text).string();
    for (const auto& r : {run({"objects", "info", path}), run({"grasp", "--object", path})}) {
      if (m.detail.empty())
        expect_input_error(r, {path});
      else
        expect_input_error(r, {path, m.detail});
      EXPECT_TRUE(r.out.empty()) << r.out;
    }
  }
}

TEST_F(Cli, MissingMeshFileIsAnInputError) {
  const std::string path = (dir_ / "missing.off").string();
  expect_input_error(run({"objects", "info", path}), {path});
  expect_input_error(run({"grasp", "--object", path}), {path});
}

TEST_F(Cli, ValidTetrahedronIsAccepted) {
  // Control for the malformed cases: the same mesh, well formed, passes.
  const RunResult r = run({"objects", "info", file("tet.off", kTetOff).string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("closed"), true);
  EXPECT_NEAR(j.at("volume").get<double>(), 1.0 / 6.0, 1e-12);
}

TEST_F(Cli, CatalogListingMeasuresMeshEntriesWithoutDimensions) {
  file("tet.off", kTetOff);  // the unit corner tetrahedron: a 1 x 1 x 1 box
  const fs::path cat = file("cat.yaml", "objects:\n  - {name: tet, file: tet.off, scale_to: 0.05, mass_kg: 0.1}\n");
  const RunResult r = run({"objects", "info", "--catalog", cat.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j.size(), 1u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(j[0].at("dimensions")[k].get<double>(), 0.05, 1e-9) << k;
}

// ---------------------------------------------------------------- grasp files

TEST_F(Cli, BadGraspFilesNameTheFileFieldAndLine) {
  const std::string palm = "palm:\n  position: [0.2, 0, 0]\n";
  const std::string quat = "  orientation_xyzw: [0, 0, 0, 1]\n";
  struct Case {
    std::string name, text;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {"missing.yaml", palm + "dofs: [0, 0, 0, 0]\n", {"palm.orientation_xyzw"}},
      {"type.yaml", palm + quat + "dofs: [0, 0, 0, abc]\n", {":4:", "dofs[3]", "abc"}},
      {"type_list.yaml", "palm:\n  position: hello\n" + quat, {":2:", "palm.position"}},
      {"nan.yaml", "palm:\n  position: [0.2, .nan, 0]\n" + quat + "dofs: [0, 0, 0, 0]\n",
       {":2:", "palm.position[1]"}},
      {"dof_count.yaml", palm + quat + "dofs: [0, 0, 0]\n", {":4:", "dofs"}},
      {"syntax.yaml", "palm: [\n", {"invalid YAML"}},
      {"limits.yaml", palm + quat + "dofs: [0, 100, 0, 0]\n", {":4:", "'f1'", "limits"}},
      {"dof_name.yaml", palm + quat + "dofs: {f1: 0.1, bogus: 1}\n", {":4:", "dofs.bogus"}},
      {"zero_quat.yaml", palm + "  orientation_xyzw: [0, 0, 0, 0]\n", {":3:", "palm.orientation_xyzw"}},
      {"other_hand.yaml", "hand: parallel_jaw\n" + palm + quat, {":1:", "'hand'", "parallel_jaw"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = file(c.name, c.text).string();
    const RunResult r = run({"grasp", "--object", "cylinder", "--grasp", path});
    expect_input_error(r, {path});
    const std::string e = error_line(r.err);
    for (const auto& n : c.needles) EXPECT_NE(e.find(n), std::string::npos) << "'" << n << "' not in: " << e;
  }
  const std::string missing = (dir_ / "nope.yaml").string();
  expect_input_error(run({"grasp", "--object", "cylinder", "--grasp", missing}), {missing});
}

// ---------------------------------------------------------------- hands

TEST_F(Cli, BadHandDirectoriesNameTheFileAndField) {
  const fs::path no_yaml = dir_ / "no_yaml";
  fs::create_directory(no_yaml);
  fs::copy(kBarrett + "/barrett_bh8_280.urdf", no_yaml);
  expect_input_error(run({"hand", "info", "--hand", no_yaml.string()}), {(no_yaml / "hand.yaml").string()});

  const fs::path no_urdf = dir_ / "no_urdf";
  fs::create_directory(no_urdf);
  fs::copy(kBarrett + "/hand.yaml", no_urdf);
  expect_input_error(run({"hand", "info", "--hand", no_urdf.string()}),
                     {(no_urdf / "hand.yaml").string(), "'urdf'", "barrett_bh8_280.urdf"});

  int line = 0;
  const fs::path bad_number =
      broken_hand("bad_number", "breakaway_torque: 0.5", "breakaway_torque: abc", &line);
  expect_input_error(run({"hand", "info", "--hand", bad_number.string()}),
                     {(bad_number / "hand.yaml").string() + ":" + std::to_string(line) + ":",
                      "dofs[1].breakaway_torque", "abc"});

  const fs::path bad_joint = broken_hand("bad_joint", "joint: f2_proximal_joint", "joint: nosuch_joint", &line);
  expect_input_error(run({"hand", "info", "--hand", bad_joint.string()}),
                     {(bad_joint / "hand.yaml").string() + ":" + std::to_string(line) + ":", "dofs[2].joint",
                      "nosuch_joint"});

  const fs::path no_field = broken_hand("no_field", "palm_link: palm\n", "");
  expect_input_error(run({"hand", "info", "--hand", no_field.string()}),
                     {(no_field / "hand.yaml").string(), "missing field 'palm_link'"});

  const fs::path typo = broken_hand("typo", "palm_link:", "palm_lnik:");
  expect_input_error(run({"hand", "info", "--hand", typo.string()}),
                     {(typo / "hand.yaml").string() + ":", "unknown field 'palm_lnik'"});

  const fs::path bad_yaml = broken_hand("bad_yaml", "approach_direction: [0, 0, 1]", "approach_direction: [0, 0, 1");
  expect_input_error(run({"hand", "info", "--hand", bad_yaml.string()}),
                     {(bad_yaml / "hand.yaml").string() + ":", "invalid YAML"});

  const fs::path bad_urdf = copy_hand("bad_urdf");
  write_text(bad_urdf / "barrett_bh8_280.urdf", "<robot");
  expect_input_error(run({"hand", "info", "--hand", bad_urdf.string()}),
                     {(bad_urdf / "barrett_bh8_280.urdf").string()});
}

TEST_F(Cli, BadDofsForForwardKinematics) {
  struct Case {
    std::string dofs;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {"0,0,0", {"expected 4", "got 3"}},
      {"0,0,0,0,0", {"expected 4", "got 5"}},
      {"0,a,0,0", {"f1", "'a'"}},
      {"0,0,0,3x", {"f3", "'3x'"}},
      {"0,,0,0", {"f1"}},
      {"0,nan,0,0", {"f1", "nan"}},
      {"0,0,inf,0", {"f2", "inf"}},
      {"0,100,0,0", {"f1", "limits"}},
      {"-10,0,0,0", {"spread", "limits"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.dofs);
    const RunResult r = run({"hand", "fk", "--hand", kBarrett, "--dofs", c.dofs, "--json"});
    expect_input_error(r, {"--dofs"});
    const std::string e = error_line(r.err);
    for (const auto& n : c.needles) EXPECT_NE(e.find(n), std::string::npos) << "'" << n << "' not in: " << e;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

// ---------------------------------------------------------------- wrench files

TEST_F(Cli, BadWrenchFilesNameTheLine) {
  struct Case {
    std::string name, text, needle;
  };
  const std::vector<Case> cases = {
      {"five.txt", "1 0 0 0 0 0\n1 0 0 0 0\n", ":2:"},
      {"seven.txt", "1 0 0 0 0 0 0\n", ":1:"},
      {"word.txt", "1 0 0 0 0 0\n0 1 0 0 x 0\n", ":2:"},
      {"nan.txt", "# comment\n1 0 0 0 0 0\nnan 0 0 0 0 0\n", ":3:"},
      {"inf.txt", "1 0 0 0 0 0\n0 1 0 0 -inf 0\n", ":2:"},
      {"empty.txt", "", "no wrenches"},
      {"comments.txt", "# nothing here\n\n", "no wrenches"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = file(c.name, c.text).string();
    expect_input_error(run({"wrench-quality", path}), {path, c.needle});
  }
  // The bad file is named even when it follows a good one.
  const std::string good = file("good.txt", "1 0 0 0 0 0\n-1 0 0 0 0 0\n").string();
  const std::string bad = (dir_ / "nan.txt").string();
  expect_input_error(run({"wrench-quality", good, bad, "--json"}), {bad + ":3:"});
  expect_input_error(run({"wrench-quality", (dir_ / "absent.txt").string()}), {"absent.txt"});
}

// ---------------------------------------------------------------- lift

TEST_F(Cli, LiftBadInputFailsBeforeSimulating) {
  const std::string nan_grasp =
      file("nan.yaml", "palm:\n  position: [0.2, .nan, 0]\n  orientation_xyzw: [0, 0, 0, 1]\n").string();
  const std::string lift = "lift", hand = "--hand", object = "--object", dir = "--approach-dir";
  expect_input_error(run({lift, hand, kBarrett, object, "cylinder", "--grasp", nan_grasp}),
                     {nan_grasp + ":2:", "palm.position[1]"});
  expect_input_error(run({lift, hand, kBarrett, object, "cylinder", dir, "1,0"}), {"--approach-dir"});
  expect_input_error(run({lift, hand, kBarrett, object, "cylinder", dir, "1,0,0", "--squeeze-torque", "-5"}),
                     {"squeeze_torque"});
  expect_input_error(run({lift, hand, kBarrett, object, "cylinder", dir, "1,0,0", "--lift-height", "nan"}),
                     {"lift_height"});
  const std::string spec =
      file("spec.yaml", "hand: " + kBarrett + "\nruns:\n  - {object: cylinder, approach_dir: [1, 0]}\n").string();
  expect_input_error(run({"lift-batch", "--spec", spec, "--jobs", "1"}), {spec + ":3:", "runs[0].approach_dir"});
  const std::string typo =
      file("typo.yaml", "hand: " + kBarrett + "\nruns:\n  - {object: cylinder, direction: [1, 0, 0]}\n").string();
  expect_input_error(run({"lift-batch", "--spec", typo, "--jobs", "1"}), {typo + ":3:", "direction"});
}

// Every command that reads a problem file takes --set on any of its keys, with the file's
// parsing and checks.
TEST_F(Cli, EverySpecCommandTakesSetOverrides) {
  const std::string root = std::string(TG_SOURCE_DIR) + "/problems/";
  const std::string out = file("out", "").string();
  struct Case {
    std::vector<std::string> args;
    std::string set, message;
  };
  for (const Case& c : {
           Case{{"experience", "build", "--spec", root + "paper/experience.yaml", "--out", out}, "planner.starts=0",
                "planner.starts"},
           Case{{"experiment", "adjust", "--spec", root + "paper/simulation.yaml"}, "trials=0", "trials"},
           Case{{"experiment", "patches", "--spec", root + "paper/patches.yaml"}, "pose_error.x=-1", "pose_error"},
           Case{{"dataset", "generate", "--spec", root + "stability/dataset.yaml", "--out", out},
                "sampling.roll_deg=[1, 0]", "sampling.roll_deg"},
           Case{{"bench", "planners", "--spec", root + "planning/convergence.yaml", "--out", out}, "repeats=0",
                "repeats"},
           Case{{"lift-batch", "--spec", root + "physics/lift_fidelity.yaml"}, "runs=[]", "runs"},
           Case{{"run", root + "paper/pipeline.yaml"}, "trials=0", "trials"}}) {
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"--set", c.set});
    const RunResult bad = run(args);
    EXPECT_EQ(bad.exit_code, 2) << c.set << ": " << bad.err;
    EXPECT_NE(bad.err.find(c.message), std::string::npos) << c.set << ": " << bad.err;
    args.back() = "no_such_key=1";
    const RunResult unknown = run(args);
    EXPECT_EQ(unknown.exit_code, 2);
    EXPECT_NE(unknown.err.find("unknown key 'no_such_key'"), std::string::npos) << unknown.err;
  }
}

// Values outside their range must be rejected like everywhere else, not silently replaced
// by a default or simulated.
TEST_F(Cli, OutOfRangeOptionValuesAreRejected) {
  // The library names the request's field (sim::GraspRequest::spread, flag --spread).
  expect_input_error(run({"grasp", "--object", "cylinder", "--spread", "nan"}), {"spread"});
  const std::string lift = "lift", hand = "--hand", object = "--object";
  expect_input_error(run({lift, hand, kBarrett, object, "cylinder", "--spread", "7"}), {"spread", "outside"});
  expect_input_error(run({lift, hand, kBarrett, object, "cylinder", "--mu", "-1"}), {"mu"});
  expect_input_error(run({lift, hand, kBarrett, object, "cylinder", "--mu", "nan"}), {"mu"});
  // Re-planning from experience: a failed grasp to start from, at least one neighbour.
  const std::string g = file("g.yaml", "").string();
  expect_input_error(run({"plan", object, "box", "--experience", g}), {"--experience", "--from-grasp"});
  expect_input_error(run({"plan", object, "box", "--experience", g, "--from-grasp", g, "--k-starts", "0"}),
                     {"--k-starts"});
  expect_input_error(run({"plan", object, "box", "--from-grasp", g, "--k-starts", "2"}), {"--k-starts"});
  // The stable share of the re-weighted figures is a share strictly between 0 and 1.
  const std::string db = file("none.sqlite", "").string();
  for (const char* w : {"0", "1", "nan"}) {
    expect_input_error(run({"stability", "eval", "--data", db, "--stable-share", w}), {"--stable-share"});
    expect_input_error(run({"stability", "train", "--data", db, "--out", file("m", "").string(), "--stable-share", w}),
                       {"--stable-share"});
  }
}

// ---------------------------------------------------------------- command line

TEST_F(Cli, UnknownSubcommandAndOptionExit2) {
  expect_input_error(run({"frobnicate"}), {});
  expect_input_error(run({}), {});
  expect_input_error(run({"hand", "info", "--hand", kBarrett, "--bogus"}), {"--bogus"});
  expect_input_error(run({"grasp", "--object", "cylinder", "--no-such-option"}), {"--no-such-option"});
  expect_input_error(run({"grasp"}), {"--object"});
  expect_input_error(run({"grasp", "--object", "cylinder", "--approach-dir", "1,0"}), {"--approach-dir"});
  expect_input_error(run({"grasp", "--object", "cylinder", "--approach-dir", "0,0,0"}), {"--approach-dir"});
  expect_input_error(run({"grasp", "--object", "no_such_object"}), {"no_such_object", "cylinder"});
}

// ---------------------------------------------------------------- success paths

TEST_F(Cli, ForwardKinematicsJson) {
  const RunResult r = run({"hand", "fk", "--hand", kBarrett, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j.at("tactile_cells").size(), 96u);
  EXPECT_EQ(j.at("joints").size(), 8u);
  EXPECT_EQ(j.at("dofs").size(), 4u);
  std::set<int> indices;
  for (const auto& c : j.at("tactile_cells")) {
    indices.insert(c.at("index").get<int>());
    const auto n = c.at("normal").get<std::vector<double>>();
    ASSERT_EQ(n.size(), 3u);
    EXPECT_NEAR(std::hypot(n[0], n[1], n[2]), 1.0, 1e-9);
  }
  EXPECT_EQ(indices.size(), 96u);
  EXPECT_EQ(*indices.begin(), 0);
  EXPECT_EQ(*indices.rbegin(), 95);

  // Flexing f1 moves f1's cells and no palm cell.
  const RunResult bent = run({"hand", "fk", "--hand", kBarrett, "--dofs", "0,1,0,0", "--json"});
  ASSERT_EQ(bent.exit_code, 0) << bent.err;
  const json b = json::parse(bent.out);
  ASSERT_EQ(b.at("tactile_cells").size(), 96u);
  int palm_cells = 0, f1_cells = 0;
  for (size_t i = 0; i < 96; ++i) {
    const auto& c0 = j["tactile_cells"][i];
    const auto p0 = c0.at("centre").get<std::vector<double>>();
    const auto p1 = b["tactile_cells"][i].at("centre").get<std::vector<double>>();
    const double moved = std::hypot(p0[0] - p1[0], p0[1] - p1[1], p0[2] - p1[2]);
    if (c0.at("pad") == "palm") {
      ++palm_cells;
      EXPECT_LT(moved, 1e-12) << "palm cell " << i;
    } else if (c0.at("pad") == "f1") {
      ++f1_cells;
      EXPECT_GT(moved, 1e-3) << "f1 cell " << i;
    }
  }
  EXPECT_EQ(palm_cells, 24);
  EXPECT_EQ(f1_cells, 24);
}

TEST_F(Cli, GraspCylinderFromSide) {
  const RunResult info = run({"objects", "info", "cylinder", "--json"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const json o = json::parse(info.out);
  const auto lo = o.at("bbox_min").get<std::vector<double>>();
  const auto hi = o.at("bbox_max").get<std::vector<double>>();

  const RunResult r = run({"grasp", "--object", "cylinder", "--approach-dir", "1,0,0", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("status"), "ok") << j.at("message");
  ASSERT_FALSE(j.at("contacts").empty());
  const double tol = 1e-3;  // contacts lie within the contact gap of the surface
  bool palm_contact = false;
  for (const auto& c : j.at("contacts")) {
    const auto p = c.at("point").get<std::vector<double>>();
    ASSERT_EQ(p.size(), 3u);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(p[k], lo[k] - tol) << c.dump();
      EXPECT_LE(p[k], hi[k] + tol) << c.dump();
    }
    // The palm comes from +x, so it touches the +x side.
    if (c.at("link") == "palm") {
      palm_contact = true;
      EXPECT_GT(p[0], 0.0) << c.dump();
    }
  }
  EXPECT_TRUE(palm_contact);
}

TEST_F(Cli, WrenchQualityOfHypercubeAndCrossPolytope) {
  // The 64 vertices of [-1, 1]^6: the inscribed ball has radius 1, the volume is 2^6.
  std::string cube;
  for (int v = 0; v < 64; ++v) {
    for (int k = 0; k < 6; ++k) cube += (v >> k & 1) ? "1 " : "-1 ";
    cube += "\n";
  }
  // The 12 points +-e_i: facet distance 1/sqrt(6), volume 2^6 / 6!.
  std::string cross;
  for (int k = 0; k < 6; ++k)
    for (int s : {1, -1}) {
      for (int i = 0; i < 6; ++i) cross += i == k ? std::to_string(s) + " " : "0 ";
      cross += "\n";
    }
  const std::string cube_path = file("cube.txt", cube).string();
  const std::string cross_path = file("cross.txt", cross).string();
  const RunResult r = run({"wrench-quality", cube_path, cross_path, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0].at("status"), "ok");
  EXPECT_EQ(j[0].at("points"), 64);
  EXPECT_NEAR(j[0].at("epsilon").get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j[0].at("volume").get<double>(), 64.0, 1e-9);
  EXPECT_EQ(j[1].at("points"), 12);
  EXPECT_NEAR(j[1].at("epsilon").get<double>(), 1.0 / std::sqrt(6.0), 1e-9);
  EXPECT_NEAR(j[1].at("volume").get<double>(), 64.0 / 720.0, 1e-9);
}

TEST_F(Cli, CatalogListsNineObjects) {
  const RunResult r = run({"objects", "info", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  std::set<std::string> names;
  for (const auto& o : j) {
    names.insert(o.at("name").get<std::string>());
    EXPECT_TRUE(fs::exists(o.at("file").get<std::string>())) << o.dump();
  }
  const std::set<std::string> expected = {"snapple_bottle", "box", "detergent_bottle", "cup",   "rock",
                                          "mug",            "wine_glass", "cylinder",     "sphere"};
  EXPECT_EQ(j.size(), 9u);
  EXPECT_EQ(names, expected);
}

TEST_F(Cli, DemoRuns) {
  const RunResult r = run({"demo"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("snapple_bottle"), std::string::npos) << r.out;
  EXPECT_TRUE(error_line(r.err).empty()) << r.err;
}

}  // namespace

TEST_F(Cli, ViewInputsThatAreWrongNameTheFileAndField) {
  expect_input_error(run({"view", "plan", file("p.json", "{\"best\": 3}").string(), "--object", "box", "--out", "x.html"}),
                     {"p.json", "field 'best'"});
  expect_input_error(run({"view", "plan", file("q.json", "{\"best\": [{\"palm\": {}}]}").string(), "--object", "box",
                          "--out", "x.html"}),
                     {"q.json: best[0]", "'dofs'"});
  expect_input_error(run({"view", "lift", file("r.csv", "time,phase\n").string(), "--object", "cup", "--out", "x.html"}),
                     {"r.csv:1", "header"});
  expect_input_error(run({"view", "patches", "missing.json", "--out", "x.html"}), {"missing.json"});
  expect_input_error(run({"view", "grasp", "--object", "box", "--max-triangles", "5", "--out", "x.html"}),
                     {"max_triangles", ">= 100"});
  expect_input_error(run({"view", "trial", TG_SOURCE_DIR "/tests/viz/trial.yaml", "--run", "none", "--object", "box",
                          "--out", "x.html"}),
                     {"none/experience.sqlite", "no experience database"});
  EXPECT_FALSE(fs::exists(dir_ / "x.html"));
  const RunResult ok = run({"view", "grasp", "--object", "box", "--out", "x.html"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("x.html: Grasp: box, "), std::string::npos) << ok.out;
  EXPECT_TRUE(fs::exists(dir_ / "x.html"));
}
