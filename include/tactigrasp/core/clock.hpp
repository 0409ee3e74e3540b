#pragma once
// Wall-clock helpers shared by the batch jobs: the UTC stamp their files record, and the
// seconds they report.
#include <chrono>
#include <string>

namespace tg {

/// The current time in UTC as ISO 8601, e.g. "2026-12-22T09:41:00Z".
std::string utc_now();

/// Seconds of the steady clock since `start`.
double seconds_since(std::chrono::steady_clock::time_point start);

}  // namespace tg
