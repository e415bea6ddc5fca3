// A figure laid out on its page and drawn by cairo into PNG, SVG or PDF from one code path: panels
// in a grid whose margins are measured from their labels, legends and colour bars beside the
// boxes, mark labels placed where they overlap nothing.
#include "vipro/figure/draw.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string_view>
#include <stdexcept>

#include "content.hpp"
#include "vipro/core/stop.hpp"
#include "vipro/io/files.hpp"

namespace vipro::figure {

const char* extension(Format f) {
  switch (f) {
    case Format::png: return "png";
    case Format::svg: return "svg";
    case Format::pdf: return "pdf";
  }
  return "png";
}

namespace detail {
namespace {

constexpr double pad = 6.0, tick_length = 3.0;

// the room a panel's labels need around its box
struct Margins {
  double left = 0, right = 0, top = 0, bottom = 0;
};

struct PanelLayout {
  Frame frame;
  std::vector<Tick> xt, yt;
  std::vector<Tick> x2t;  // the secondary x axis's, in its unit (Axis::secondary)
  bool x_labels = true;  // tick labels and the axis label under the box (not above a shared axis)
};

double title_size(const Text& t) { return 1.1 * t.base(); }

bool has_secondary(const Panel& p) { return p.x.secondary.scale > 0.0; }

// the room the secondary x axis takes above the box: its ticks, their labels and its label
double secondary_height(const Text& t, const Panel& p) {
  if (!has_secondary(p)) return 0.0;
  const double line = t.measure("Mg", t.base()).height();
  return tick_length + 2.0 + line + (p.x.secondary.label.empty() ? 0.0 : line + 4.0);
}

// legend_height: the height the legend may fill (its panel's box, or with share_x the column's)
Margins margins(const Text& t, const Panel& p, const PanelLayout& l, double cell_height, double legend_height) {
  Margins m;
  double widest = 0.0;
  for (const Tick& k : l.yt) widest = std::max(widest, t.measure(k.label, t.base()).width);
  const double line = t.measure("Mg", t.base()).height();
  m.left = pad + tick_length + 2.0 + widest + (p.y.label.empty() ? 0.0 : line + 4.0);
  m.bottom = pad + tick_length + (l.x_labels ? 2.0 + line + (p.x.label.empty() ? 0.0 : line + 4.0) : 0.0);
  m.top = pad + (p.title.empty() ? 0.0 : t.measure(p.title, title_size(t)).height() + 4.0) + secondary_height(t, p);
  const double box_height = legend_height > 0 ? legend_height : std::max(20.0, cell_height - m.top - m.bottom);
  const Size legend = legend_size(t, p, box_height), bar = colour_bar_size(t, p);
  m.right = pad + (legend.width > 0 ? legend.width + 8.0 : 0.0) + (bar.width > 0 ? bar.width + 8.0 : 0.0);
  // the last x tick's label is centred on the box's right edge: half of it lies beyond
  if (l.x_labels) {
    const std::string last = l.xt.empty() ? tick_label(l.frame.x_hi, std::fabs(l.frame.x_hi - l.frame.x_lo) / 5) : l.xt.back().label;
    m.right = std::max(m.right, pad + t.measure(last, t.base()).width / 2);
  }
  if (!l.x2t.empty()) m.right = std::max(m.right, pad + t.measure(l.x2t.back().label, t.base()).width / 2);
  return m;
}

// where a mark's label goes: beside its line at the top of the box, in the first free place of
// the top three rows right of the line, then of those left of it, then any lower row; "" when no
// place is free (the line is drawn without a label)
void place_mark_label(Text& t, const Mark& m, const Frame& f, double size) {
  const double x = f.px(m.x), h = t.measure(m.label, size).height() + 2.0;
  const int rows = static_cast<int>(std::floor((f.height() - 4.0) / h));
  auto try_at = [&](int row, int side) {
    const double y = f.top + 2.0 + row * h, ax = side == 0 ? 0.0 : 1.0, at = side == 0 ? x + 3.0 : x - 3.0;
    const TextBox b = t.box(m.label, at, y, size, ax, 0.0);
    if (b.x0 < f.left + 1.0 || b.x1 > f.right - 1.0 || b.y1 > f.bottom - 1.0 || t.collides(b)) return false;
    t.show(m.label, at, y, size, m.colour, ax, 0.0);
    return true;
  };
  for (int side : {0, 1})
    for (int row = 0; row < std::min(3, rows); ++row)
      if (try_at(row, side)) return;
  for (int row = 3; row < rows; ++row)
    for (int side : {0, 1})
      if (try_at(row, side)) return;
}

void draw_marks(cairo_t* cr, Text& t, const Panel& p, const Frame& f) {
  for (const Mark& m : p.marks) {
    if (!(m.x >= std::min(f.x_lo, f.x_hi) && m.x <= std::max(f.x_lo, f.x_hi))) continue;
    const double x = f.px(m.x);
    const double d[2] = {3.0, 2.0};
    cairo_set_dash(cr, d, 2, 0);
    cairo_move_to(cr, x, f.top), cairo_line_to(cr, x, f.bottom);
    set_colour(cr, m.colour);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  for (const Mark& m : p.marks)
    if (!m.label.empty() && m.x >= std::min(f.x_lo, f.x_hi) && m.x <= std::max(f.x_lo, f.x_hi))
      place_mark_label(t, m, f, 0.9 * t.base());
}

void draw_axes(cairo_t* cr, Text& t, const Panel& p, const PanelLayout& l) {
  const Frame& f = l.frame;
  set_colour(cr, ink);
  cairo_set_line_width(cr, 0.8);
  cairo_rectangle(cr, f.left, f.top, f.width(), f.height());
  cairo_stroke(cr);
  for (const Tick& k : l.xt) cairo_move_to(cr, f.px(k.value), f.bottom), cairo_line_to(cr, f.px(k.value), f.bottom + tick_length);
  for (const Tick& k : l.yt) cairo_move_to(cr, f.left, f.py(k.value)), cairo_line_to(cr, f.left - tick_length, f.py(k.value));
  cairo_set_line_width(cr, 0.6);
  cairo_stroke(cr);
  double widest = 0.0;
  for (const Tick& k : l.yt) {
    const TextBox b = t.show(k.label, f.left - tick_length - 2.0, f.py(k.value), t.base(), ink, 1.0, 0.5);
    widest = std::max(widest, b.x1 - b.x0);
  }
  double below = f.bottom + tick_length + 2.0;
  if (l.x_labels) {
    double lowest = below;
    for (const Tick& k : l.xt) lowest = std::max(lowest, t.show(k.label, f.px(k.value), below, t.base(), ink, 0.5, 0.0).y1);
    if (!p.x.label.empty()) t.show(p.x.label, (f.left + f.right) / 2, lowest + 4.0, t.base(), ink, 0.5, 0.0);
  }
  if (!p.y.label.empty())
    t.show(t.fit(p.y.label, t.base(), f.height()), f.left - tick_length - 2.0 - widest - 4.0, (f.top + f.bottom) / 2,
           t.base(), ink, 0.5, 1.0, true);
  if (has_secondary(p)) {  // along the top: ticks up, their labels, the axis's label above them
    const double scale = p.x.secondary.scale;
    set_colour(cr, ink);
    cairo_set_line_width(cr, 0.6);
    for (const Tick& k : l.x2t) cairo_move_to(cr, f.px(k.value / scale), f.top), cairo_line_to(cr, f.px(k.value / scale), f.top - tick_length);
    cairo_stroke(cr);
    double highest = f.top - tick_length - 2.0;
    for (const Tick& k : l.x2t)
      highest = std::min(highest, t.show(k.label, f.px(k.value / scale), f.top - tick_length - 2.0, t.base(), ink, 0.5, 1.0).y0);
    if (!p.x.secondary.label.empty())
      t.show(p.x.secondary.label, (f.left + f.right) / 2, highest - 4.0, t.base(), ink, 0.5, 1.0);
  }
  if (!p.title.empty())
    t.show(t.fit(p.title, title_size(t), f.width()), (f.left + f.right) / 2, f.top - 4.0 - secondary_height(t, p), title_size(t), ink, 0.5, 1.0);
}

// the panels' boxes: margins measured per panel, then made equal along each grid column and row
// so the boxes line up; the ticks recomputed for the boxes' final lengths (twice: the y labels'
// widths depend on the ticks, which depend on the box)
std::vector<PanelLayout> lay_out(const Text& t, const Figure& fig, double width, double height) {
  const std::size_t n = fig.panels.size();
  const auto cols = static_cast<std::size_t>(std::max<std::int32_t>(1, std::min<std::int32_t>(fig.columns, static_cast<std::int32_t>(n))));
  const std::size_t rows = (n + cols - 1) / cols;
  const double head = fig.title.empty() ? 0.0 : t.measure(fig.title, 1.2 * t.base()).height() + 8.0;
  const double cw = width / static_cast<double>(cols), ch = (height - head) / static_cast<double>(rows);
  std::vector<PanelLayout> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    out[k].x_labels = !fig.share_x || k + cols >= n;
    resolve_ranges(fig.panels[k], out[k].frame);
  }
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Margins> m(n);
    const double column = fig.share_x ? height - head - 2 * pad - 30.0 : 0.0;  // less the titles and x labels
    for (std::size_t k = 0; k < n; ++k) m[k] = margins(t, fig.panels[k], out[k], ch, column);
    std::vector<double> left(cols, 0), right(cols, 0), top(rows, 0), bottom(rows, 0);
    for (std::size_t k = 0; k < n; ++k) {
      left[k % cols] = std::max(left[k % cols], m[k].left), right[k % cols] = std::max(right[k % cols], m[k].right);
      top[k / cols] = std::max(top[k / cols], m[k].top), bottom[k / cols] = std::max(bottom[k / cols], m[k].bottom);
    }
    for (std::size_t k = 0; k < n; ++k) {
      Frame& f = out[k].frame;
      resolve_ranges(fig.panels[k], f);
      f.left = static_cast<double>(k % cols) * cw + left[k % cols];
      f.right = std::max(f.left + 10.0, static_cast<double>(k % cols + 1) * cw - right[k % cols]);
      f.top = head + static_cast<double>(k / cols) * ch + top[k / cols];
      f.bottom = std::max(f.top + 10.0, head + static_cast<double>(k / cols + 1) * ch - bottom[k / cols]);
      if (fig.panels[k].equal_aspect) equalise(f);
      out[k].xt = axis_ticks(t, fig.panels[k].x, f.x_lo, f.x_hi, f.width(), true);
      out[k].yt = axis_ticks(t, fig.panels[k].y, f.y_lo, f.y_hi, f.height(), false);
      if (has_secondary(fig.panels[k])) {
        Axis second;
        second.log = fig.panels[k].x.log;
        const double scale = fig.panels[k].x.secondary.scale;
        out[k].x2t = axis_ticks(t, second, f.x_lo * scale, f.x_hi * scale, f.width(), true);
      }
    }
  }
  return out;
}

void paint(cairo_t* cr, const Figure& fig, const Page& page, Layout* layout) {
  const double width = page.width_in * 72.0, height = page.height_in * 72.0;
  set_colour(cr, {1, 1, 1, 1});
  cairo_paint(cr);
  Text t(cr, page, layout);
  if (!fig.title.empty()) t.show(t.fit(fig.title, 1.2 * t.base(), width - 2 * pad), width / 2, pad, 1.2 * t.base(), ink, 0.5, 0.0);
  const std::vector<PanelLayout> panels = lay_out(t, fig, width, height);
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const Panel& p = fig.panels[k];
    const PanelLayout& l = panels[k];
    draw_content(cr, p, l.frame, l.xt, l.yt);
    draw_axes(cr, t, p, l);
    const Frame& f = l.frame;
    if (layout) layout->boxes.push_back({f.left, f.top, f.right, f.bottom, f.x_lo, f.x_hi, f.y_lo, f.y_hi, f.log_y});
  }
  // beside the boxes, then the mark labels, which avoid every text placed before them
  const auto cols = static_cast<std::size_t>(std::max(1, fig.columns));
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const Panel& p = fig.panels[k];
    const Frame& f = panels[k].frame;
    // with share_x a legend may run down its column, from the top of the column's first box
    double top = f.top, room = f.height();
    if (fig.share_x) {
      top = panels[k % cols].frame.top;
      for (std::size_t j = k % cols; j < panels.size(); j += cols) room = panels[j].frame.bottom - top;
    }
    const Size legend = legend_size(t, p, room);
    if (legend.width > 0) draw_legend(cr, t, p, f.right + 8.0, top, room);
    draw_colour_bar(cr, t, p, f.right + 8.0 + (legend.width > 0 ? legend.width + 8.0 : 0.0), f.top, f.bottom);
  }
  for (std::size_t k = 0; k < panels.size(); ++k) draw_marks(cr, t, fig.panels[k], panels[k].frame);
}

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

