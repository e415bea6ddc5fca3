// The figure's font and its text: measured before anything is placed, drawn where the layout put it.
#include "text.hpp"

#include <cairo-ft.h>
#include <ft2build.h>
#include <numbers>
#include FT_FREETYPE_H

#include <stdexcept>

namespace vipro::figure::detail {

namespace {

struct FreeTypeFace {
  FT_Library library;
  FT_Face face;
};

void release(void* p) {
  auto* f = static_cast<FreeTypeFace*>(p);
  FT_Done_Face(f->face);
  FT_Done_FreeType(f->library);
  delete f;
}

}  // namespace

Text::Text(cairo_t* cr, const Page& page, Layout* layout) : cr_(cr), base_(page.font_pt), layout_(layout) {
  if (page.font_file.empty()) {
    cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  } else {
    FT_Library lib = nullptr;
    FT_Face face = nullptr;
    if (FT_Init_FreeType(&lib) != 0) throw std::runtime_error("figures: FreeType did not start");
    if (FT_New_Face(lib, page.font_file.c_str(), 0, &face) != 0) {
      FT_Done_FreeType(lib);
      throw std::runtime_error(page.font_file + ": not a font FreeType can read");
    }
    face_ = cairo_ft_font_face_create_for_ft_face(face, 0);
    // FreeType's face lives as long as cairo's: a PDF or SVG embeds the glyphs when its surface
    // is finished, after this Text has gone
    static cairo_user_data_key_t key;
    auto* held = new FreeTypeFace{lib, face};
    if (cairo_font_face_set_user_data(face_, &key, held, release) != CAIRO_STATUS_SUCCESS) {
      release(held);
      cairo_font_face_destroy(face_);
      throw std::runtime_error("figures: cairo could not hold the font");
    }
    cairo_set_font_face(cr_, face_);
  }
  // outlines as they are: hinting would move glyphs by device pixel and make the PNG's layout
  // differ from the vector files'
  cairo_font_options_t* o = cairo_font_options_create();
  cairo_font_options_set_hint_style(o, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(o, CAIRO_HINT_METRICS_OFF);
  cairo_set_font_options(cr_, o);
  cairo_font_options_destroy(o);
}

Text::~Text() {
  if (face_) cairo_font_face_destroy(face_);  // the context and the surface keep their references
}

Extent Text::measure(const std::string& s, double size) const {
  cairo_set_font_size(cr_, size);
  cairo_text_extents_t te;
  cairo_font_extents_t fe;
  cairo_text_extents(cr_, s.c_str(), &te);
  cairo_font_extents(cr_, &fe);
  // the font's ascent and descent, not the string's: labels on one line share a baseline and height
  return {te.x_advance, fe.ascent * 0.8, fe.descent * 0.8};
}

std::string Text::fit(const std::string& s, double size, double width) const {
  if (measure(s, size).width <= width) return s;
  std::string cut = s;
  while (!cut.empty()) {
    // drop one UTF-8 character
    std::size_t n = cut.size() - 1;
    while (n > 0 && (static_cast<unsigned char>(cut[n]) & 0xC0) == 0x80) --n;
    cut.resize(n);
    if (measure(cut + "…", size).width <= width) return cut + "…";
  }
  return "";
}

TextBox Text::box(const std::string& s, double x, double y, double size, double ax, double ay, bool vertical) const {
  const Extent e = measure(s, size);
  // in the text's own frame: along = the reading direction, across = down the glyphs
  const double a0 = -ax * e.width, a1 = a0 + e.width;
  // the baseline below y: the ascent for ay = 0 (top), half the height less for 0.5, 0 for 1
  const double middle = e.ascent - e.height() / 2;
  const double baseline = ay <= 0.5 ? e.ascent - ay * e.height() : middle * (2.0 - 2.0 * ay);
  const double c0 = baseline - e.ascent, c1 = baseline + e.descent;  // across, relative to y
  TextBox b{s, 0, 0, 0, 0};
  if (!vertical) {
    b.x0 = x + a0, b.x1 = x + a1, b.y0 = y + c0, b.y1 = y + c1;
  } else {  // reading upwards: along is -y, across is +x
    b.x0 = x + c0, b.x1 = x + c1, b.y0 = y - a1, b.y1 = y - a0;
  }
  return b;
}

TextBox Text::show(const std::string& s, double x, double y, double size, Colour c, double ax, double ay, bool vertical) {
  const TextBox b = box(s, x, y, size, ax, ay, vertical);
  if (s.empty()) return b;
  const Extent e = measure(s, size);
  const double baseline = vertical ? b.x0 + e.ascent : b.y0 + e.ascent;
  cairo_save(cr_);
  set_colour(cr_, c);
  if (!vertical) {
    cairo_move_to(cr_, b.x0, baseline);
  } else {
    cairo_translate(cr_, baseline, b.y1);
    cairo_rotate(cr_, -std::numbers::pi / 2.0);
    cairo_move_to(cr_, 0, 0);
  }
  cairo_show_text(cr_, s.c_str());
  cairo_restore(cr_);
  placed_.push_back(b);
  if (layout_) layout_->texts.push_back(b);
  return b;
}

bool Text::collides(const TextBox& b, double gap) const {
  for (const TextBox& p : placed_)
    if (b.x0 < p.x1 + gap && p.x0 < b.x1 + gap && b.y0 < p.y1 + gap && p.y0 < b.y1 + gap) return true;
  return false;
}

}  // namespace vipro::figure::detail
