// A panel's contents inside its box, and its legend and colour bar beside it.
#include "content.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vipro::figure::detail {

namespace {

constexpr Colour grid_ink{0.90f, 0.90f, 0.90f};
constexpr double min_strip = 3.0;  // pt

void dash(cairo_t* cr, bool on, double width) {
  if (!on) {
    cairo_set_dash(cr, nullptr, 0, 0);
    return;
  }
  const double d[2] = {4.0 * std::max(0.6, width), 2.5 * std::max(0.6, width)};
  cairo_set_dash(cr, d, 2, 0);
}

// the points of a line as drawn: a long series keeps, in each of about 2 buckets per point of the
// box's width, its first, lowest, highest and last points, which is what a stroke can show
std::vector<std::pair<double, double>> drawn_points(const Line& l, const Frame& f) {
  std::vector<std::pair<double, double>> out;
  const std::size_t n = std::min(l.x.size(), l.y.size());
  const auto buckets = static_cast<std::size_t>(std::max(16.0, 2.0 * f.width()));
  const bool thin = n > 4 * buckets;
  out.reserve(thin ? 4 * buckets : n);
  std::size_t i = 0;
  while (i < n) {
    if (!std::isfinite(l.y[i]) || !std::isfinite(l.x[i]) || (f.log_y && !(l.y[i] > 0))) {
      out.emplace_back(NAN, NAN);
      ++i;
      continue;
    }
    if (!thin) {
      out.emplace_back(f.px(l.x[i]), f.py(l.y[i]));
      ++i;
      continue;
    }
    const double bx = std::floor((f.px(l.x[i]) - f.left) * 2.0);
    std::size_t lo = i, hi = i, j = i;
    while (j < n && std::isfinite(l.y[j]) && std::isfinite(l.x[j]) && !(f.log_y && !(l.y[j] > 0)) &&
           std::floor((f.px(l.x[j]) - f.left) * 2.0) == bx) {
      if (l.y[j] < l.y[lo]) lo = j;
      if (l.y[j] > l.y[hi]) hi = j;
      ++j;
    }
    const std::size_t keep[4] = {i, std::min(lo, hi), std::max(lo, hi), j - 1};
    for (std::size_t k = 0; k < 4; ++k)
      if (k == 0 || keep[k] != keep[k - 1]) out.emplace_back(f.px(l.x[keep[k]]), f.py(l.y[keep[k]]));
    i = j;
  }
  return out;
}

void stroke_line(cairo_t* cr, const Line& l, const Frame& f) {
  bool pen = false;
  for (const auto& [x, y] : drawn_points(l, f)) {
    if (std::isnan(x)) {
      pen = false;
      continue;
    }
    if (pen) cairo_line_to(cr, x, y);
    else cairo_move_to(cr, x, y);
    pen = true;
  }
  set_colour(cr, l.colour);
  cairo_set_line_width(cr, l.width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  dash(cr, l.dashed, l.width);
  cairo_stroke(cr);
  dash(cr, false, 0);
}

void fill_band(cairo_t* cr, const Band& b, const Frame& f) {
  const std::size_t n = std::min({b.x.size(), b.lo.size(), b.hi.size()});
  if (n == 0) return;
  cairo_move_to(cr, f.px(b.x[0]), f.py(b.hi[0]));
  for (std::size_t i = 1; i < n; ++i) cairo_line_to(cr, f.px(b.x[i]), f.py(b.hi[i]));
  for (std::size_t i = n; i-- > 0;) cairo_line_to(cr, f.px(b.x[i]), f.py(b.lo[i]));
  cairo_close_path(cr);
  set_colour(cr, b.colour);
  cairo_fill(cr);
}

void draw_shape(cairo_t* cr, const Shape& s, const Frame& f) {
  set_colour(cr, s.fill);
  if (s.kind == Shape::Kind::disc) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, f.px(s.cx), f.py(s.cy), std::fabs(f.px(s.cx + s.radius) - f.px(s.cx)), 0, 2.0 * std::numbers::pi);
    cairo_fill(cr);
    return;
  }
  for (std::size_t i = 0; i + 1 < s.xy.size(); i += 2)
    (i == 0 ? cairo_move_to : cairo_line_to)(cr, f.px(s.xy[i]), f.py(s.xy[i + 1]));
  if (s.kind == Shape::Kind::polygon) {
    cairo_close_path(cr);
    cairo_fill(cr);
  } else {
    cairo_set_line_width(cr, 2.0);
    cairo_stroke(cr);
  }
}

