#pragma once
// Internal: text measured and drawn in the figure's font, and the record of every text placed so
// the layout can keep labels apart (and tests can check it did).

#include <cairo.h>

#include <string>
#include <vector>

#include "vipro/figure/draw.hpp"

namespace vipro::figure::detail {

struct Extent {
  double width = 0.0, ascent = 0.0, descent = 0.0;
  double height() const { return ascent + descent; }
};

// One cairo context's font: DejaVu Sans through fontconfig, or a TrueType file through FreeType.
class Text {
 public:
  Text(cairo_t* cr, const Page& page, Layout* layout);
  ~Text();
  Text(const Text&) = delete;
  Text& operator=(const Text&) = delete;

  Extent measure(const std::string& s, double size) const;
  // the longest prefix of s, with "…" added, that fits in `width` (s itself when it fits)
  std::string fit(const std::string& s, double size, double width) const;
  // s with its reference point at (x, y): ax 0 left, 0.5 centre, 1 right; ay 0 top, 0.5 middle,
  // 1 baseline; `vertical` turns it a quarter counter-clockwise about (x, y) (a y axis label).
  // Returns the box it covers and records it.
  TextBox show(const std::string& s, double x, double y, double size, Colour c, double ax, double ay,
               bool vertical = false);
  // the box show() would cover, without drawing
  TextBox box(const std::string& s, double x, double y, double size, double ax, double ay, bool vertical = false) const;
  // whether `b` overlaps a text placed so far (with `gap` pt around each)
  bool collides(const TextBox& b, double gap = 1.0) const;
  double base() const { return base_; }  // the page's font size, pt

 private:
  cairo_t* cr_;
  cairo_font_face_t* face_ = nullptr;
  double base_;
  Layout* layout_;
  std::vector<TextBox> placed_;
};

inline void set_colour(cairo_t* cr, Colour c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

}  // namespace vipro::figure::detail
