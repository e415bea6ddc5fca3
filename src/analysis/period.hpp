#pragma once
// Internal: the period of a mode from its root z, in steps: 2π / |arg z|, and 0 for a root on the
// real axis (|arg z| <= 1e-12), which does not oscillate and whose 2π / arg would be huge or
// infinite. The one definition for the spectrum, the slowest mode, the radius tracker and Arnoldi.

#include <cmath>
#include <complex>
#include <numbers>

namespace vipro::analysis::detail {

inline double period_of(std::complex<double> z) {
  const double arg = std::fabs(std::arg(z));
  return arg > 1e-12 ? 2.0 * std::numbers::pi / arg : 0.0;
}

}  // namespace vipro::analysis::detail
