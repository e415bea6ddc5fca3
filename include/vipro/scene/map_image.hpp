#pragma once
// The occupancy map's image ([physics.map] image) from its bytes: grey levels 0..255, row 0 at the
// top. Binary PGM (P5) and PPM (P6) are read here, every header field and the pixel data's length
// checked (a truncated file is an error, not a map whose missing half is black); anything else
// (PNG, ...) goes to stb_image. A P5/P6 sample is scaled by its maxval, as the format defines it:
// 255 is white for maxval 255, 1 is white for maxval 1.

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

namespace vipro::scene {

inline constexpr std::int32_t max_map_side = 20000;  // pixels

struct MapImage {
  std::int32_t width = 0, height = 0;
  std::vector<std::uint8_t> grey;  // width x height, row-major from the top
};

// what is wrong with the image, as the rest of a sentence about it ("is truncated: ...")
class MapImageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

MapImage decode_map_image(std::span<const std::uint8_t> bytes);

}  // namespace vipro::scene
