#pragma once
// Internal: ρ of a large lifted matrix (N(H+1) beyond the dense solver, N too large for Aberth on
// det P) from its largest-modulus eigenvalues by restarted Arnoldi (Spectra's GenEigsSolver), the
// matrix applied through its sparse blocks. Arnoldi converges to the eigenvalues themselves, where
// the growth of δ in a simulation (the power iteration it replaces) mixes every mode near the top
// and converges slowly when they are close.

#include "vipro/analysis/spectrum.hpp"

namespace vipro::analysis::detail {

// method "lifted (Arnoldi)"; rho NaN and a method ending in "not resolved" when the Ritz values do
// not converge, or none of the converged ones carries disagreement
Radius radius_arnoldi(const LinearModel& model, double a);

}  // namespace vipro::analysis::detail
