// Mesh files through geometry's loader (parse, validate, repair, mass properties' report).
// The first byte picks the format, the rest is the file.
#include "fuzz_util.hpp"
#include "tactigrasp/geometry/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kExt[] = {"off", "obj", "ply", "stl"};
  const std::string path = tg::fuzz::write_file(std::string("mesh.") + kExt[data[0] % 4], tg::fuzz::as_view(data + 1, size - 1));
  tg::fuzz::expect_ok_or_error([&] { tg::geometry::load_mesh(path); });
  return 0;
}
