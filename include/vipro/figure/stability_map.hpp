#pragma once
// vipro analyze's map: the spectral radius ρ over constant gains (x) and delays (y), a heat map
// whose colour bar reads ρ, with the ρ = 1 boundary drawn.

#include <string>
#include <vector>

#include "vipro/figure/figure.hpp"

namespace vipro::figure {

struct MapGrid {
  double lo = 0.0, hi = 0.0;  // the first and last cell's centre
  int count = 1;
};

// rho[j * gains.count + i]: ρ at gain i and delay j; `what` says which model ("neighbor model")
Figure stability_map(const std::string& scene, const std::string& what, const MapGrid& gains, const MapGrid& delays,
                     const std::vector<double>& rho);

// the map's colour of ρ: a log scale of |1 − ρ| from 1e-4 (pale) to 1 (deep), blue below 1, red
// above, so that slow and fast decay both stay visible
Colour rho_colour(double rho);

}  // namespace vipro::figure
