// libFuzzer target: bytes -> a font (FreeType, then the glyph atlas). Every input must either give
// a Font or throw vipro::render::FontError; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "vipro/render/draw.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto font = vipro::render::Font::from_bytes(std::vector<std::uint8_t>(data, data + size));
    (void)font;
  } catch (const vipro::render::FontError&) {
  }
  return 0;
}
