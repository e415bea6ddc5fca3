// The stability map: cells of ρ, the ρ = 1 boundary and a colour bar on the cells' log scale.
#include "vipro/figure/stability_map.hpp"

#include <algorithm>
#include <cmath>

namespace vipro::figure {

Colour rho_colour(double r) {
  const float t = static_cast<float>(std::clamp((std::log10(std::max(std::fabs(1.0 - r), 1e-12)) + 4.0) / 4.0, 0.0, 1.0));
  if (r < 1.0) return {1.0f - 0.85f * t, 1.0f - 0.55f * t, 1.0f, 1.0f};
  return {1.0f, 0.85f - 0.6f * t, 0.8f - 0.6f * t, 1.0f};
}

namespace {

// the bar's t in [0, 1] (bottom to top) to ρ: the lower half 1 − 10^g, the upper 1 + 10^g, with g
// from 0 at the ends to -4 in the middle, the cells' own scale
double rho_at(double t) {
  const double f = t < 0.5 ? 1.0 - 2.0 * t : 2.0 * t - 1.0;
  const double gap = std::pow(10.0, 4.0 * f - 4.0);
  return t < 0.5 ? 1.0 - gap : 1.0 + gap;
}

// the cells span half a step beyond the first and last centres
void edges(const MapGrid& g, double& lo, double& hi) {
  const double half = g.count > 1 ? (g.hi - g.lo) / (g.count - 1) / 2 : std::max(0.5, 0.5 * std::fabs(g.lo));
  lo = g.lo - half, hi = g.hi + half;
}

}  // namespace

Figure stability_map(const std::string& scene, const std::string& what, const MapGrid& gains, const MapGrid& delays,
                     const std::vector<double>& rho) {
  Figure f;
  f.title = scene + ": spectral radius ρ of the " + what;
  Panel p;
  p.x.label = "constant gain a";
  p.y.label = "delay d (steps)";
  HeatMap m;
  m.nx = gains.count, m.ny = delays.count;
  edges(gains, m.x_lo, m.x_hi);
  edges(delays, m.y_lo, m.y_hi);
  m.values = rho;
  m.colour_of = rho_colour;
  m.bar_colour = [](double t) { return rho_colour(rho_at(t)); };
  const char* below[] = {"0", "0.9", "0.99", "0.999"};
  const char* above[] = {"2", "1.1", "1.01", "1.001"};
  for (int k = 0; k < 4; ++k) {  // g = 0, -1, -2, -3 on either side; the middle is 1 ± 1e-4
    m.bar_ticks.emplace_back(k / 8.0, below[k]);
    m.bar_ticks.emplace_back(1.0 - k / 8.0, above[k]);
  }
  m.bar_ticks.emplace_back(0.5, "1");
  m.bar_label = "ρ (blue converges, red diverges; black line ρ = 1)";
  m.has_contour = true;
  m.contour = 1.0;
  p.maps.push_back(std::move(m));
  p.legend = false;
  f.panels.push_back(std::move(p));
  return f;
}

}  // namespace vipro::figure
