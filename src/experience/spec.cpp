// The experience spec and uncertainty space (database.hpp).
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/core/yaml.hpp"
#include "tactigrasp/experience/database.hpp"
#include "experience/spec_json.hpp"
#include "tactigrasp/planning/planner.hpp"

namespace tg::experience {

std::vector<double> SpaceAxis::values() const {
  if (step == 0) return {min};
  std::vector<double> v;
  const int n = static_cast<int>(std::floor((max - min) / step + 1e-9));
  for (int i = 0; i <= n; ++i) v.push_back(min + i * step);
  return v;
}

namespace {

void validate_axis(const SpaceAxis& a, const char* name) {
  const std::string f = std::string("experience::UncertaintySpace.") + name;
  if (!std::isfinite(a.min) || !std::isfinite(a.max) || !std::isfinite(a.step))
    throw Error(f + ": expected finite numbers");
  if (a.max < a.min) throw Error(f + ": max < min");
  if (a.step < 0) throw Error(f + ": step < 0");
  if (a.step == 0 && a.max != a.min) throw Error(f + ": step 0 needs min == max");
  if (a.step > 0 && (a.max - a.min) / a.step > 1e6) throw Error(f + ": more than 1e6 values");
}

struct AxisRef {
  const char* name;
  SpaceAxis UncertaintySpace::*axis;
};
// Index order: x innermost, spread outermost (Algorithm 2 loops over s outside <p, o>).
constexpr AxisRef kAxes[] = {{"x", &UncertaintySpace::x},         {"y", &UncertaintySpace::y},
                             {"z", &UncertaintySpace::z},         {"roll", &UncertaintySpace::roll},
                             {"pitch", &UncertaintySpace::pitch}, {"theta", &UncertaintySpace::theta},
                             {"spread", &UncertaintySpace::spread}};

Perturbation from_values(const double (&v)[7]) {
  Perturbation p;
  p.error = {v[0], v[1], v[2], v[3], v[4], v[5]};
  p.spread = v[6];
  return p;
}

}  // namespace

std::size_t UncertaintySpace::size() const {
  std::size_t n = 1;
  for (const auto& a : kAxes) n *= (this->*a.axis).values().size();
  return n;
}

Perturbation UncertaintySpace::at(std::size_t i) const {
  if (i >= size()) throw Error("experience::UncertaintySpace::at: index " + std::to_string(i) + " out of range");
  double v[7];
  for (int k = 0; k < 7; ++k) {
    const auto values = (this->*kAxes[k].axis).values();
    v[k] = values[i % values.size()];
    i /= values.size();
  }
  return from_values(v);
}

Perturbation UncertaintySpace::sample(Rng& rng) const {
  double v[7];
  for (int k = 0; k < 7; ++k) {
    const SpaceAxis& a = this->*kAxes[k].axis;
    v[k] = a.max > a.min ? rng.uniform(a.min, a.max) : a.min;
  }
  return from_values(v);
}

void UncertaintySpace::validate() const {
  for (const auto& a : kAxes) validate_axis(this->*a.axis, a.name);
}

void ExperienceSpec::validate() const {
  if (objects.empty()) throw Error("experience::ExperienceSpec.objects: expected at least one object");
  for (std::size_t i = 0; i < objects.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (objects[i] == objects[j]) throw Error("experience::ExperienceSpec.objects: '" + objects[i] + "' listed twice");
  if (stable_grasps_per_object < 1) throw Error("experience::ExperienceSpec.stable_grasps_per_object: expected >= 1");
  if (!approach_dir.allFinite() || approach_dir.norm() == 0)
    throw Error("experience::ExperienceSpec.planner.approach_dir: expected a finite non-zero direction");
  if (!std::isfinite(roll)) throw Error("experience::ExperienceSpec.planner.roll_deg: expected a finite angle");
  // Throws naming the field and the registered algorithms.
  planning::PlannerRegistry::builtin().get(algorithm, "experience::ExperienceSpec.planner.algorithm");
  if (evaluations < 1) throw Error("experience::ExperienceSpec.planner.evaluations: expected >= 1");
  if (starts < 1) throw Error("experience::ExperienceSpec.planner.starts: expected >= 1");
  if (candidates < stable_grasps_per_object)
    throw Error("experience::ExperienceSpec.planner.candidates: expected >= stable_grasps_per_object (" +
                std::to_string(stable_grasps_per_object) + ")");
  if (min_pads < 0) throw Error("experience::ExperienceSpec.planner.min_pads: expected >= 0");
  space.validate();
  if (!(mu >= 0 && std::isfinite(mu))) throw Error("experience::ExperienceSpec.quality.mu: expected a finite value >= 0");
  if (cone_edges < 3) throw Error("experience::ExperienceSpec.quality.cone_edges: expected >= 3");
  distance.validate();
  if (batch < 1) throw Error("experience::ExperienceSpec.batch: expected >= 1");
}

nlohmann::json spec_json(const ExperienceSpec& s) {
  nlohmann::json space;
  for (const auto& a : kAxes) {
    const SpaceAxis& ax = s.space.*a.axis;
    space[a.name] = {ax.min, ax.max, ax.step};
  }
  return {{"seed", s.seed},
          {"objects", s.objects},
          {"stable_grasps_per_object", s.stable_grasps_per_object},
          {"planner",
           {{"approach_dir", {s.approach_dir.x(), s.approach_dir.y(), s.approach_dir.z()}},
            {"roll", s.roll},
            {"algorithm", s.algorithm},
            {"evaluations", s.evaluations},
            {"starts", s.starts},
            {"candidates", s.candidates},
            {"min_pads", s.min_pads}}},
          {"space", space},
          {"quality", {{"mu", s.mu}, {"gws", quality::to_string(s.gws)}, {"cone_edges", s.cone_edges}}},
          {"distance", {{"alpha", s.distance.alpha}, {"empty_distance", s.distance.empty_distance}}}};
}

ExperienceSpec spec_from_json(const nlohmann::json& j) {
  ExperienceSpec s;
  s.seed = j.at("seed").get<std::uint64_t>();
  s.objects = j.at("objects").get<std::vector<std::string>>();
  s.stable_grasps_per_object = j.at("stable_grasps_per_object").get<int>();
  const auto& p = j.at("planner");
  const auto d = p.at("approach_dir").get<std::vector<double>>();
  s.approach_dir = Vec3(d.at(0), d.at(1), d.at(2));
  s.roll = p.at("roll").get<double>();
  s.algorithm = p.at("algorithm").get<std::string>();
  s.evaluations = p.at("evaluations").get<int>();
  s.starts = p.at("starts").get<int>();
  // Databases written before these two fields planned exactly the grasps they kept.
  s.candidates = p.value("candidates", s.stable_grasps_per_object);
  s.min_pads = p.value("min_pads", 0);
  for (const auto& a : kAxes) {
    const auto v = j.at("space").at(a.name).get<std::vector<double>>();
    s.space.*a.axis = {v.at(0), v.at(1), v.at(2)};
  }
  const auto& q = j.at("quality");
  s.mu = q.at("mu").get<double>();
  s.gws = q.at("gws").get<std::string>() == "linf" ? quality::GwsType::linf : quality::GwsType::l1;
  s.cone_edges = q.at("cone_edges").get<int>();
  s.distance.alpha = j.at("distance").at("alpha").get<double>();
  s.distance.empty_distance = j.at("distance").at("empty_distance").get<double>();
  return s;
}

std::string ExperienceSpec::to_json() const { return spec_json(*this).dump(); }

ExperienceSpec load_experience_spec(const std::string& path) {
  const YamlNode root = load_yaml_file(path);
  if (!root.is_map()) root.fail("expected a map of settings");
  root.check_keys({"seed", "hand", "catalog", "objects", "stable_grasps_per_object", "planner", "space", "quality",
                   "distance", "batch"});
  ExperienceSpec s;
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  auto resolve = [&](const std::string& p) {
    return std::filesystem::path(p).is_absolute() ? p : (dir / p).lexically_normal().string();
  };
  s.seed = root.get<std::uint64_t>("seed", s.seed);
  if (root.has("hand")) s.hand = resolve(root["hand"].as<std::string>());
  if (root.has("catalog")) s.catalog = resolve(root["catalog"].as<std::string>());
  if (root.has("objects")) {
    s.objects.clear();
    const YamlNode o = root["objects"];
    if (!o.is_sequence()) o.fail("expected a list of object names");
    for (std::size_t i = 0; i < o.size(); ++i) s.objects.push_back(o[i].as<std::string>());
  }
  s.stable_grasps_per_object = root.get<int>("stable_grasps_per_object", s.stable_grasps_per_object);
  if (root.has("planner")) {
    const YamlNode p = root["planner"];
    p.check_keys({"approach_dir", "roll_deg", "algorithm", "evaluations", "starts", "candidates", "min_pads"});
    if (p.has("approach_dir")) {
      const auto v = p["approach_dir"].as_numbers(3);
      s.approach_dir = Vec3(v[0], v[1], v[2]);
    }
    if (p.has("roll_deg")) s.roll = deg_to_rad(p["roll_deg"].as_finite());
    s.algorithm = p.get<std::string>("algorithm", s.algorithm);
    s.evaluations = p.get<int>("evaluations", s.evaluations);
    s.starts = p.get<int>("starts", s.starts);
    s.candidates = p.get<int>("candidates", s.candidates);
    s.min_pads = p.get<int>("min_pads", s.min_pads);
  }
  if (root.has("space")) {
    const YamlNode sp = root["space"];
    sp.check_keys({"x_mm", "y_mm", "z_mm", "roll_deg", "pitch_deg", "theta_deg", "spread_deg"});
    auto axis = [&](const char* key, SpaceAxis& a, double unit) {
      if (!sp.has(key)) return;
      const auto v = sp[key].as_numbers(3);
      a = {v[0] * unit, v[1] * unit, v[2] * unit};
      try {
        validate_axis(a, key);
      } catch (const Error&) {
        sp[key].fail("expected [min, max, step] with min <= max, step >= 0 (0 only when min == max)");
      }
    };
    const double deg = deg_to_rad(1.0);
    axis("x_mm", s.space.x, 1e-3);
    axis("y_mm", s.space.y, 1e-3);
    axis("z_mm", s.space.z, 1e-3);
    axis("roll_deg", s.space.roll, deg);
    axis("pitch_deg", s.space.pitch, deg);
    axis("theta_deg", s.space.theta, deg);
    axis("spread_deg", s.space.spread, deg);
  }
  if (root.has("quality")) {
    const YamlNode q = root["quality"];
    q.check_keys({"mu", "gws", "cone_edges"});
    if (q.has("mu")) s.mu = q["mu"].as_finite();
    if (q.has("gws")) {
      const std::string g = q["gws"].as<std::string>();
      if (g == "l1") s.gws = quality::GwsType::l1;
      else if (g == "linf") s.gws = quality::GwsType::linf;
      else q["gws"].fail("expected l1 or linf");
    }
    s.cone_edges = q.get<int>("cone_edges", s.cone_edges);
  }
  if (root.has("distance")) {
    const YamlNode d = root["distance"];
    d.check_keys({"alpha"});
    if (d.has("alpha")) s.distance.alpha = d["alpha"].as_finite();
  }
  s.batch = root.get<int>("batch", s.batch);
  try {
    s.validate();
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  return s;
}

}  // namespace tg::experience