void draw_map(cairo_t* cr, const HeatMap& m, const Frame& f) {
  if (m.nx <= 0 || m.ny <= 0 || m.values.size() < static_cast<std::size_t>(m.nx) * static_cast<std::size_t>(m.ny)) return;
  const double cw = (m.x_hi - m.x_lo) / m.nx, ch = (m.y_hi - m.y_lo) / m.ny;
  auto at = [&](int i, int j) { return m.values[static_cast<std::size_t>(j) * static_cast<std::size_t>(m.nx) + static_cast<std::size_t>(i)]; };
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);  // cells edge to edge, no seams
  for (int j = 0; j < m.ny; ++j)
    for (int i = 0; i < m.nx; ++i) {
      const double x0 = f.px(m.x_lo + i * cw), x1 = f.px(m.x_lo + (i + 1) * cw);
      const double y0 = f.py(m.y_lo + (j + 1) * ch), y1 = f.py(m.y_lo + j * ch);
      cairo_rectangle(cr, x0, y0, x1 - x0, y1 - y0);
      set_colour(cr, m.colour_of(at(i, j)));
      cairo_fill(cr);
    }
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
  if (!m.has_contour) return;
  for (int j = 0; j < m.ny; ++j)
    for (int i = 0; i < m.nx; ++i) {
      const bool below = at(i, j) < m.contour;
      const double x1 = m.x_lo + (i + 1) * cw, y1 = m.y_lo + (j + 1) * ch;
      if (i + 1 < m.nx && (at(i + 1, j) < m.contour) != below) {
        cairo_move_to(cr, f.px(x1), f.py(y1 - ch));
        cairo_line_to(cr, f.px(x1), f.py(y1));
      }
      if (j + 1 < m.ny && (at(i, j + 1) < m.contour) != below) {
        cairo_move_to(cr, f.px(x1 - cw), f.py(y1));
        cairo_line_to(cr, f.px(x1), f.py(y1));
      }
    }
  set_colour(cr, {0, 0, 0, 1});
  cairo_set_line_width(cr, 1.5);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
  cairo_stroke(cr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
}

// the legend's entries, in order: lines, bands, strips, rugs, keys
struct Entry {
  std::string label;
  enum class Kind { line, swatch, marker, rug } kind = Kind::line;
  Colour colour;
  bool dashed = false, filled = true;
  Point::Shape shape = Point::Shape::circle;
};

std::vector<Entry> entries(const Panel& p) {
  std::vector<Entry> e;
  if (!p.legend) return e;
  for (const Line& l : p.lines)
    if (!l.label.empty()) e.push_back({l.label, Entry::Kind::line, l.colour, l.dashed});
  for (const Band& b : p.bands)
    if (!b.label.empty()) e.push_back({b.label, Entry::Kind::swatch, b.colour});
  for (const Strip& s : p.strips)
    if (!s.label.empty()) e.push_back({s.label, s.hi > s.lo ? Entry::Kind::swatch : Entry::Kind::line, s.colour});
  for (const Rug& r : p.rugs)
    if (!r.label.empty()) e.push_back({r.label, Entry::Kind::rug, r.colour});
  for (const Key& k : p.keys)
    e.push_back({k.label, k.swatch ? Entry::Kind::swatch : Entry::Kind::marker, k.colour, false, k.filled, k.shape});
  return e;
}

constexpr double swatch = 14.0, legend_gap = 4.0, column_gap = 10.0;

double row_height(const Text& t) { return 1.35 * t.base(); }

std::size_t rows_per_column(const Text& t, std::size_t n, double box_height) {
  const auto fit = static_cast<std::size_t>(std::max(1.0, std::floor(box_height / row_height(t))));
  return std::min(n, fit);
}

}  // namespace

void draw_marker(cairo_t* cr, Point::Shape shape, double x, double y, double size, Colour c, bool filled) {
  const double r = size / 2;
  cairo_new_path(cr);
  switch (shape) {
    case Point::Shape::circle: cairo_arc(cr, x, y, r, 0, 2.0 * std::numbers::pi); break;
    case Point::Shape::square: cairo_rectangle(cr, x - r * 0.9, y - r * 0.9, 1.8 * r, 1.8 * r); break;
    case Point::Shape::diamond:
      cairo_move_to(cr, x, y - r * 1.2), cairo_line_to(cr, x + r, y), cairo_line_to(cr, x, y + r * 1.2),
          cairo_line_to(cr, x - r, y), cairo_close_path(cr);
      break;
    case Point::Shape::cross:
      cairo_move_to(cr, x - r, y - r), cairo_line_to(cr, x + r, y + r), cairo_move_to(cr, x + r, y - r),
          cairo_line_to(cr, x - r, y + r);
      filled = false;
      break;
  }
  set_colour(cr, c);
  if (filled) {
    cairo_fill_preserve(cr);
    set_colour(cr, {1, 1, 1, 0.9f});
    cairo_set_line_width(cr, 0.6);
  } else {
    cairo_set_line_width(cr, 1.2);
  }
  cairo_stroke(cr);
}

