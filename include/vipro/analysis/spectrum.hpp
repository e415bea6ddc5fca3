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
#include <optional>
#include <span>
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
  std::string method;                  // "modes", "lifted (dense)", "lifted (Aberth, checked)", "lifted (Arnoldi)"
  double accuracy = 0.0;               // bound on |ρ - true ρ| the method guarantees (estimated)
                                       // ρ NaN, accuracy inf, method "...: not resolved": no answer
};

// roots of one mode's characteristic polynomial, refined; degree d + 1
std::vector<std::complex<double>> mode_roots(core::UpdateRule rule, double a, std::int32_t d, double degree,
                                             double laplacian);

Radius radius_from_modes(const Spectrum& s, core::UpdateRule rule, double a, std::int32_t d);
Radius radius_lifted(const core::Graph& g, core::UpdateRule rule, double a, std::int32_t d);
// the best method for the graph: modes when regular and symmetric, else the dense lifted matrix
// when N(d+1) <= 2500, else Aberth on det P (N <= 64, uniform delay) or Arnoldi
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

// The linear model of a scene: its graph, law, uniform delay d, or fixed per-link delays
// (per CSR link, receiver-major; empty for the uniform delay).
struct LinearModel {
  const core::Graph* graph = nullptr;
  core::UpdateRule rule = core::UpdateRule::neighbor;
  std::int32_t delay = 0;
  std::span<const std::int32_t> link_delay;
};

// Whether the lifted system splits into one scalar delay recursion per Laplacian eigenvalue (the
// "modes"): a uniform delay on a symmetric graph with the full law (blocks I and L), or on a
// regular graph (B₀ = (1 − aΔ) I), or at d = 0, where either law is x(k+1) = (I − aL) x(k). The
// neighbor law on an irregular graph at d > 0 does not split (D and A do not commute).
bool decouples(const LinearModel& model, const Spectrum& s);

// Why analyze's general path cannot take a model that does not decouple in reasonable time, or ""
// when it can (docs/analysis.md, "Limits"). With a delay, every root of det P costs an N x N
// factorisation in each Aberth sweep (or, above 64 agents, Arnoldi on a ring of close roots): its
// work per gain is the lifted matrix's rows times N³, and analyze evaluates ~200 gains. Measured:
// 30 agents at d = 8 (7.3e6) take 10.5 CPU s, 40 agents at d = 60 (1.6e8) more than 77 s; the limit
// is 3e7 (43 CPU s measured for 40 agents at d = 10, 2.8e7), which no graph of 63 agents or more meets.
std::string beyond_general_path(const LinearModel& model);
// the longest delay H the general path takes on `agents` agents (agents x (H + 1) x agents³ <= 3e7);
// 0 when no delay above 0 fits (63 agents or more)
std::int32_t longest_general_delay(std::int32_t agents);

// ρ of the lifted matrix over the modes that carry disagreement (a mode whose eigenvector moves
// every agent alike never shows in δ), and a description of the slowest one
struct SlowestMode {
  double rho = 0.0;
  std::complex<double> root;
  double period = 0.0;       // steps per oscillation (0: it does not oscillate)
  double pattern = 0.0;      // its Rayleigh quotient vᴴLv / vᴴv: near λ₂ smooth, near λ_max alternating
  std::string description;   // in words
};
SlowestMode slowest_mode(const LinearModel& model, double a, const Spectrum& s);

// The settling step the linear model predicts for the scene's own initial state: the state as the
// sum of its modes, X(k) = Σ z^k V c (the amplitudes c from the left eigenvectors), evaluated with
// every mode that matters near the end; the step after the last k whose predicted δ exceeds τ.
struct SettlingPrediction {
  std::optional<std::int64_t> step;  // none: ρ >= 1, or too large to predict
  std::int32_t modes = 0;            // how many modes (conjugate pairs counted once) it used
  double common_growth = 0.0;        // the largest |z| of the modes that move all agents alike, z = 1 aside
  std::string note;                  // why there is no step, or that the states diverge together
};
// x0: coordinate-major (D x N); dense: the lifted matrix must have at most 2500 rows, and its rows
// x N³ (an SVD of P(z) per root) at most 1e9
SettlingPrediction predict_settling(const LinearModel& model, double a, std::span<const double> x0, std::int32_t dims,
                                    double threshold);
// the same, from the modes when the model decouples and has more than 64 agents (one
// eigen-decomposition of L instead of an SVD per root), else the dense path above
SettlingPrediction predict_settling(const LinearModel& model, const Spectrum& s, double a, std::span<const double> x0,
                                    std::int32_t dims, double threshold);

// The neighbor model's stability limit: the smallest gain above which ρ >= 1, by bracketing up
// from `stable` (a gain with ρ < 1) in steps of 5 % and bisection to 1e-12, then checked: ρ at
// 1e-6 below and above it, each computed afresh, must lie below and above 1.
struct CriticalGain {
  std::optional<double> gain;  // none: ρ < 1 up to 1e3 · stable, or not resolved
  bool resolved = true;        // false: some ρ was not resolved, or the check failed
  double below = 0.0, above = 0.0;  // the check's ρ (0 when not reached)
  std::string method;          // of the last ρ of the search
};
CriticalGain critical_gain(const LinearModel& model, const Spectrum& s, double stable);

// ρ along a sequence of nearby gains (a map row, a search): each call refines the roots of the
// last one with the Aberth iteration (src/analysis/aberth.hpp), a few sweeps instead of a dense
// eigen-decomposition per gain; the first call, and any that does not converge, start afresh.
// The same ρ as spectral_radius to ~1e-12.
class RadiusTracker {
 public:
  RadiusTracker(const LinearModel& model, const Spectrum& s);
  Radius at(double a);

 private:
  Radius modes_at(double a);
  Radius lifted_at(double a);
  LinearModel model_;
  const Spectrum* spectrum_;
  bool modes_ = false;               // the mode decomposition applies (one polynomial per distinct λ)
  bool dense_ = false;               // the lifted matrix is small enough to start from
  bool aberth_ = false;              // det P's roots by Aberth (dense start, or a few agents)
  std::int32_t zeros_ = 0;           // det P's exact zero roots, divided out (lifted_aberth.hpp)
  std::vector<double> lambdas_;      // the distinct λ > 0 (modes)
  std::vector<std::vector<std::complex<double>>> mode_roots_;  // per distinct λ (modes)
  std::vector<std::complex<double>> roots_;                    // every root of det P(z) (lifted)
};

// ρ for a possibly per-link model (the uniform case is spectral_radius)
Radius spectral_radius(const LinearModel& model, const Spectrum& s, double a);
BestGain best_constant_gain(const LinearModel& model, const Spectrum& s, double upper);

}  // namespace vipro::analysis
