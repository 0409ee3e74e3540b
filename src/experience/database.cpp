// Loading the experience database and indexing it for queries (database.hpp).
#include <nlohmann/json.hpp>

#include "experience/spec_json.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/experience/database.hpp"

namespace tg::experience {

using json = nlohmann::json;

sim::GraspQuality spec_quality(const ExperienceSpec& spec, const geometry::ResolvedObject& object) {
  return sim::GraspQuality(object.mesh, object.mass.center_of_mass, spec.mu, spec.gws, spec.cone_edges);
}

GraspSignature signature(const StableGrasp& g) { return signature(g.contacts, g.selected); }

ExperienceData load_experience(const std::string& path) {
  ExperienceStore store(path, false);
  ExperienceData d;
  d.metadata = store.metadata();
  if (!d.metadata.count("spec")) throw Error(path + ": no 'spec' in the metadata (an unfinished or foreign file)");
  const auto version = d.metadata.find("schema_version");
  try {
    const json spec = json::parse(d.metadata.at("spec"));
    if (version != d.metadata.end() && version->second == "1") {
      try {
        d.spec = spec_from_version1_json(spec);
      } catch (const Error& e) {
        throw Error(path + ": malformed metadata 'spec': " + e.what());
      }
    } else {
      d.spec = spec_from_json(spec, path + " (metadata 'spec')");
    }
  } catch (const json::exception& e) {
    throw Error(path + ": malformed metadata 'spec': " + e.what());
  }
  d.objects = store.objects();
  d.stable = store.stable_grasps();
  for (const auto& g : d.stable) {
    LocalExperience l;
    for (auto& r : store.experience(g.id, false)) {
      l.signatures.push_back(signature(r.contacts, r.selected));
      l.adjustments.push_back(std::move(r.adj));
    }
    d.local.push_back(std::move(l));
  }
  return d;
}

ExperienceIndex make_index(const ExperienceData& data, int object_id, std::vector<int>* stable_ids, int leaf_size) {
  std::vector<GraspSignature> stable;
  std::vector<int> ids;
  for (std::size_t s = 0; s < data.stable.size(); ++s) {
    if (object_id >= 0 && data.stable[s].object_id != object_id) continue;
    stable.push_back(signature(data.stable[s]));
    ids.push_back(static_cast<int>(s));
  }
  if (stable.empty())
    throw Error("experience: no stable grasp in the database" +
                (object_id >= 0 ? " for object id " + std::to_string(object_id) : std::string()));
  if (stable_ids) *stable_ids = ids;
  return ExperienceIndex(
      stable, [&](std::size_t i) { return data.local[static_cast<std::size_t>(ids[i])]; }, data.spec.distance,
      leaf_size);
}

}  // namespace tg::experience
