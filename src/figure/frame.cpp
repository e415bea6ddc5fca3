// Data to points, the ranges the data asks for, and ticks whose labels fit.
#include "frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace vipro::figure {

std::vector<double> nice_ticks(double lo, double hi, int count) {
  std::vector<double> out;
  if (!(hi > lo) || !std::isfinite(hi - lo)) return out;
  const double raw = (hi - lo) / std::max(1, count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  for (double v = std::ceil(lo / step) * step; v <= hi + step * 1e-9; v += step)
    out.push_back(std::fabs(v) < step * 1e-9 ? 0.0 : v);
  return out;
}

std::string tick_label(double v, double step) {
  char b[64];
  if (v == 0.0) return "0";
  const double a = std::fabs(v);
  if (a >= 1e5 || a < 1e-3) {
    std::snprintf(b, sizeof b, "%.0e", v);
    return b;
  }
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

namespace detail {

namespace {

double axis_t(double v, double lo, double hi, bool log) {
  if (!log) return (v - lo) / (hi - lo);
  const double lv = std::log10(std::max(v, lo * 1e-6));
  return (lv - std::log10(lo)) / (std::log10(hi) - std::log10(lo));
}

struct Span {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  bool log = false;
  void add(double v) {
    if (!std::isfinite(v) || (log && !(v > 0))) return;
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  bool empty() const { return !(hi >= lo); }
};

// fills [lo, hi] from the axis or the span, with a linear axis padded by 4 % of its span
void settle(const Axis& a, Span s, double& lo, double& hi) {
  if (a.hi > a.lo) {
    lo = a.lo, hi = a.hi;
    return;
  }
  if (s.empty()) s.lo = a.log ? 0.1 : 0.0, s.hi = 1.0;
  if (a.log) {
    lo = std::pow(10.0, std::floor(std::log10(s.lo)));
    hi = std::pow(10.0, std::ceil(std::log10(s.hi)));
    if (!(hi > lo)) hi = lo * 10;
    return;
  }
  if (!(s.hi > s.lo)) {
    const double w = std::max(1e-9, std::fabs(s.lo) * 0.1);
    s.lo -= w, s.hi += w;
  }
  const double pad = 0.04 * (s.hi - s.lo);
  lo = s.lo - pad, hi = s.hi + pad;
}

const char* const superscript[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};

// a log axis's label: "10⁻³", "1", "10", "10²"
std::string decade_label(int e) {
  if (e == 0) return "1";
  if (e == 1) return "10";
  std::string s = "10";
  if (e < 0) s += "⁻";
  const std::string digits = std::to_string(std::abs(e));
  for (char c : digits) s += superscript[c - '0'];
  return s;
}

// a tick label as a paper prints it: a minus sign for the hyphen, "2×10⁵" for "2e+05"
std::string typeset(const std::string& label) {
  std::string s = label;
  const std::size_t e = s.find('e');
  if (e != std::string::npos) s = s.substr(0, e) + "×" + decade_label(std::stoi(s.substr(e + 1)));
  if (!s.empty() && s[0] == '-') s.replace(0, 1, "−");
  return s;
}

}  // namespace

double Frame::px(double x) const { return left + axis_t(x, x_lo, x_hi, log_x) * (right - left); }
double Frame::py(double y) const { return bottom - axis_t(y, y_lo, y_hi, log_y) * (bottom - top); }

void resolve_ranges(const Panel& p, Frame& f) {
  Span x, y;
  x.log = p.x.log, y.log = p.y.log;
  for (const Line& l : p.lines) {
    for (double v : l.x) x.add(v);
    for (double v : l.y) y.add(v);
  }
  for (const Band& b : p.bands) {
    for (double v : b.x) x.add(v);
    for (double v : b.lo) y.add(v);
    for (double v : b.hi) y.add(v);
  }
  for (const Strip& s : p.strips) y.add(s.lo), y.add(s.hi);
  for (const Point& q : p.points) x.add(q.x), y.add(q.y);
  for (const Shape& s : p.shapes) {
    if (s.kind == Shape::Kind::disc) {
      x.add(s.cx - s.radius), x.add(s.cx + s.radius), y.add(s.cy - s.radius), y.add(s.cy + s.radius);
    } else {
      for (std::size_t i = 0; i + 1 < s.xy.size(); i += 2) x.add(s.xy[i]), y.add(s.xy[i + 1]);
    }
  }
  for (const HeatMap& m : p.maps) x.add(m.x_lo), x.add(m.x_hi), y.add(m.y_lo), y.add(m.y_hi);
  for (const Mark& m : p.marks) x.add(m.x);
  f.log_x = p.x.log, f.log_y = p.y.log;
  settle(p.x, x, f.x_lo, f.x_hi);
  settle(p.y, y, f.y_lo, f.y_hi);
  if (!p.maps.empty() && !(p.x.hi > p.x.lo)) f.x_lo = x.lo, f.x_hi = x.hi;  // a map fills its box
  if (!p.maps.empty() && !(p.y.hi > p.y.lo)) f.y_lo = y.lo, f.y_hi = y.hi;
}

void equalise(Frame& f) {
  const double sx = f.width() / (f.x_hi - f.x_lo), sy = f.height() / (f.y_hi - f.y_lo);  // pt per unit
  if (sx > sy) {
    const double w = f.width() / sy, mid = (f.x_lo + f.x_hi) / 2;
    f.x_lo = mid - w / 2, f.x_hi = mid + w / 2;
  } else {
    const double h = f.height() / sx, mid = (f.y_lo + f.y_hi) / 2;
    f.y_lo = mid - h / 2, f.y_hi = mid + h / 2;
  }
}


std::vector<Tick> axis_ticks(const Text& t, const Axis& axis, double lo, double hi, double length, bool horizontal) {
  const bool log = axis.log;
  const double size = t.base();
  std::vector<Tick> out;
  const double gap = horizontal ? 0.8 * size : 0.3 * size;
  auto fits = [&] {
    // neighbours' labels apart along the axis (their widths across x, their heights up y)
    for (std::size_t i = 0; i + 1 < out.size(); ++i) {
      const double a = axis_t(out[i].value, lo, hi, log) * length, b = axis_t(out[i + 1].value, lo, hi, log) * length;
      const Extent ea = t.measure(out[i].label, size), eb = t.measure(out[i + 1].label, size);
      const double need = horizontal ? (ea.width + eb.width) / 2 + gap : (ea.height() + eb.height()) / 2 + gap;
      if (b - a < need) return false;
    }
    return true;
  };
  if (!axis.ticks.empty()) {  // the axis's own, every other one, ... until they fit
    for (std::size_t every = 1; every <= axis.ticks.size(); ++every) {
      out.clear();
      for (std::size_t i = 0; i < axis.ticks.size(); i += every) out.push_back({axis.ticks[i].first, axis.ticks[i].second});
      if (fits()) break;
    }
    return out;
  }
  if (log) {
    const int e0 = static_cast<int>(std::ceil(std::log10(lo) - 1e-9)), e1 = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
    for (int every = 1; every <= std::max(1, e1 - e0 + 1); ++every) {
      out.clear();
      for (int e = e0; e <= e1; ++e)
        if ((e - e0) % every == 0) out.push_back({std::pow(10.0, e), decade_label(e)});
      if (fits()) break;
    }
    return out;
  }
  // the most ticks whose labels fit, from about one per 50 pt (x) or 28 pt (y); at least two
  // while two fit, so that a short axis still has a scale
  auto linear = [&](int count) {
    out.clear();
    const std::vector<double> v = nice_ticks(lo, hi, count);
    const double step = v.size() > 1 ? v[1] - v[0] : std::fabs(hi - lo);
    for (double x : v) {
      std::string label = tick_label(x, step);
      out.push_back({x, typeset(label)});
    }
  };
  const int start = std::max(2, static_cast<int>(length / (horizontal ? 50.0 : 28.0)));
  for (int count = start; count >= 1; --count) {
    linear(count);
    if (fits() && out.size() >= 2) return out;
  }
  for (int count = start + 1; count <= 12; ++count) {
    linear(count);
    if (fits() && out.size() >= 2) return out;
  }
  linear(1);
  return out;
}

}  // namespace detail
}  // namespace vipro::figure
