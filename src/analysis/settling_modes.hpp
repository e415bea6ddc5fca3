#pragma once
// Internal: the predicted settling step of a model that decouples (vipro::analysis::decouples)
// from its modes: x(k) = Σ_m u_m y_m(k) over L's orthonormal eigenvectors u_m, each y_m a scalar
// delay recursion y(k+1) = b₀ y(k) + b_d y(k−d) started from y_m(0) = u_mᵀ x(0) (the history
// rule), and y_m(k) = Σ_z α(z) z^k over its d + 1 roots. The cost is one eigen-decomposition of L
// (O(N³)) and O(N d²) for the roots' amplitudes, instead of an SVD of the N x N matrix P(z) for
// each of the N(d + 1) roots of the lifted matrix.

#include <cstdint>
#include <complex>
#include <span>

#include "vipro/analysis/spectrum.hpp"

namespace vipro::analysis::detail {

using cd = std::complex<double>;

// the root z's amplitude in y(k) for y(m) = 1, m <= 0: the spectral projection of the scalar
// companion matrix, (1 + b_d Σ_{j=1}^{d} z^{−j}) / (1 + d b_d z^{−(d+1)}) (a simple root)
cd scalar_amplitude(cd z, double b_d, std::int32_t d);

// x0 coordinate-major (D x N); the model must decouple
SettlingPrediction predict_settling_modes(const LinearModel& lm, const Spectrum& s, double a,
                                          std::span<const double> x0, std::int32_t dims, double threshold);

}  // namespace vipro::analysis::detail
