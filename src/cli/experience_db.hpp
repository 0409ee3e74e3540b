#pragma once
// The experience database of `run` and `experiment adjust`: one policy for both.
//   --db FILE        used as it is when complete; a missing or incomplete FILE is built or
//                    resumed from the spec's experience_spec (never deleted: a FILE of
//                    another spec is an error).
//   default          OUT/experience.sqlite, a derived file: built when missing, resumed when
//                    incomplete, rebuilt when it was built from another spec.
#include <string>

#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/hand/hand_model.hpp"

namespace tg::cli {

std::string hand_of(const experience::ExperienceSpec& s);     ///< the spec's hand, or the default
std::string catalog_of(const experience::ExperienceSpec& s);  ///< the spec's catalog, or the default

struct DatabaseRequest {
  const char* command = "";        ///< for messages ("run", "experiment adjust")
  std::string db;                  ///< --db; empty: OUT/experience.sqlite
  std::string out;                 ///< OUT folder (exists)
  std::string experience_spec;     ///< path of the spec to build with; empty: cannot build
  int jobs = 0;
  bool quiet = false;
};

/// Returns the path of a complete database, building what is missing with `hand` (the
/// spec's; progress on stderr).
std::string ensure_experience_db(const DatabaseRequest& r, const experience::ExperienceSpec& spec,
                                 const hand::HandModel& hand);

}  // namespace tg::cli
