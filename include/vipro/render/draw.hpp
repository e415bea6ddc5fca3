#pragma once
// A frame as a list of anti-aliasable primitives in pixel coordinates (origin top-left, y down),
// tessellated on the CPU; the GL backend draws the whole list with one shader. Each quad carries
// its local coordinates, so the fragment shader computes exact edge coverage (shader AA).

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "vipro/render/render_def.hpp"

namespace vipro::render {

struct Rgba {
  float r = 0.0f, g = 0.0f, b = 0.0f, a = 1.0f;
};
inline Rgba with_alpha(Rgb c, float a) { return {c.r, c.g, c.b, a}; }

// one vertex: position (px), colour, local coordinates (px from the shape's centre, in its frame;
// for text: atlas uv), half sizes (px), kind (0 rect, 1 disc, 2 text, 3 ring)
struct Vertex {
  float x, y, r, g, b, a, u, v, hx, hy, kind;
};

class Font;

class DrawList {
 public:
  explicit DrawList(const Font* font = nullptr) : font_(font) {}

  void clear() { vertices_.clear(); }
  const std::vector<Vertex>& vertices() const { return vertices_; }

  // filled rectangle centred at (cx, cy), half sizes (hx, hy), rotated by `angle` (rad, counter-
  // clockwise on screen)
  void rect(float cx, float cy, float hx, float hy, float angle, Rgba c);
  void disc(float cx, float cy, float radius, Rgba c);
  void ring(float cx, float cy, float radius, float thickness, Rgba c);
  void line(float x0, float y0, float x1, float y1, float width, Rgba c);
  // polyline through n points (x, y interleaved)
  void polyline(const float* xy, std::size_t n, float width, Rgba c);
  // a filled triangle, without anti-aliasing (outline it with lines for smooth edges)
  void triangle(float x0, float y0, float x1, float y1, float x2, float y2, Rgba c);
  // text is never drawn below this many pixels: smaller, a 640x360 frame's labels are unreadable
  // and thin strokes (the minus of "-1") vanish
  static constexpr float min_text_size = 9.0f;
  // text with its baseline at y; align: 0 left, 0.5 centre, 1 right; returns the width in px
  float text(float x, float y, std::string_view utf8, float size, Rgba c, float align = 0.0f);
  float text_width(std::string_view utf8, float size) const;

 private:
  void quad(float cx, float cy, float hx, float hy, float cosa, float sina, float pad, Rgba c,
            float kind, float khx, float khy);

  const Font* font_;
  std::vector<Vertex> vertices_;
};

// A font that cannot be used: the message says why (missing, not a regular file, too large, not a
// font FreeType can read, glyphs that do not fit the atlas).
class FontError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Glyphs: a TrueType/OpenType font rasterised by FreeType (a parser made for untrusted files) at
// two sizes, 2x oversampled, into one atlas; or stb_easy_font's built-in strokes. The font is read
// only from a regular file of at most 64 MiB.
class Font {
 public:
  // path "": DejaVu Sans, or the built-in strokes when it is not installed. A path the user gave:
  // FontError when it cannot be used (the scene's key is where to say so).
  explicit Font(const std::string& path);
  // the font in `bytes` (the fuzz target's way in); FontError when FreeType cannot use it
  static Font from_bytes(std::vector<std::uint8_t> bytes);
  static Font strokes() { return Font(); }  // the built-in strokes, whatever is installed
  ~Font();
  Font(Font&&) noexcept;
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  bool has_truetype() const { return !atlas_.empty(); }
  const std::vector<std::uint8_t>& atlas() const { return atlas_; }  // R8       (atlas_size^2)
  static constexpr int atlas_size = 512;

  // appends the glyph quads of `utf8` at (x, baseline y) of pixel height `size`
  float layout(std::string_view utf8, float x, float y, float size, Rgba c, std::vector<Vertex>* out) const;

 private:
  Font() = default;
  void rasterise(const std::vector<std::uint8_t>& bytes);  // FontError on failure; nothing kept then
  struct Packed;
  std::vector<std::uint8_t> atlas_;
  Packed* packed_ = nullptr;
};

// Off-screen OpenGL through OSMesa (llvmpipe: no X server, no DISPLAY, no GPU). One context,
// a framebuffer resized to each draw's size, one shader program.
class GlCanvas {
 public:
  GlCanvas(Antialiasing aa, std::int32_t samples, const Font& font);  // throws std::runtime_error
  ~GlCanvas();
  GlCanvas(const GlCanvas&) = delete;
  GlCanvas& operator=(const GlCanvas&) = delete;

  // draws the list on a cleared background and reads back the image, top row first,
  // RGB 8-bit                                                          (height x width x 3)
  void draw(const DrawList& list, std::int32_t width, std::int32_t height, Rgb background);
  void read_rgb(std::vector<std::uint8_t>& out, bool top_first = true);
  std::int32_t samples() const { return samples_; }  // after clamping to GL_MAX_SAMPLES

 private:
  struct Impl;
  Impl* impl_;
  std::int32_t samples_ = 0;
};

}  // namespace vipro::render
