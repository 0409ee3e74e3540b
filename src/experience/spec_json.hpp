#pragma once
// The spec a database records (its metadata 'spec') and back.
#include <nlohmann/json.hpp>
#include <string>

#include "tactigrasp/experience/database.hpp"

namespace tg::experience {

/// Inverse of ExperienceSpec::to_json (hand, catalog and batch are not stored: defaults);
/// `name` stands for the document in errors.
ExperienceSpec spec_from_json(const nlohmann::json& j, const std::string& name);
/// The spec of a database of schema version 1 (SI values, `planner.roll`, `evaluations`).
ExperienceSpec spec_from_version1_json(const nlohmann::json& j);

}  // namespace tg::experience
