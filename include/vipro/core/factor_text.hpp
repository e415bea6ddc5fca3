#pragma once
// A per-step factor or a spectral radius in words: "%.6g", with as many more significant digits
// as it takes for a number that is not 1 not to read as 1. ρ = 1.0000031 printed "%.6g" reads "1",
// and "the run is unstable (δ's envelope changes by a factor 1 per step)" contradicts itself: it
// reads 1.0000031 instead. Numbers away from 1 print as "%.6g" did. Header-only: the analysis and
// the command line both print such factors.

#include <cstdio>
#include <string>

namespace vipro::core {

inline std::string factor_text(double v) {
  char b[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    if (v == 1.0 || std::string(b) != "1") break;  // 17 digits tell every double from 1
  }
  return b;
}

}  // namespace vipro::core
