#pragma once
// Internal: the envelope of the predicted δ̂ near its end (docs/analysis.md, "Predicted settling
// step"). Where ρ is within ~10⁻⁶ of 1 the crude bound Σ |part| |z|^k of settling_search.hpp
// reaches τ millions of steps after δ̂ does, too far to walk back one step at a time. Late in the
// decay the slowest root z₀ (with its conjugate) carries δ̂: its part of the state is Re(z₀^k w),
// w summed over the terms at z₀ and z̄₀, so its part of δ̂ is at most ρ^k times a number computed
// once (exactly ρ^k times it when z₀ is real), and every other term adds at most its own bound.

#include <complex>
#include <vector>

#include <Eigen/Core>

namespace vipro::analysis::detail {

// the slowest root's part of δ̂: at most amplitude · ρ^k at every step k
struct Envelope {
  double rho = 0.0;
  double amplitude = 0.0;
  bool exact = false;  // z₀ real: its part of δ̂ is amplitude · ρ^k exactly
  std::vector<double> bounds;  // the bound of each term at z₀ or z̄₀ (δ̂ leaves a term out at k where
                               // its bound · ρ^k is below a floor)
};

// z0 the slowest root, w its summed part of the state per coordinate (x_slow(k) = Re(z0^k w)):
// for a real z0 the spread of Re w, else the largest |w_i − w_j| (the spread of Re(e^{iφ} w) at
// its worst phase φ), over the coordinates
Envelope envelope_of(std::complex<double> z0, const std::vector<Eigen::VectorXcd>& w, std::vector<double> bounds);

}  // namespace vipro::analysis::detail
