// The agents' colours: tab10, a perceptually spaced set of 20 and a continuous colormap, chosen by
// the count (palette.hpp). The 20 and the colormap's anchors are tools/palette.py's output.
#include "vipro/figure/palette.hpp"

#include <algorithm>
#include <cmath>

namespace vipro::figure {

namespace {

constexpr Colour tab10[10] = {
  {0.122f, 0.467f, 0.706f}, {1.000f, 0.498f, 0.055f}, {0.173f, 0.627f, 0.173f}, {0.839f, 0.153f, 0.157f},
  {0.580f, 0.404f, 0.741f}, {0.549f, 0.337f, 0.294f}, {0.890f, 0.467f, 0.761f}, {0.498f, 0.498f, 0.498f},
  {0.737f, 0.741f, 0.133f}, {0.090f, 0.745f, 0.812f}};

// farthest-point picks in OKLab of middle lightness: any first N of them are spread apart too
constexpr Colour qualitative20[max_qualitative] = {
  {0.000f, 0.000f, 1.000f},
  {0.882f, 0.000f, 0.000f},
  {0.000f, 0.706f, 0.000f},
  {0.824f, 0.000f, 1.000f},
  {0.235f, 0.647f, 1.000f},
  {0.235f, 0.353f, 0.412f},
  {0.941f, 0.647f, 0.294f},
  {0.588f, 0.000f, 0.471f},
  {1.000f, 0.471f, 0.765f},
  {0.588f, 0.471f, 0.118f},
  {0.471f, 0.353f, 0.824f},
  {0.235f, 0.824f, 0.706f},
  {0.000f, 0.471f, 0.000f},
  {0.000f, 0.588f, 0.588f},
  {0.882f, 0.059f, 0.588f},
  {0.647f, 0.529f, 0.647f},
  {0.529f, 0.235f, 0.118f},
  {0.706f, 0.471f, 1.000f},
  {0.647f, 0.765f, 0.176f},
  {0.118f, 0.294f, 0.706f},
};

// OKLCh anchors of rising lightness and turning hue, equally spaced in t
constexpr Colour anchors[9] = {
  {0.069f, 0.156f, 0.392f},
  {0.000f, 0.265f, 0.493f},
  {0.000f, 0.383f, 0.557f},
  {0.000f, 0.501f, 0.573f},
  {0.000f, 0.609f, 0.549f},
  {0.000f, 0.699f, 0.501f},
  {0.446f, 0.772f, 0.460f},
  {0.702f, 0.831f, 0.466f},
  {0.912f, 0.888f, 0.543f},
};

}  // namespace

Colour colormap(double t) {
  constexpr int last = 8;
  const double at = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * last;
  const int lo = std::min(static_cast<int>(at), last - 1);
  const auto f = static_cast<float>(at - lo);
  const Colour a = anchors[lo], b = anchors[lo + 1];
  return {a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f, 1.0f};
}

bool continuous_colours(std::span<const Colour> palette, std::int32_t count) {
  return palette.empty() && count > max_qualitative;
}

bool colours_repeat(std::span<const Colour> palette, std::int32_t count) {
  return !palette.empty() && count > static_cast<std::int32_t>(palette.size());
}

Colour agent_colour(std::span<const Colour> palette, std::int32_t i, std::int32_t count) {
  if (!palette.empty()) return palette[static_cast<std::size_t>(i) % palette.size()];
  if (count <= 10) return tab10[((i % 10) + 10) % 10];
  if (count <= max_qualitative) return qualitative20[i % max_qualitative];
  return colormap(static_cast<double>(i) / static_cast<double>(count - 1));
}

}  // namespace vipro::figure
