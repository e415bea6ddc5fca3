// Text: a font rasterised by FreeType (DejaVu Sans by default), or stb_easy_font's strokes when no
// font is installed. stb_truetype is used for its glyph-quad arithmetic only (stbtt_GetPackedQuad):
// its own parser is not safe on untrusted font files, so it never reads one.
#include <ft2build.h>
#include FT_FREETYPE_H
#include <stb_easy_font.h>
#include <stb_truetype.h>

#include <cmath>
#include <cstring>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <iterator>

#include "vipro/render/draw.hpp"

namespace vipro::render {

namespace {

// the code points packed besides ASCII: what the heads-up line, axes and figures print
constexpr int extra_codepoints[] = {0x03B4 /*δ*/, 0x03C4 /*τ*/, 0x03BB /*λ*/, 0x03C1 /*ρ*/, 0x2264 /*≤*/,
                                    0x2265 /*≥*/, 0x00B7 /*·*/, 0x00D7 /*×*/, 0x00B1 /*±*/, 0x2013 /*–*/,
                                    0x2192 /*→*/, 0x2713 /*✓*/, 0x00B0 /*°*/};
constexpr int n_extra = static_cast<int>(sizeof extra_codepoints / sizeof extra_codepoints[0]);
// the sizes the atlas holds; text is drawn from the nearest one above it, sampled down. A third,
// small size keeps thin strokes (the minus sign of "-1") in 640x360 frames: from the 14 px glyphs
// a 6 px label is sampled 4x down without mipmaps, and a one-pixel stroke can fall between samples
constexpr int n_sizes = 3;
constexpr float sizes[n_sizes] = {8.0f, 14.0f, 22.0f};

// next code point of a UTF-8 string (invalid bytes come back as '?')
std::uint32_t next_codepoint(std::string_view s, std::size_t& i) {
  const auto b = static_cast<unsigned char>(s[i++]);
  if (b < 0x80) return b;
  int more = (b & 0xE0) == 0xC0 ? 1 : (b & 0xF0) == 0xE0 ? 2 : (b & 0xF8) == 0xF0 ? 3 : -1;
  if (more < 0) return '?';
  std::uint32_t cp = b & (0x3F >> more);
  while (more-- > 0 && i < s.size()) cp = (cp << 6) | (static_cast<unsigned char>(s[i++]) & 0x3F);
  return cp;
}

// ASCII stand-ins for the fallback font
const char* ascii_for(std::uint32_t cp) {
  switch (cp) {
    case 0x03B4: return "d";
    case 0x03C4: return "t";
    case 0x03BB: return "l";
    case 0x03C1: return "r";
    case 0x2264: return "<=";
    case 0x2265: return ">=";
    case 0x00B7: return ".";
    case 0x00D7: return "x";
    case 0x00B1: return "+-";
    case 0x2013: return "-";
    case 0x2192: return "->";
    case 0x2713: return "ok";
    case 0x00B0: return "deg";
    default: return "?";
  }
}

}  // namespace

struct Font::Packed {
  stbtt_packedchar ascii[n_sizes][95];  // stb_truetype's struct: the atlas box and offsets of a glyph
  stbtt_packedchar extra[n_sizes][n_extra];
};

namespace {

constexpr int oversample = 2;  // glyphs rasterised at twice their size, sampled down by the GPU

std::vector<std::uint8_t> read_font_file(const std::string& file) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (!std::filesystem::exists(status)) throw FontError(file + ": no such font file");
  if (!std::filesystem::is_regular_file(status)) throw FontError(file + ": not a regular file, expected a font file");
  const auto size = std::filesystem::file_size(file, ec);
  if (ec || size > max_font_bytes) throw FontError(file + ": larger than 64 MiB, which no font is");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw FontError(file + ": cannot read the font file");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// a shelf packer over the atlas, one pixel apart
struct Shelves {
  int x = 1, y = 1, row = 0;
  bool place(int w, int h, int& px, int& py) {
    if (x + w + 1 > Font::atlas_size) x = 1, y += row + 1, row = 0;
    if (w + 2 > Font::atlas_size || y + h + 1 > Font::atlas_size) return false;
    px = x, py = y;
    x += w + 1;
    row = std::max(row, h);
    return true;
  }
};

struct Library {
  FT_Library lib = nullptr;
  FT_Face face = nullptr;
  ~Library() {
    if (face) FT_Done_Face(face);
    if (lib) FT_Done_FreeType(lib);
  }
};

}  // namespace

Font::Font(const std::string& path) {
  if (path.empty()) {  // the default: DejaVu Sans where it is installed, else the strokes
    const std::string dejavu = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
    try {
      rasterise(read_font_file(dejavu));
    } catch (const FontError&) {
    }
    return;
  }
  rasterise(read_font_file(path));
}

Font Font::from_bytes(std::vector<std::uint8_t> bytes) {
  Font f;
  f.rasterise(bytes);
  return f;
}

Font::Font(Font&& o) noexcept : atlas_(std::move(o.atlas_)), packed_(o.packed_) { o.packed_ = nullptr; }

void Font::rasterise(const std::vector<std::uint8_t>& bytes) {
  Library ft;
  if (FT_Init_FreeType(&ft.lib) != 0) throw FontError("font: FreeType did not start");
  if (bytes.empty() || FT_New_Memory_Face(ft.lib, bytes.data(), static_cast<FT_Long>(bytes.size()), 0, &ft.face) != 0)
    throw FontError("not a font FreeType can read (TrueType or OpenType)");
  if (!FT_IS_SCALABLE(ft.face)) throw FontError("not a scalable font (TrueType or OpenType)");
  auto packed = std::make_unique<Packed>();
  std::vector<std::uint8_t> atlas(static_cast<std::size_t>(atlas_size) * atlas_size, 0);
  Shelves shelves;
  // one glyph at the current size into the atlas; a code point the font lacks takes its '?'
  auto glyph = [&](std::uint32_t cp, stbtt_packedchar& out) {
    FT_UInt index = FT_Get_Char_Index(ft.face, cp);
    if (index == 0) index = FT_Get_Char_Index(ft.face, '?');
    if (FT_Load_Glyph(ft.face, index, FT_LOAD_NO_HINTING | FT_LOAD_RENDER) != 0)
      throw FontError("a glyph FreeType cannot render (U+" + std::to_string(cp) + ")");
    const FT_GlyphSlot g = ft.face->glyph;
    const FT_Bitmap& bm = g->bitmap;
    if (bm.pixel_mode != FT_PIXEL_MODE_GRAY && bm.rows > 0) throw FontError("a glyph that is not a grey bitmap");
    const int w = static_cast<int>(bm.width), h = static_cast<int>(bm.rows);
    int px = 0, py = 0;
    if (!shelves.place(w, h, px, py)) throw FontError("glyphs too large for the atlas");
    for (int r = 0; r < h; ++r)
      std::memcpy(atlas.data() + static_cast<std::size_t>(py + r) * atlas_size + static_cast<std::size_t>(px),
                  bm.buffer + static_cast<std::ptrdiff_t>(r) * bm.pitch, static_cast<std::size_t>(w));
    const float k = 1.0f / oversample;
    out.x0 = static_cast<unsigned short>(px), out.y0 = static_cast<unsigned short>(py);
    out.x1 = static_cast<unsigned short>(px + w), out.y1 = static_cast<unsigned short>(py + h);
    out.xoff = static_cast<float>(g->bitmap_left) * k, out.yoff = -static_cast<float>(g->bitmap_top) * k;
    out.xoff2 = out.xoff + static_cast<float>(w) * k, out.yoff2 = out.yoff + static_cast<float>(h) * k;
    out.xadvance = static_cast<float>(g->advance.x) / 64.0f * k;
  };
  // a size is the height from the lowest descender to the highest ascender, as the layout (and
  // stb_truetype's ScaleForPixelHeight before FreeType) counts it, not the em
  const double line_units = static_cast<double>(ft.face->ascender) - static_cast<double>(ft.face->descender);
  if (!(line_units > 0.0)) throw FontError("a font without ascender and descender");
  const double em_per_height = static_cast<double>(ft.face->units_per_EM) / line_units;
  for (int s = 0; s < n_sizes; ++s) {
    const double em_pixels = sizes[s] * oversample * em_per_height;
    if (!(em_pixels > 1.0 && em_pixels < 1000.0) ||
        FT_Set_Char_Size(ft.face, 0, static_cast<FT_F26Dot6>(em_pixels * 64.0 + 0.5), 72, 72) != 0)
      throw FontError("a font FreeType cannot scale");
    for (int c = 0; c < 95; ++c) glyph(static_cast<std::uint32_t>(32 + c), packed->ascii[s][c]);
    for (int e = 0; e < n_extra; ++e) glyph(static_cast<std::uint32_t>(extra_codepoints[e]), packed->extra[s][e]);
  }
  atlas_ = std::move(atlas);
  packed_ = packed.release();
}

Font::~Font() { delete packed_; }

float Font::layout(std::string_view s, float x, float y, float size, Rgba c, std::vector<Vertex>* out) const {
  const float x0 = x;
  if (!packed_) {
    // stb_easy_font: 4-vertex quads of (x, y, z, colour) for a ~12 px high font at scale 1
    std::string ascii;
    for (std::size_t i = 0; i < s.size();) {
      const std::uint32_t cp = next_codepoint(s, i);
      if (cp < 128) ascii += static_cast<char>(cp);
      else ascii += ascii_for(cp);
    }
    const float scale = size / 12.0f;
    const float width = static_cast<float>(stb_easy_font_width(ascii.data())) * scale;
    if (!out) return width;
    static thread_local std::vector<char> buf;
    buf.resize(ascii.size() * 300 + 1024);
    unsigned char col[4] = {0, 0, 0, 255};
    const int quads = stb_easy_font_print(0.0f, 0.0f, ascii.data(), col, buf.data(), static_cast<int>(buf.size()));
    for (int q = 0; q < quads; ++q) {
      const auto* v = reinterpret_cast<const float*>(buf.data() + static_cast<std::ptrdiff_t>(q) * 64);
      const float ax = v[0] * scale, ay = v[1] * scale, bx = v[8] * scale, by = v[9] * scale;  // corners 0 and 2
      const float hx = (bx - ax) / 2.0f, hy = (by - ay) / 2.0f;
      const float cx = x + ax + hx, cy = y - 0.75f * size + ay + hy;
      for (int k : {0, 1, 2, 0, 2, 3}) {
        const float lx = (k == 1 || k == 2) ? hx + 0.5f : -hx - 0.5f;
        const float ly = (k >= 2) ? hy + 0.5f : -hy - 0.5f;
        out->push_back({cx + lx, cy + ly, c.r, c.g, c.b, c.a, lx, ly, hx + 0.5f, hy + 0.5f, 0.0f});
      }
    }
    return width;
  }
  const int s_index = size > 18.0f ? 2 : size > 10.0f ? 1 : 0;
  const float scale = size / sizes[s_index];
  float pen = 0.0f, base = 0.0f;  // in packed-size pixels, relative to (x, y)
  for (std::size_t i = 0; i < s.size();) {
    const std::uint32_t cp = next_codepoint(s, i);
    const stbtt_packedchar* pc = nullptr;
    int idx = 0;
    if (cp >= 32 && cp < 127) {
      pc = packed_->ascii[s_index];
      idx = static_cast<int>(cp) - 32;
    } else {
      for (int e = 0; e < n_extra; ++e)
        if (static_cast<std::uint32_t>(extra_codepoints[e]) == cp) pc = packed_->extra[s_index], idx = e;
      if (!pc) pc = packed_->ascii[s_index], idx = '?' - 32;
    }
    stbtt_aligned_quad q;
    stbtt_GetPackedQuad(pc, atlas_size, atlas_size, idx, &pen, &base, &q, 0);
    if (!out) continue;
    const float X0 = x + q.x0 * scale, X1 = x + q.x1 * scale, Y0 = y + q.y0 * scale, Y1 = y + q.y1 * scale;
    const Vertex v[4] = {{X0, Y0, c.r, c.g, c.b, c.a, q.s0, q.t0, 0, 0, 2.0f},
                         {X1, Y0, c.r, c.g, c.b, c.a, q.s1, q.t0, 0, 0, 2.0f},
                         {X1, Y1, c.r, c.g, c.b, c.a, q.s1, q.t1, 0, 0, 2.0f},
                         {X0, Y1, c.r, c.g, c.b, c.a, q.s0, q.t1, 0, 0, 2.0f}};
    for (int k : {0, 1, 2, 0, 2, 3}) out->push_back(v[k]);
  }
  return pen * scale + (x - x0);
}

}  // namespace vipro::render
