#pragma once
// Internal: the Ehrlich–Aberth iteration, which refines every root of a function f at once (here a
// mode's polynomial, or det P(z) of a delay system), from a start that is close (the roots at a
// nearby gain) or rough. It needs only f'/f at a point:
//
//   w_i = f(z_i) / f'(z_i),   z_i <- z_i − w_i / (1 − w_i Σ_{j≠i} 1 / (z_i − z_j)),
//
// each root repelled by the others, so that no two converge to the same one (Aberth 1973,
// Ehrlich 1967; Bini and Fiorentino's MPSolve is the reference implementation of the idea). Cost
// per sweep: n evaluations of f'/f and n² for the sums, against the dense eigensolver's ~10 n³.

#include <complex>
#include <cstdint>
#include <functional>
#include <vector>

namespace vipro::analysis::detail {

using cd = std::complex<double>;

// roots: the start, refined in place (Gauss–Seidel: each update uses the others' newest values).
// Converged when every root that matters moved less than 1e-14 of its size in a sweep; a root
// below a quarter of the third largest modulus does not matter for ρ (a multiple root at 0
// converges slowly).
// Returns false after max_sweeps without convergence.
// accept_stalled: also count as converged a root whose steps stopped shrinking (a multiple root);
// only for a warm start, where every root is already near its place: from a rough start the early
// sweeps also move slowly
// converged (if given): which roots converged; those that did not lie below the cutoff, and are
// only as good as the sweeps made them
bool aberth(std::vector<cd>& roots, const std::function<cd(cd)>& derivative_ratio, int max_sweeps,
            bool accept_stalled, std::vector<bool>* converged = nullptr);

// d + 1 starting points for z^{d+1} + c_d z^d + c_0: on a circle through the roots' mean modulus
std::vector<cd> trinomial_start(double c_d, double c_0, std::int32_t d);

}  // namespace vipro::analysis::detail
