#pragma once
// The spec as JSON (the database's metadata) and back.
#include <nlohmann/json.hpp>

#include "tactigrasp/experience/database.hpp"

namespace tg::experience {

nlohmann::json spec_json(const ExperienceSpec& spec);
/// Inverse of spec_json (hand, catalog and batch are not stored: defaults).
ExperienceSpec spec_from_json(const nlohmann::json& j);

}  // namespace tg::experience
