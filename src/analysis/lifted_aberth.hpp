#pragma once
// Internal: every root of det P(z) of a delay system (delay_system.hpp) by the Aberth iteration,
// with the exact zero roots divided out and the result checked, so that a root set that has
// converged to the wrong roots is never reported (docs/analysis.md, "Aberth continuation").
//
// Exact zeros. With a uniform delay d >= 1, P(z) = z^d (z I − B₀) − B_d. If B_d has the eigenvalue 0
// with algebraic multiplicity k, det P(z) has the factor z^{dk} (in B_d's eigenbasis the k zero
// columns carry z^d each, and the rest of P(0) = −B_d is regular). Round-off spreads such a root of
// order dk into a ring of radius ~1e-16^(1/dk), which no iteration converges; dividing z^{dk} out
// leaves only roots that must all converge.
//
// The check. The roots z_i of det P are the eigenvalues of the lifted matrix M, so their power sums
// are traces: Σ z_i = tr M = tr B₀ and Σ z_i² = tr M² = tr B₀² + 2 tr B₁. A set with one root
// counted twice and another missed, or a complex root without its conjugate, fails them.

#include <cstdint>
#include <vector>

#include "delay_system.hpp"

namespace vipro::analysis::detail {

// dk for a uniform delay (blocks B₀ and B_d only, d >= 1), 0 otherwise; the structure does not
// depend on the gain, so it is computed once (at any a > 0)
std::int32_t exact_zero_roots(const DelaySystem& sys);

// (d/dz) ln(det P(z) / z^zeros)
cd deflated_ratio(const DelaySystem& sys, cd z, std::int32_t zeros);

// whether `roots` (the nonzero ones; `zeros` exact zeros besides) are all roots of det P, by the
// two power sums; roots below `unconverged` in modulus may be inaccurate, and count in the tolerance
bool are_its_roots(const DelaySystem& sys, const std::vector<cd>& roots, double unconverged);

// refines `roots` in place; false if they did not converge or fail the check
bool refine_roots(const DelaySystem& sys, std::vector<cd>& roots, std::int32_t zeros, int sweeps, bool warm);

// a start for a uniform delay: each eigenvalue β of B_d gives the scalar equation
// z^d (z − b) = β with b the mean of B₀'s diagonal (exact on a regular graph), whose roots are found
// on their own; the N(d+1) − zeros points are close to the system's roots when the degrees are close
std::vector<cd> uniform_delay_start(const DelaySystem& sys, std::int32_t zeros);

}  // namespace vipro::analysis::detail
