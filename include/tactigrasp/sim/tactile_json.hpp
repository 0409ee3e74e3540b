#pragma once
// The stored JSON form of Eq. 1 tactile contacts (stability datasets, experience databases).
#include <nlohmann/json.hpp>
#include <vector>

#include "tactigrasp/sim/tactile.hpp"

namespace tg::sim {

/// [[cell, pad, link, x, y, z, qx, qy, qz, qw, force], ...] (palm frame).
nlohmann::json tactile_contacts_json(const std::vector<TactileContact>& contacts);
/// The inverse; tg::Error if an entry is not 11 numbers.
std::vector<TactileContact> json_tactile_contacts(const nlohmann::json& a);

}  // namespace tg::sim
