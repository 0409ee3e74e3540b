// The experience spec and uncertainty space (database.hpp).
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/json.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/core/schema.hpp"
#include "tactigrasp/core/yaml.hpp"
#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/quality/measure.hpp"
#include "experience/spec_json.hpp"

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
  if (algorithm.empty()) throw Error("experience::ExperienceSpec.planner.algorithm: expected a planner name");
  if (max_evaluations < 1) throw Error("experience::ExperienceSpec.planner.max_evaluations: expected >= 1");
  if (starts < 1) throw Error("experience::ExperienceSpec.planner.starts: expected >= 1");
  if (candidates < stable_grasps_per_object)
    throw Error("experience::ExperienceSpec.planner.candidates: expected >= stable_grasps_per_object (" +
                std::to_string(stable_grasps_per_object) + ")");
  if (min_pads < 0) throw Error("experience::ExperienceSpec.planner.min_pads: expected >= 0");
  quality::MeasureRegistry::builtin().get(measure, "experience::ExperienceSpec.planner.measure");
  try {
    robustness.validate();
  } catch (const Error& e) {
    throw Error(std::string("experience::ExperienceSpec.planner.") + e.what());
  }
  space.validate();
  if (!(mu >= 0 && std::isfinite(mu))) throw Error("experience::ExperienceSpec.quality.mu: expected a finite value >= 0");
  if (cone_edges < 3) throw Error("experience::ExperienceSpec.quality.cone_edges: expected >= 3");
  distance.validate();
  if (batch < 1) throw Error("experience::ExperienceSpec.batch: expected >= 1");
}

namespace {


// `[min, max, step]` in the key's unit.
template <SpaceAxis UncertaintySpace::*axis>
void axis_field(Schema<UncertaintySpace>& d, const char* key, Unit u, const char* doc) {
  d.custom(
      key, "[min, max, step]", u,
      [key](UncertaintySpace& s, const YamlNode& n, double k) {
        const auto v = n.as_numbers(3);
        const SpaceAxis a{v[0] * k, v[1] * k, v[2] * k};
        try {
          validate_axis(a, key);
        } catch (const Error&) {
          n.fail("expected [min, max, step] with min <= max, step >= 0 (0 only when min == max)");
        }
        s.*axis = a;
      },
      [](const UncertaintySpace& s, double k) {
        const SpaceAxis& a = s.*axis;
        return std::vector<nlohmann::json>{schema_detail::person_unit_json(a.min / k),
                                           schema_detail::person_unit_json(a.max / k),
                                           schema_detail::person_unit_json(a.step / k)};
      },
      doc);
}

const Schema<UncertaintySpace>& space_schema() {
  static const Schema<UncertaintySpace> schema = [] {
    using U = UncertaintySpace;
    Schema<U> d("space", "The uncertainty space of Algorithm 2: a grid of pose errors and spread changes.");
    axis_field<&U::x>(d, "x_mm", unit::mm, "object displacement along the table's x");
    axis_field<&U::y>(d, "y_mm", unit::mm, "object displacement along the table's y");
    axis_field<&U::z>(d, "z_mm", unit::mm, "object displacement along the table normal");
    axis_field<&U::roll>(d, "roll_deg", unit::deg, "object rotation about x");
    axis_field<&U::pitch>(d, "pitch_deg", unit::deg, "object rotation about y");
    axis_field<&U::theta>(d, "theta_deg", unit::deg, "object rotation about the table normal");
    axis_field<&U::spread>(d, "spread_deg", unit::deg, "change of every selected DOF (Barrett: the spread)");
    return d;
  }();
  return schema;
}

const Schema<ExperienceSpec>& planner_block_schema() {
  static const Schema<ExperienceSpec> schema = [] {
    using S = ExperienceSpec;
    Schema<S> d("planner", "Planning the stable grasps (Algorithm 2 line 2).");
    d.field("approach_dir", &S::approach_dir, "object frame: the palm starts on this side");
    d.field("roll_deg", &S::roll, unit::deg, "palm roll about the approach");
    d.field("algorithm", &S::algorithm, "a planner of planning::PlannerRegistry");
    d.field("measure", &S::measure, "the quality maximised: epsilon, volume, graspit or robust_epsilon");
    d.block("robustness", &S::robustness, sim::robustness_schema(), "pose errors and statistic of robust_epsilon");
    d.field("max_evaluations", &S::max_evaluations, "quality evaluations in all, shared by the starts");
    d.renamed("evaluations", "max_evaluations");
    d.field("starts", &S::starts, "planner restarts");
    d.field("candidates", &S::candidates, "distinct planned grasps re-executed on the table");
    d.field("min_pads", &S::min_pads, "pads a kept stable grasp touches (fewer: a warning, the best kept)");
    return d;
  }();
  return schema;
}

const Schema<ExperienceSpec>& quality_block_schema() {
  static const Schema<ExperienceSpec> schema = [] {
    using S = ExperienceSpec;
    Schema<S> d("quality", "The stable grasps' quality (point contacts, Eq. 12).");
    d.field("mu", &S::mu, unit::none, "Coulomb friction coefficient");
    d.choice("gws", &S::gws, {{"l1", quality::GwsType::l1}, {"linf", quality::GwsType::linf}},
             "grasp wrench space: sum (l1) or max (linf) of contact forces");
    d.field("cone_edges", &S::cone_edges, "edges of the linearised friction cone");
    return d;
  }();
  return schema;
}

const Schema<DistanceOptions>& distance_schema() {
  static const Schema<DistanceOptions> schema = [] {
    using D = DistanceOptions;
    Schema<D> d("distance", "Eq. 6.");
    d.field("alpha", &D::alpha, Unit{"m/rad"}, "weight of the selected DOFs (the paper's 100 mm/rad)");
    d.field("empty_distance", &D::empty_distance, unit::m, "the distance when either contact set is empty");
    return d;
  }();
  return schema;
}

}  // namespace

