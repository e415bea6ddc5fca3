#include "vipro/render/draw.hpp"

#include "vipro/figure/palette.hpp"

#include <algorithm>
#include <utility>

#include <cmath>

namespace vipro::render {

Rgb agent_colour(const RenderDef& def, std::int32_t i, std::int32_t count) {
  // the figures' colours (figure/palette.hpp), so a robot is the colour of its line in the plots
  std::vector<figure::Colour> palette;
  for (const Rgb& c : def.palette) palette.push_back({c.r, c.g, c.b, 1.0f});
  const figure::Colour c = figure::agent_colour(palette, i, count);
  return {c.r, c.g, c.b};
}

void DrawList::quad(float cx, float cy, float hx, float hy, float cosa, float sina, float pad, Rgba c,
                    float kind, float khx, float khy) {
  // corners of the padded quad in the shape frame (local, px), rotated into the screen
  const float ex = hx + pad, ey = hy + pad;
  const float lx[4] = {-ex, ex, ex, -ex}, ly[4] = {-ey, -ey, ey, ey};
  Vertex v[4];
  for (int k = 0; k < 4; ++k) {
    // screen y points down: a counter-clockwise angle on screen rotates by -angle in y
    v[k] = {cx + lx[k] * cosa + ly[k] * sina, cy - lx[k] * sina + ly[k] * cosa, c.r, c.g, c.b, c.a,
            lx[k], ly[k], khx, khy, kind};
  }
  for (int k : {0, 1, 2, 0, 2, 3}) vertices_.push_back(v[k]);
}

void DrawList::rect(float cx, float cy, float hx, float hy, float angle, Rgba c) {
  quad(cx, cy, hx, hy, std::cos(angle), std::sin(angle), 1.0f, c, 0.0f, hx, hy);
}

void DrawList::disc(float cx, float cy, float radius, Rgba c) {
  quad(cx, cy, radius, radius, 1.0f, 0.0f, 1.0f, c, 1.0f, radius, radius);
}

void DrawList::ring(float cx, float cy, float radius, float thickness, Rgba c) {
  const float outer = radius + thickness / 2.0f;
  quad(cx, cy, outer, outer, 1.0f, 0.0f, 1.0f, c, 3.0f, radius, thickness / 2.0f);
}

void DrawList::triangle(float x0, float y0, float x1, float y1, float x2, float y2, Rgba c) {
  // a rect-kind vertex at local (0, 0) with huge half sizes: the shader's coverage is 1 everywhere
  constexpr float inside = 1e6f;
  for (const auto& [x, y] : {std::pair{x0, y0}, std::pair{x1, y1}, std::pair{x2, y2}})
    vertices_.push_back({x, y, c.r, c.g, c.b, c.a, 0.0f, 0.0f, inside, inside, 0.0f});
}

void DrawList::line(float x0, float y0, float x1, float y1, float width, Rgba c) {
  const float dx = x1 - x0, dy = y1 - y0;
  const float len = std::sqrt(dx * dx + dy * dy);
  if (len <= 0.0f) return;
  // angle on screen (y down) measured counter-clockwise: atan2(-dy, dx)
  const float cosa = dx / len, sina = -dy / len;
  const float hx = len / 2.0f, hy = width / 2.0f;
  quad((x0 + x1) / 2.0f, (y0 + y1) / 2.0f, hx, hy, cosa, sina, 1.0f, c, 0.0f, hx + 0.5f, hy);
}

void DrawList::polyline(const float* xy, std::size_t n, float width, Rgba c) {
  for (std::size_t i = 1; i < n; ++i) line(xy[2 * i - 2], xy[2 * i - 1], xy[2 * i], xy[2 * i + 1], width, c);
}

float DrawList::text(float x, float y, std::string_view utf8, float size, Rgba c, float align) {
  if (!font_) return 0.0f;
  size = std::max(size, min_text_size);
  const float w = align != 0.0f ? font_->layout(utf8, 0.0f, 0.0f, size, c, nullptr) : 0.0f;
  return font_->layout(utf8, x - align * w, y, size, c, &vertices_);
}

float DrawList::text_width(std::string_view utf8, float size) const {
  return font_ ? font_->layout(utf8, 0.0f, 0.0f, std::max(size, min_text_size), {}, nullptr) : 0.0f;
}

}  // namespace vipro::render
