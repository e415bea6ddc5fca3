#pragma once
// Why `vipro run` gave its verdict, in words after it: the envelope's measured rate, and for an
// unstable run that ended above where it began without growing, that first.

#include <string>

#include "vipro/metrics/metrics.hpp"

namespace vipro::app {

// " (...)" to print after the verdict, or "" without a measured envelope
std::string verdict_detail(const metrics::Summary& s);

}  // namespace vipro::app
