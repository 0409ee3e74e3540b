#include "cli/experience_db.hpp"

#include <cstdio>
#include <filesystem>

#include "cli/grasp_options.hpp"
#include "tactigrasp/core/error.hpp"

namespace tg::cli {

namespace fs = std::filesystem;
namespace ex = tg::experience;

std::string hand_of(const ex::ExperienceSpec& s) { return s.hand.empty() ? kDefaultHand.path() : s.hand; }
std::string catalog_of(const ex::ExperienceSpec& s) { return s.catalog.empty() ? kDefaultCatalog.path() : s.catalog; }

namespace {

bool complete(const ex::ExperienceStore& store) {
  const auto meta = store.metadata();
  if (!meta.count("space_size")) return false;
  const auto stable = store.stable_grasps();
  return !stable.empty() && store.count_experience() == stable.size() * std::stoul(meta.at("space_size"));
}

}  // namespace

std::string ensure_experience_db(const DatabaseRequest& r, const ex::ExperienceSpec& spec,
                                 const hand::HandModel& hand) {
  const bool given = !r.db.empty();
  const std::string db = given ? r.db : (fs::path(r.out) / "experience.sqlite").string();
  const char* what = "does not exist";
  bool other_spec = false;
  if (fs::exists(db)) {
    const ex::ExperienceStore store(db);
    const auto meta = store.metadata();
    const auto stored = meta.find("spec");
    other_spec = !r.experience_spec.empty() && stored != meta.end() && stored->second != spec.to_json();
    if (complete(store) && (given || !other_spec)) return db;
    what = other_spec ? "was built from another experience spec" : "is incomplete";
  }
  if (r.experience_spec.empty())
    throw Error(db + ": " + what + " and no experience_spec says how to build it");
  std::fprintf(stderr, "%s: %s %s; building it from %s (about a minute on 2 cores)\n", r.command, db.c_str(), what,
               r.experience_spec.c_str());
  if (!given && other_spec) fs::remove(db);  // OUT's own file: resume only a build of this spec
  ex::BuildOptions bo;
  bo.threads = r.jobs;
  bo.progress = !r.quiet;
  const auto s = ex::build_experience(spec, hand, catalog_of(spec), db, bo);
  std::fprintf(stderr, "%s: database built in %.1f s (%zu perturbed grasps)\n", r.command, s.seconds, s.perturbed);
  return db;
}

}  // namespace tg::cli
