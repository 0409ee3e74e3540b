#pragma once
// `tactigrasp view ... --serve PORT`: the page over HTTP on 127.0.0.1 only, rebuilt when the
// files of a watched folder change; the page (viewer.js) polls /version and reloads itself.
#include <functional>
#include <string>

namespace tg::cli {

/// Serves the file `page` at http://127.0.0.1:PORT/ and its build count at /version until
/// the process is stopped. Every half second it compares the names, sizes and modification
/// times of the regular files under `watch` (the page itself left out) with the last look,
/// and on a change calls `rebuild`, which rewrites the page; a tg::Error from it is printed as
/// a warning and the last page stays. Throws tg::Error when the port cannot be bound.
void serve_page(const std::string& page, int port, const std::string& watch, const std::function<void()>& rebuild);

}  // namespace tg::cli