// cairo numbers an SVG's surfaces with a counter global to the process ("surface17"): renumbered
// in order of appearance, the same figure gives the same file in any process
std::string renumber_surfaces(const std::string& svg) {
  static constexpr std::string_view word = "surface";
  std::string out;
  out.reserve(svg.size());
  std::vector<std::string> seen;
  std::size_t at = 0;
  for (std::size_t hit = svg.find(word); hit != std::string::npos; hit = svg.find(word, at)) {
    std::size_t end = hit + word.size();
    while (end < svg.size() && svg[end] >= '0' && svg[end] <= '9') ++end;
    out.append(svg, at, end - at);  // the word, its number replaced below when it has one
    if (end > hit + word.size()) {
      const std::string n = svg.substr(hit + word.size(), end - hit - word.size());
      auto known = std::find(seen.begin(), seen.end(), n);
      if (known == seen.end()) known = seen.insert(seen.end(), n);
      out.resize(out.size() - n.size());
      out += std::to_string(known - seen.begin() + 1);
    }
    at = end;
  }
  out.append(svg, at, std::string::npos);
  return out;
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

void check(cairo_status_t s, const char* what) {
  if (s != CAIRO_STATUS_SUCCESS) throw std::runtime_error(std::string("figures: ") + what + ": " + cairo_status_to_string(s));
}

}  // namespace
}  // namespace detail

