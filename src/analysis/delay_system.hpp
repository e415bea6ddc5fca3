#pragma once
// Internal: the constant-gain update as a linear delay system (docs/analysis.md),
//
//   x(k+1) = Σ_s B_s x(k − s),   s = 0 .. H,
//
// with B_s the weights of the links of delay s (uniform delay: B₀ and B_d only). Its
// eigenvalues are the roots of det P(z) = 0, P(z) = z^H (z I − B₀) − Σ_{s≥1} z^{H−s} B_s, the
// eigenvalues of the block companion ("lifted") matrix of size N(H + 1).

#include <Eigen/Dense>
#include <complex>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "vipro/core/consensus.hpp"

namespace vipro::analysis::detail {

using cd = std::complex<double>;

struct DelaySystem {
  std::int32_t agents = 0;  // N
  std::int32_t depth = 0;   // H, the longest delay
  std::vector<std::pair<std::int32_t, Eigen::MatrixXd>> blocks;  // (s, B_s), s ascending; B₀ always first

  // link_delay: per CSR link (receiver-major), empty for the uniform delay d
  static DelaySystem of(const core::Graph& g, core::UpdateRule rule, double a, std::int32_t d,
                        std::span<const std::int32_t> link_delay);

  Eigen::MatrixXd lifted() const;                 // N(H+1) square
  Eigen::MatrixXcd polynomial(cd z) const;        // P(z)
  std::size_t lifted_size() const { return static_cast<std::size_t>(agents) * static_cast<std::size_t>(depth + 1); }
};

// One eigenvalue z of the lifted matrix, of multiplicity m, with the first blocks of its right
// eigenvectors (P(z) V = 0; a whole eigenvector is [v; v/z; …; v/z^H]) and the coordinates of
// X(0) = [x0; …; x0] in them (the spectral projection, with the left eigenvectors):
// X(k) = Σ z^k V c over every mode when the lifted matrix is diagonalisable.
struct Mode {
  cd z;
  Eigen::MatrixXcd v;                       // N x m
  std::vector<Eigen::VectorXcd> coefficient;  // per coordinate of the state: m
};

// x0: coordinate-major (D x N)
Mode mode_of(const DelaySystem& sys, cd z, std::int32_t multiplicity, std::span<const double> x0, std::int32_t dims);

}  // namespace vipro::analysis::detail
