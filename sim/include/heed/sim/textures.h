#pragma once
// Textures for scenes: procedural materials generated deterministically from a seed (the same
// seed gives the same bytes), pictures, and image files. All RGB CV_8UC3, row 0 at the top.

#include <cstdint>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "heed/sim/humans/face.h"  // kGraceHopperPath

namespace heed::sim {

using Texture = std::shared_ptr<const cv::Mat>;

/// Procedural materials. `size_px` is the side of the square texture (16..4096).
Texture MakeWoodTexture(std::uint64_t seed, int size_px = 256);
Texture MakeCarpetTexture(std::uint64_t seed, int size_px = 256);
Texture MakeTilesTexture(std::uint64_t seed, int size_px = 256);
Texture MakePlasterTexture(std::uint64_t seed, int size_px = 256);
/// A skin-coloured floor (seed 2.3 claim 4): every texel's HSV lies inside the seed's skin band
/// (2.1.2: H 8..48 deg, S 65..205, V >= 89) with margin: H 16..36 deg, S 100..170, V 150..225.
Texture MakeSkinFloorTexture(std::uint64_t seed, int size_px = 256);

/// A cartoon face on white paper (seed 2.3 claim 5): a filled circle face, two dot eyes and an
/// arc mouth, drawn with OpenCV. It is built to NOT trigger the frontal-face cascade (no dark eye
/// band against bright cheeks, no nose bridge); tests/sim/faces_test.cc checks it.
Texture MakeCartoonFaceTexture(int size_px = 512);

/// Reads an image file (any format OpenCV's imread reads) as RGB. Throws std::runtime_error
/// naming the file when it is missing or unreadable.
Texture LoadImageTexture(const std::string& path);

/// A realistic frontal face picture shipped by Debian (python-matplotlib-data): the US Navy
/// portrait of Grace Hopper, 512x600, at kGraceHopperPath (heed/sim/humans/face.h). Throws
/// (naming the path and the package) if absent.
Texture LoadGraceHopperTexture();

/// The seed's skin test (2.1.2) on one RGB colour, using the usual HSV (docs/notes.md):
/// H in [8, 48[ deg, S in [65, 205], V in [89, 256].
bool IsSeedSkin(std::uint8_t r, std::uint8_t g, std::uint8_t b);

}  // namespace heed::sim
