#include "vipro/scene/map_image.hpp"

#include <stb_image.h>

#include <climits>
#include <memory>
#include <string>

namespace vipro::scene {

namespace {

[[noreturn]] void refuse(const std::string& why) { throw MapImageError(why); }

// Netpbm's header: magic, width, height, maxval as decimal numbers between whitespace and
// '#' comments, then one whitespace byte before the pixels
class PnmHeader {
 public:
  explicit PnmHeader(std::span<const std::uint8_t> bytes) : bytes_(bytes), at_(2) {
    width = number("width");
    height = number("height");
    maxval = number("maxval");
    if (at_ >= bytes_.size() || !space(bytes_[at_])) refuse("has no whitespace byte after its header's maxval, before the pixels");
    ++at_;
  }

  std::int64_t width = 0, height = 0, maxval = 0;
  std::size_t pixels_at() const { return at_; }

 private:
  static bool space(std::uint8_t c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

  std::int64_t number(const char* what) {
    while (at_ < bytes_.size() && (space(bytes_[at_]) || bytes_[at_] == '#')) {
      if (bytes_[at_] == '#')
        while (at_ < bytes_.size() && bytes_[at_] != '\n' && bytes_[at_] != '\r') ++at_;
      else
        ++at_;
    }
    if (at_ >= bytes_.size()) refuse(std::string("ends before its header's ") + what);
    if (bytes_[at_] == '-') refuse(std::string("has a negative ") + what + " in its header");
    if (bytes_[at_] < '0' || bytes_[at_] > '9') refuse(std::string("has no number for its header's ") + what);
    std::int64_t v = 0;
    for (; at_ < bytes_.size() && bytes_[at_] >= '0' && bytes_[at_] <= '9'; ++at_) {
      v = v * 10 + (bytes_[at_] - '0');
      if (v > INT_MAX) refuse(std::string("has an absurd ") + what + " in its header (more than " + std::to_string(INT_MAX) + ")");
    }
    return v;
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t at_;
};

// binary PGM (1 channel) or PPM (3, made grey with stb_image's weights), 8 or 16 bits a sample
MapImage decode_pnm(std::span<const std::uint8_t> bytes, int channels) {
  const PnmHeader h(bytes);
  if (h.width < 1 || h.height < 1)
    refuse("has " + std::to_string(h.width) + " x " + std::to_string(h.height) + " pixels in its header; a map has at least 1 x 1");
  if (h.width > max_map_side || h.height > max_map_side)
    refuse("has " + std::to_string(h.width) + " x " + std::to_string(h.height) + " pixels; a map has at most " +
           std::to_string(max_map_side) + " pixels a side");
  if (h.maxval < 1 || h.maxval > 65535)
    refuse("has maxval " + std::to_string(h.maxval) + " in its header; it must be 1 to 65535 (the value of white)");
  const std::size_t sample_bytes = h.maxval > 255 ? 2 : 1;
  const auto count = static_cast<std::size_t>(h.width) * static_cast<std::size_t>(h.height);
  const std::size_t need = count * static_cast<std::size_t>(channels) * sample_bytes;
  const std::size_t have = bytes.size() - h.pixels_at();
  if (have < need)
    refuse("is truncated: " + std::to_string(have) + " bytes of pixels, where " + std::to_string(h.width) + " x " +
           std::to_string(h.height) + " pixels need " + std::to_string(need));
  const std::uint8_t* p = bytes.data() + h.pixels_at();
  const auto maxval = static_cast<std::uint32_t>(h.maxval);
  auto sample = [&](std::size_t k) -> std::uint32_t {  // the k-th sample, scaled to 0..255 (rounded)
    const std::uint32_t v = sample_bytes == 2 ? (std::uint32_t{p[2 * k]} << 8) | p[2 * k + 1] : p[k];
    if (v > maxval)
      refuse("has the value " + std::to_string(v) + " at pixel " + std::to_string(k / static_cast<std::size_t>(channels)) +
             ", above its header's maxval " + std::to_string(maxval));
    return (v * 255u + maxval / 2u) / maxval;
  };
  MapImage out{static_cast<std::int32_t>(h.width), static_cast<std::int32_t>(h.height), std::vector<std::uint8_t>(count)};
  for (std::size_t i = 0; i < count; ++i) {
    if (channels == 1) {
      out.grey[i] = static_cast<std::uint8_t>(sample(i));
    } else {
      const std::uint32_t r = sample(3 * i), g = sample(3 * i + 1), b = sample(3 * i + 2);
      out.grey[i] = static_cast<std::uint8_t>((r * 77u + g * 150u + b * 29u) >> 8);
    }
  }
  return out;
}

MapImage decode_other(std::span<const std::uint8_t> bytes) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) refuse("is larger than stb_image reads");
  const auto* data = bytes.data();
  const int size = static_cast<int>(bytes.size());
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(data, size, &w, &h, &channels))
    refuse(std::string("is not an image stb_image reads (PNG, PGM, ...): ") +
           (stbi_failure_reason() ? stbi_failure_reason() : "unknown format"));
  if (w < 1 || h < 1 || w > max_map_side || h > max_map_side)
    refuse("has " + std::to_string(w) + " x " + std::to_string(h) + " pixels; a map has 1 to " + std::to_string(max_map_side) +
           " pixels a side");
  std::unique_ptr<stbi_uc, void (*)(void*)> pixels(stbi_load_from_memory(data, size, &w, &h, &channels, 1),
                                                   stbi_image_free);
  if (!pixels) refuse(std::string("cannot be decoded: ") + (stbi_failure_reason() ? stbi_failure_reason() : "unknown"));
  MapImage out{w, h, {}};
  out.grey.assign(pixels.get(), pixels.get() + static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  return out;
}

}  // namespace

MapImage decode_map_image(std::span<const std::uint8_t> bytes) {
  if (bytes.size() >= 2 && bytes[0] == 'P') {
    if (bytes[1] == '5') return decode_pnm(bytes, 1);
    if (bytes[1] == '6') return decode_pnm(bytes, 3);
    if (bytes[1] >= '1' && bytes[1] <= '4')
      refuse(std::string("is a P") + static_cast<char>(bytes[1]) + " (plain or bitmap) Netpbm file; save the map as binary PGM (P5)");
  }
  return decode_other(bytes);
}

}  // namespace vipro::scene