const Schema<ExperienceSpec>& experience_spec_schema() {
  static const Schema<ExperienceSpec> schema = [] {
    using S = ExperienceSpec;
    Schema<S> d("Experience spec",
                "The spec of a tactile-experience database (`experience::ExperienceSpec`, Sec. 4.1 and 5.2.2): "
                "the objects, how their stable grasps are planned, the uncertainty space of Algorithm 2 and the "
                "distance of Eq. 6. `tactigrasp experience build --spec FILE`; `tactigrasp run` builds it from "
                "the problem's `experience_spec`. Every key is optional.");
    d.field("seed", &S::seed, "planner and perturbation seeds derive from it");
    d.path("hand", &S::hand, "hand directory (relative to the spec); empty: the caller's default");
    d.path("catalog", &S::catalog, "object catalog (relative to the spec); empty: the caller's default");
    d.field("objects", &S::objects, "catalog objects, each on the table");
    d.field("stable_grasps_per_object", &S::stable_grasps_per_object, "stable grasps kept per object");
    d.block("planner", same_struct, planner_block_schema(), "planning the stable grasps");
    d.block("space", &S::space, space_schema(), "the uncertainty space ([min, max, step]; a single value when min == max)");
    d.block("quality", same_struct, quality_block_schema(), "the stable grasps' quality");
    d.block("distance", &S::distance, distance_schema(), "Eq. 6");
    d.field("batch", &S::batch, "perturbed grasps per database transaction");
    return d;
  }();
  return schema;
}

// The settings a database records: every key but where the hand and catalog were found
// and the transaction size, which do not change what is built. The planner's measure is
// recorded only when it is not epsilon and its robustness only when the measure reads it,
// so databases built before the planner had them keep matching their spec.
std::string ExperienceSpec::to_json() const {
  nlohmann::json j = experience_spec_schema().to_json(*this);
  j.erase("hand"), j.erase("catalog"), j.erase("batch");
  auto& planner = j.at("planner");
  if (!quality::MeasureRegistry::builtin().get(measure, "planner.measure").over_pose_errors) planner.erase("robustness");
  if (measure == "epsilon") planner.erase("measure");
  return j.dump();
}

ExperienceSpec spec_from_json(const nlohmann::json& j, const std::string& name) {
  ExperienceSpec s;
  experience_spec_schema().from_json(j, s, name);
  return s;
}

// Databases of schema version 1 stored the spec in SI units with other keys.
ExperienceSpec spec_from_version1_json(const nlohmann::json& j) {
  ExperienceSpec s;
  if (!j.at("seed").is_number_unsigned()) throw Error("seed: expected an unsigned integer");
  s.seed = j.at("seed").get<std::uint64_t>();
  s.objects = j.at("objects").get<std::vector<std::string>>();
  s.stable_grasps_per_object = json_int(j.at("stable_grasps_per_object"), "stable_grasps_per_object");
  const auto& p = j.at("planner");
  const auto d = p.at("approach_dir").get<std::vector<double>>();
  s.approach_dir = Vec3(d.at(0), d.at(1), d.at(2));
  s.roll = p.at("roll").get<double>();
  s.algorithm = p.at("algorithm").get<std::string>();
  s.max_evaluations = json_int(p.at("evaluations"), "planner.evaluations");
  s.starts = json_int(p.at("starts"), "planner.starts");
  s.candidates = p.contains("candidates") ? json_int(p["candidates"], "planner.candidates") : s.stable_grasps_per_object;
  s.min_pads = p.contains("min_pads") ? json_int(p["min_pads"], "planner.min_pads") : 0;
  for (const auto& a : kAxes) {
    const auto v = j.at("space").at(a.name).get<std::vector<double>>();
    s.space.*a.axis = {v.at(0), v.at(1), v.at(2)};
  }
  const auto& q = j.at("quality");
  s.mu = q.at("mu").get<double>();
  s.gws = q.at("gws").get<std::string>() == "linf" ? quality::GwsType::linf : quality::GwsType::l1;
  s.cone_edges = json_int(q.at("cone_edges"), "quality.cone_edges");
  s.distance.alpha = j.at("distance").at("alpha").get<double>();
  s.distance.empty_distance = j.at("distance").at("empty_distance").get<double>();
  return s;
}

ExperienceSpec load_experience_spec(const std::string& path, const std::vector<std::string>& overrides) {
  ExperienceSpec s = load_problem_file(experience_spec_schema(), path, overrides);
  // Said here, with the field, rather than as an unreadable file when the first object loads.
  if (!s.catalog.empty() && !std::filesystem::is_regular_file(s.catalog))
    throw Error(path + ": catalog: no catalog file " + s.catalog);
  return s;
}

}  // namespace tg::experience