void draw_content(cairo_t* cr, const Panel& p, const Frame& f, const std::vector<Tick>& xt, const std::vector<Tick>& yt) {
  cairo_save(cr);
  cairo_rectangle(cr, f.left, f.top, f.width(), f.height());
  cairo_clip(cr);
  for (const HeatMap& m : p.maps) draw_map(cr, m, f);
  if (p.maps.empty()) {
    for (const Tick& t : xt) cairo_move_to(cr, f.px(t.value), f.top), cairo_line_to(cr, f.px(t.value), f.bottom);
    for (const Tick& t : yt) cairo_move_to(cr, f.left, f.py(t.value)), cairo_line_to(cr, f.right, f.py(t.value));
    set_colour(cr, grid_ink);
    cairo_set_line_width(cr, 0.5);
    cairo_stroke(cr);
  }
  for (const Strip& s : p.strips) {
    set_colour(cr, s.colour);
    if (s.hi > s.lo) {
      // at least min_strip pt tall: a band of ±τ is often thinner than a line at the states' scale
      const double mid = (f.py(s.hi) + f.py(s.lo)) / 2, half = std::max(min_strip / 2, (f.py(s.lo) - f.py(s.hi)) / 2);
      cairo_rectangle(cr, f.left, mid - half, f.width(), 2 * half);
      cairo_fill(cr);
    } else {
      cairo_move_to(cr, f.left, f.py(s.lo)), cairo_line_to(cr, f.right, f.py(s.lo));
      cairo_set_line_width(cr, 1.0);
      cairo_stroke(cr);
    }
  }
  for (const Band& b : p.bands) fill_band(cr, b, f);
  for (const Shape& s : p.shapes) draw_shape(cr, s, f);
  for (const Line& l : p.lines) stroke_line(cr, l, f);
  for (const Rug& r : p.rugs) {
    for (double x : r.x) cairo_move_to(cr, f.px(x), f.bottom), cairo_line_to(cr, f.px(x), f.bottom - 6.0);
    set_colour(cr, r.colour);
    cairo_set_line_width(cr, 0.8);
    cairo_stroke(cr);
  }
  for (const Point& q : p.points) draw_marker(cr, q.shape, f.px(q.x), f.py(q.y), q.size, q.colour, q.filled);
  cairo_restore(cr);
}

namespace {

// the legend's grid: entries fill columns of `rows`, each column as wide as its widest label
struct LegendGrid {
  std::size_t rows = 0;
  std::vector<double> column_x;  // each column's left edge, from the legend's
  std::vector<std::string> note;  // the note's lines
  double width = 0.0, height = 0.0;
};

// words of `text` in lines no wider than `width` (a word wider than that gets a line of its own);
// "τ = 0.0195" is one word: a line never ends or starts at an '='
std::vector<std::string> wrap(const Text& t, const std::string& text, double size, double width) {
  std::vector<std::string> lines;
  std::string line, word;
  auto glued = [&](std::size_t i) {  // the space at i joins its neighbours
    return (i + 1 < text.size() && text[i + 1] == '=') || (i > 0 && text[i - 1] == '=');
  };
  auto flush_word = [&] {
    if (word.empty()) return;
    const std::string longer = line.empty() ? word : line + " " + word;
    if (!line.empty() && t.measure(longer, size).width > width) lines.push_back(line), line = word;
    else line = longer;
    word.clear();
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == ' ' && !glued(i)) flush_word();
    else word += text[i];
  }
  flush_word();
  if (!line.empty()) lines.push_back(line);
  return lines;
}

constexpr double note_scale = 0.9;  // the note's text, of the base size

LegendGrid legend_grid(const Text& t, const Panel& p, const std::vector<Entry>& e, double box_height) {
  LegendGrid g;
  if (e.empty() && p.legend_note.empty()) return g;
  const double h = row_height(t);
  // the note wraps to the entries' width (at least 110 pt), and the entries fill what is left
  double entries_width = 0.0;
  for (const Entry& en : e) entries_width = std::max(entries_width, swatch + legend_gap + t.measure(en.label, t.base()).width);
  if (!p.legend_note.empty()) g.note = wrap(t, p.legend_note, note_scale * t.base(), std::max(110.0, entries_width));
  const double note_height = static_cast<double>(g.note.size()) * h;
  g.rows = e.empty() ? 0 : rows_per_column(t, e.size(), box_height - note_height);
  double x = 0.0;
  for (std::size_t first = 0; first < e.size(); first += g.rows) {
    double widest = 0.0;
    for (std::size_t k = first; k < std::min(e.size(), first + g.rows); ++k)
      widest = std::max(widest, t.measure(e[k].label, t.base()).width);
    g.column_x.push_back(x);
    x += swatch + legend_gap + widest + column_gap;
  }
  g.width = std::max(0.0, x - column_gap);
  for (const std::string& line : g.note) g.width = std::max(g.width, t.measure(line, note_scale * t.base()).width);
  g.height = static_cast<double>(g.rows) * h + note_height;
  return g;
}

}  // namespace