std::string draw(const Figure& f, Format format, const Page& page, Layout* layout) {
  using namespace detail;
  if (!(page.width_in > 0.5 && page.height_in > 0.5 && page.width_in <= 100 && page.height_in <= 100))
    throw std::runtime_error("figures: a page of " + std::to_string(page.width_in) + " x " + std::to_string(page.height_in) + " in");
  const double w = page.width_in * 72.0, h = page.height_in * 72.0;
  std::string bytes;
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface;
  double scale = 1.0;
  switch (format) {
    case Format::png: {
      scale = page.dpi / 72.0;
      surface.reset(cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(std::lround(w * scale)),
                                               static_cast<int>(std::lround(h * scale))));
      break;
    }
    case Format::svg:
      surface.reset(cairo_svg_surface_create_for_stream(append, &bytes, w, h));
      cairo_svg_surface_restrict_to_version(surface.get(), CAIRO_SVG_VERSION_1_1);
      break;
    case Format::pdf:
      surface.reset(cairo_pdf_surface_create_for_stream(append, &bytes, w, h));
      cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATE_DATE, "");  // no date: same bytes
      cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_TITLE, f.title.c_str());
      cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATOR, "vipro");
      break;
  }
  check(cairo_surface_status(surface.get()), "a surface");
  {
    std::unique_ptr<cairo_t, ContextDeleter> cr(cairo_create(surface.get()));
    cairo_scale(cr.get(), scale, scale);
    paint(cr.get(), f, page, layout);
    check(cairo_status(cr.get()), "drawing");
  }
  if (format == Format::png) check(cairo_surface_write_to_png_stream(surface.get(), append, &bytes), "the PNG");
  cairo_surface_finish(surface.get());
  check(cairo_surface_status(surface.get()), "the file");
  return format == Format::svg ? renumber_surfaces(bytes) : bytes;
}

void write(const std::vector<Output>& outputs, const std::vector<Format>& formats, const Page& page) {
  std::vector<std::pair<std::filesystem::path, std::string>> files;
  for (const Output& o : outputs)
    for (Format format : formats) {
      std::filesystem::path file = o.stem;
      file += std::string(".") + extension(format);
      stop::throw_if_requested();  // between figures: a signal while they are drawn writes none of them
      files.emplace_back(std::move(file), draw(o.figure, format, page));
    }
  for (const auto& [file, bytes] : files) {
    io::AtomicFile out(file);
    out.write(bytes);
    out.commit();
  }
}

void write(const Figure& f, const std::filesystem::path& stem, const std::vector<Format>& formats, const Page& page) {
  write(std::vector<Output>{{f, stem}}, formats, page);
}

}  // namespace vipro::figure
