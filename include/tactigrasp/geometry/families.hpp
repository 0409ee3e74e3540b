#pragma once
// Procedural object families for the grasp-stability dataset (paper Sec. 5.1: 19 classes,
// 704 objects). Each family draws its dimensions from seeded ranges, so one (family,
// seed, index) always gives the same object. Objects are closed, outward meshes in metres,
// standing on z = 0 with the footprint centred on the z axis, largest side 40-250 mm (a
// Barrett hand closes on them), mass from a per-family density.
#include <cstdint>
#include <string>
#include <vector>

#include "tactigrasp/geometry/objects.hpp"

namespace tg::geometry {

/// The family names, in a fixed order: bottle, box, cylinder, cup, mug, vase, wine_glass,
/// cone, ellipsoid, rock, bowl, can, jug, prism, jar, spool, flask.
const std::vector<std::string>& family_names();

/// Object `index` of `family`, from the stream Rng::for_item(seed, family number * 2^20 +
/// index). info.name is "<family>_<index, 3 digits>", info.file "<name>.off", friction 1.0.
/// Throws tg::Error for an unknown family (naming the known ones) or a negative index.
GeneratedObject make_family_object(const std::string& family, std::uint64_t seed, int index);

}  // namespace tg::geometry
