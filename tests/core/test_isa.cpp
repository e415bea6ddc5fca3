// The one rule that picks core's instruction set (src/core/isa.hpp): a set runs only where the
// processor has every feature its code is compiled with.
#include <catch2/catch.hpp>

#include "../../src/core/isa.hpp"

using namespace vipro::core::detail;

TEST_CASE("instruction sets: AVX-512 needs F, DQ and CD, and AVX2 under them", "[kernel]") {
  const CpuFeatures none{}, avx2{true, false, false, false};
  const CpuFeatures all{true, true, true, true};
  const CpuFeatures knights_landing{true, true, false, true};  // AVX-512 F and CD, no DQ
  const CpuFeatures no_cd{true, true, true, false};
  const CpuFeatures no_avx2{false, true, true, true};  // no such processor; -mavx512f implies AVX2
  CHECK(best_isa_of(none) == Isa::portable);
  CHECK(best_isa_of(avx2) == Isa::avx2);
  CHECK(best_isa_of(all) == Isa::avx512);
  CHECK(best_isa_of(knights_landing) == Isa::avx2);
  CHECK(best_isa_of(no_cd) == Isa::avx2);
  CHECK(best_isa_of(no_avx2) == Isa::portable);
  for (const CpuFeatures& cpu : {none, avx2, all, knights_landing, no_cd, no_avx2}) {
    CHECK(isa_runs(Isa::portable, cpu));
    CHECK((!isa_runs(Isa::avx512, cpu) || isa_runs(Isa::avx2, cpu)));  // each set includes the one below
  }
}

TEST_CASE("instruction sets: this processor's best is one it supports, found by the same rule", "[kernel]") {
  const Isa best = best_isa();
  INFO("best: " << isa_name(best));
  CHECK(isa_supported(best));
  CHECK(best == best_isa_of(cpu_features()));
  for (Isa isa : all_isas)
    if (static_cast<int>(isa) > static_cast<int>(best)) CHECK_FALSE(isa_supported(isa));
}
