#pragma once
// Spectral analysis of the delayed consensus (docs/analysis.md has the derivation).
//
// With a constant gain a the update is linear. Stacking X(k) = [x(k); x(k-1); ...; x(k-d)] gives
// X(k+1) = M X(k) with M of size N(d+1). The disagreement δ(k) decays like ρ^k, where ρ is the
// spectral radius of M restricted to disagreement: the consensus direction (x = c 1, which every
// delay slot carries unchanged) removed.
//
// On a regular graph (degree Δ, adjacency eigenvalues μ, Laplacian eigenvalues λ = Δ - μ) the
// adjacency eigenvectors decouple M into one scalar delay recurrence per mode:
//   neighbor rule:  y(k+1) = (1 - aΔ) y(k) + a μ y(k-d)   ->   z^{d+1} - (1 - aΔ) z^d - a μ = 0
//   full rule:      y(k+1) = y(k) - a λ y(k-d)            ->   z^{d+1} - z^d + a λ = 0
// Each polynomial's d+1 roots come from its companion matrix and are refined by Newton's method;
// ρ is the largest |z| over the modes with λ > 0.

#include <complex>
#include <cstdint>
#include <string>
#include <vector>

#include "vipro/core/consensus.hpp"

namespace vipro::analysis {

struct Spectrum {
  std::vector<double> laplacian;  // eigenvalues of L = D - A, ascending            (N)
  double lambda2 = 0.0;           // algebraic connectivity
  double lambda_max = 0.0;
  double degree_min = 0.0, degree_max = 0.0;
  bool regular = false;
  bool symmetric = false;
};

// dense symmetric eigen-decomposition (N up to a few thousand); a directed graph's L is
// symmetrised for the report and flagged `symmetric = false`
Spectrum laplacian_spectrum(const core::Graph& graph);

struct Radius {
  double rho = 0.0;                    // spectral radius restricted to disagreement
  std::complex<double> root;           // the eigenvalue that attains it
  double mode_laplacian = 0.0;         // λ of the slowest mode (mode decomposition only)
  double period = 0.0;                 // steps per oscillation of the slowest mode (0: none)
  std::string method;                  // "modes", "lifted (dense)", "power iteration"
  double accuracy = 0.0;               // bound on |ρ - true ρ| the method guarantees (estimated)
};

// roots of one mode's characteristic polynomial, refined; degree d + 1
std::vector<std::complex<double>> mode_roots(core::UpdateRule rule, double a, std::int32_t d, double degree,
                                             double laplacian);

Radius radius_from_modes(const Spectrum& s, core::UpdateRule rule, double a, std::int32_t d);
Radius radius_lifted(const core::Graph& g, core::UpdateRule rule, double a, std::int32_t d);
// the best method for the graph: modes when regular and symmetric, else the dense lifted matrix
// when N(d+1) <= 2500, else power iteration on the recurrence itself
Radius spectral_radius(const core::Graph& g, const Spectrum& s, core::UpdateRule rule, double a, std::int32_t d);

// full rule: the largest stable constant gain, 2 sin(π / (2(2d + 1))) / λ_max
double critical_gain_full(double lambda_max, std::int32_t d);
// neighbor rule: the largest gain that keeps every update a convex combination, 1 / Δ_max
double convexity_bound(const core::Graph& g);

struct BestGain {
  double gain = 0.0;
  Radius radius;
};
// the constant gain in (0, upper] that minimises ρ: a grid of 80, then golden-section refinement
// between the best grid point's neighbours
BestGain best_constant_gain(const core::Graph& g, const Spectrum& s, core::UpdateRule rule, std::int32_t d,
                            double upper);

// steps for δ to fall by the factor δ(0) / τ at the rate ρ: ln(δ(0)/τ) / ln(1/ρ) (inf if ρ >= 1)
double predicted_steps(double rho, double initial_disagreement, double threshold);

}  // namespace vipro::analysis
