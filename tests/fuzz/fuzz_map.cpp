// libFuzzer target: bytes -> the map loader ([physics.map] image): decode (our PGM/PPM reader, or
// stb_image for the rest), threshold, merge the occupied cells into boxes (bounded as the loader
// bounds them), and the Box2D checks on every box. Every input must either decode or throw
// MapImageError; anything else (a crash, another exception, a sanitizer report, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "vipro/physics/obstacles.hpp"
#include "vipro/physics/shape_limits.hpp"
#include "vipro/scene/map_image.hpp"

// the replay test links this file with fuzz_scene.cpp, whose LLVMFuzzerTestOneInput it keeps
extern "C" int vipro_fuzz_map(const std::uint8_t* data, std::size_t size) {
  try {
    const vipro::scene::MapImage image = vipro::scene::decode_map_image(std::span<const std::uint8_t>(data, size));
    std::vector<std::uint8_t> cells(image.grey.size());
    for (std::size_t i = 0; i < cells.size(); ++i) cells[i] = image.grey[i] < 90 ? 1 : 0;  // map_server's 0.65
    // a resolution from the first byte, down to below Box2D's smallest length
    const double resolution = size > 0 ? 0.001 * (1 + data[0] % 64) : 0.05;
    const std::vector<vipro::physics::Obstacle> boxes = vipro::physics::merge_occupied(
        cells, image.width, image.height, resolution, {-1.0, -1.0}, vipro::physics::max_obstacle_parts + 1);
    for (const vipro::physics::Obstacle& box : boxes) (void)vipro::physics::polygon_problem(box.points);
  } catch (const vipro::scene::MapImageError&) {
  }
  return 0;
}

#ifndef VIPRO_FUZZ_REPLAY
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { return vipro_fuzz_map(data, size); }
#endif
