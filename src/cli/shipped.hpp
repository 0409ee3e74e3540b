#pragma once
// The commands' defaults shipped in the data directory (tactigrasp/core/data_dir.hpp).
// --help shows them as <data>/..., never as a path of the machine that built the binary.
#include <string>

#include "tactigrasp/core/data_dir.hpp"

namespace tg::cli {

struct Shipped {
  const char* relative;  ///< path inside the data directory
  /// The resolved path; throws tg::Error naming the places tried when there is no data directory.
  std::string path() const { return data_path(relative).string(); }
  /// For --help: "<data>/relative".
  std::string shown() const { return std::string("<data>/") + relative; }
};

inline constexpr Shipped kDefaultHand{"models/hands/barrett_bh8_280"};
inline constexpr Shipped kParallelJawHand{"models/hands/parallel_jaw"};
inline constexpr Shipped kObjectsDir{"models/objects"};
inline constexpr Shipped kDefaultCatalog{"models/objects/objects.yaml"};
inline constexpr Shipped kDefaultStabilityModel{"models/stability"};  ///< the shipped classifier

/// The footer of the top-level --help: what <data> is.
inline const char* const kDataHelp =
    "<data> is the data directory: $TACTIGRASP_DATA_DIR if set, else <prefix>/share/tactigrasp next to the "
    "<prefix>/bin holding this program.";

}  // namespace tg::cli
