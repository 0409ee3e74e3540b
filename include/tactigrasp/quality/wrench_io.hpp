#pragma once
// The wrench-set text format: one 6-D wrench per line, six numbers separated by white
// space (fx fy fz tx ty tz); '#' starts a comment; blank lines are ignored.
#include <iosfwd>
#include <string>

#include "tactigrasp/quality/wrench_set.hpp"

namespace tg::quality {

/// Reads a wrench file. Throws tg::Error naming the file and line for a wrong column
/// count, a non-number, NaN/Inf, or a file without wrenches.
WrenchSet read_wrench_file(const std::string& path);

/// Parses the format from a stream; `name` is used in error messages.
WrenchSet read_wrenches(std::istream& in, const std::string& name);

/// Writes the set in the format above (17 significant digits, exact round trip).
void write_wrench_file(const std::string& path, const WrenchSet& wrenches);

}  // namespace tg::quality