Size legend_size(const Text& t, const Panel& p, double box_height) {
  const LegendGrid g = legend_grid(t, p, entries(p), box_height);
  return {g.width, g.height};
}

void draw_legend(cairo_t* cr, Text& t, const Panel& p, double x, double top, double box_height) {
  const std::vector<Entry> e = entries(p);
  const LegendGrid g = legend_grid(t, p, e, box_height);
  const double h = row_height(t);
  for (std::size_t k = 0; k < e.size(); ++k) {
    const double cx = x + g.column_x[k / g.rows];
    const double cy = top + (static_cast<double>(k % g.rows) + 0.5) * h;
    const Entry& en = e[k];
    switch (en.kind) {
      case Entry::Kind::line:
        cairo_move_to(cr, cx, cy), cairo_line_to(cr, cx + swatch, cy);
        set_colour(cr, en.colour);
        cairo_set_line_width(cr, 1.6);
        dash(cr, en.dashed, 0.8);
        cairo_stroke(cr);
        dash(cr, false, 0);
        break;
      case Entry::Kind::swatch:
        cairo_rectangle(cr, cx, cy - 0.3 * h, swatch, 0.6 * h);
        set_colour(cr, en.colour);
        cairo_fill(cr);
        break;
      case Entry::Kind::rug:
        cairo_move_to(cr, cx + swatch / 2, cy - 0.3 * h), cairo_line_to(cr, cx + swatch / 2, cy + 0.3 * h);
        set_colour(cr, en.colour);
        cairo_set_line_width(cr, 1.0);
        cairo_stroke(cr);
        break;
      case Entry::Kind::marker: draw_marker(cr, en.shape, cx + swatch / 2, cy, 5.0, en.colour, en.filled); break;
    }
    t.show(en.label, cx + swatch + legend_gap, cy, t.base(), ink, 0.0, 0.5);
  }
  for (std::size_t k = 0; k < g.note.size(); ++k)
    t.show(g.note[k], x, top + (static_cast<double>(g.rows + k) + 0.5) * h, note_scale * t.base(), faint, 0.0, 0.5);
}

namespace {
constexpr double bar_width = 10.0;
}

// the panel's colour bar: its heat map's, else its own (empty colour: none)
ColourBar bar_of(const Panel& p) {
  if (!p.maps.empty() && p.maps.front().bar_colour)
    return {p.maps.front().bar_colour, p.maps.front().bar_ticks, p.maps.front().bar_label};
  return p.bar;
}

Size colour_bar_size(const Text& t, const Panel& p) {
  const ColourBar b = bar_of(p);
  if (!b.colour) return {};
  double widest = 0.0;
  for (const auto& tick : b.ticks) widest = std::max(widest, t.measure(tick.second, t.base()).width);
  return {bar_width + 4.0 + widest + (b.label.empty() ? 0.0 : 4.0 + t.measure("M", t.base()).height()), 0.0};
}

void draw_colour_bar(cairo_t* cr, Text& t, const Panel& p, double x, double top, double bottom) {
  const ColourBar m = bar_of(p);
  if (!m.colour) return;
  const int slices = 128;
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  for (int q = 0; q < slices; ++q) {
    const double t0 = static_cast<double>(q) / slices, t1 = static_cast<double>(q + 1) / slices;
    const double y0 = bottom - t1 * (bottom - top), y1 = bottom - t0 * (bottom - top);
    cairo_rectangle(cr, x, y0, bar_width, y1 - y0);
    set_colour(cr, m.colour((t0 + t1) / 2));
    cairo_fill(cr);
  }
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
  cairo_rectangle(cr, x, top, bar_width, bottom - top);
  set_colour(cr, ink);
  cairo_set_line_width(cr, 0.6);
  cairo_stroke(cr);
  for (const auto& [at, label] : m.ticks) {
    const double y = bottom - at * (bottom - top);
    cairo_move_to(cr, x + bar_width, y), cairo_line_to(cr, x + bar_width + 3.0, y);
    cairo_stroke(cr);
    t.show(label, x + bar_width + 4.0, y, t.base(), ink, 0.0, 0.5);
  }
  if (!m.label.empty()) {
    double widest = 0.0;
    for (const auto& tick : m.ticks) widest = std::max(widest, t.measure(tick.second, t.base()).width);
    t.show(m.label, x + bar_width + 8.0 + widest, (top + bottom) / 2, t.base(), ink, 0.5, 0.0, true);
  }
}

}  // namespace vipro::figure::detail
