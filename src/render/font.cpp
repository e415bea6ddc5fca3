// Text: DejaVu Sans through stb_truetype, or stb_easy_font's strokes when the font is missing.
#include <stb_easy_font.h>
#include <stb_truetype.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "vipro/render/draw.hpp"

namespace vipro::render {

namespace {

// the code points packed besides ASCII: what the heads-up line, axes and figures print
constexpr int extra_codepoints[] = {0x03B4 /*δ*/, 0x03C4 /*τ*/, 0x03BB /*λ*/, 0x03C1 /*ρ*/, 0x2264 /*≤*/,
                                    0x2265 /*≥*/, 0x00B7 /*·*/, 0x00D7 /*×*/, 0x00B1 /*±*/, 0x2013 /*–*/,
                                    0x2192 /*→*/, 0x2713 /*✓*/, 0x00B0 /*°*/};
constexpr int n_extra = static_cast<int>(sizeof extra_codepoints / sizeof extra_codepoints[0]);
constexpr float sizes[2] = {14.0f, 22.0f};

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
  stbtt_packedchar ascii[2][95];
  stbtt_packedchar extra[2][n_extra];
};

Font::Font(const std::string& path) {
  std::string file = path.empty() ? "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf" : path;
  std::ifstream in(file, std::ios::binary);
  if (!in) return;  // the fallback
  ttf_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  atlas_.assign(static_cast<std::size_t>(atlas_size) * atlas_size, 0);
  packed_ = new Packed();
  stbtt_pack_context pc;
  bool ok = stbtt_PackBegin(&pc, atlas_.data(), atlas_size, atlas_size, 0, 1, nullptr) != 0;
  if (ok) {
    stbtt_PackSetOversampling(&pc, 2, 2);
    stbtt_pack_range ranges[4];
    std::memset(ranges, 0, sizeof ranges);
    int* cps = const_cast<int*>(extra_codepoints);
    for (int s = 0; s < 2; ++s) {
      ranges[2 * s] = {sizes[s], 32, nullptr, 95, packed_->ascii[s], 0, 0};
      ranges[2 * s + 1] = {sizes[s], 0, cps, n_extra, packed_->extra[s], 0, 0};
    }
    ok = stbtt_PackFontRanges(&pc, ttf_.data(), 0, ranges, 4) != 0;
    stbtt_PackEnd(&pc);
  }
  if (!ok) {  // not a font stb_truetype can read: the fallback
    atlas_.clear();
    delete packed_;
    packed_ = nullptr;
  }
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
  const int s_index = size > 18.0f ? 1 : 0;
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
