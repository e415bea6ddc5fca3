// The slowest root's part of δ̂ (settling_envelope.hpp).
#include "settling_envelope.hpp"

#include <algorithm>
#include <cmath>

#include "vipro/core/stop.hpp"

namespace vipro::analysis::detail {

namespace {

// max_φ (max_i − min_i) Re(e^{iφ} w_i) = max_{i,j} |w_i − w_j|: the pair farthest apart in the
// plane, O(N²) once (4000 agents: 8·10⁶ pairs a coordinate)
double widest_pair(const Eigen::VectorXcd& w) {
  double widest = 0.0;
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    if (i % 256 == 0) stop::throw_if_requested();
    for (Eigen::Index j = i + 1; j < w.size(); ++j) widest = std::max(widest, std::norm(w(i) - w(j)));
  }
  return std::sqrt(widest);
}

}  // namespace

Envelope envelope_of(std::complex<double> z0, const std::vector<Eigen::VectorXcd>& w, std::vector<double> bounds) {
  Envelope e;
  e.bounds = std::move(bounds);
  e.rho = std::abs(z0);
  e.exact = z0.imag() == 0.0;  // Re(z0^k w) = z0^k Re(w): the spread scales by |z0|^k
  for (const Eigen::VectorXcd& v : w) {
    if (v.size() == 0) continue;
    const double part = e.exact ? v.real().maxCoeff() - v.real().minCoeff() : widest_pair(v);
    e.amplitude = std::max(e.amplitude, part);
  }
  return e;
}

}  // namespace vipro::analysis::detail
