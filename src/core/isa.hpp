#pragma once
// Internal: the instruction sets core's vector code is built for (the ring kernels of
// ring_kernel.cpp and second_order_ring.cpp, the windowed exchange's lanes in exchange/), and the
// one rule that says which of them this processor runs. Every set gives the same bits (tested);
// only the speed differs.
//
// The rule: a set runs when the processor (and the operating system, which must save the wider
// registers; GCC's __builtin_cpu_supports checks XCR0) has every feature any code of that set is
// compiled with. The AVX-512 code of the windowed exchange is compiled with -mavx512f -mavx512dq
// -mavx512cd (src/CMakeLists.txt), and -mavx512f implies -mavx2, so Isa::avx512 needs AVX2,
// AVX-512 F, DQ and CD; the ring kernels' AVX-512 code needs F only, a subset. Checking F alone, as
// the ring kernel once did, would pick AVX-512 on a processor with F but not DQ (Xeon Phi Knights
// Landing) and run the windowed exchange's DQ instructions there: an illegal instruction.

namespace vipro::core::detail {

enum class Isa { portable, avx2, avx512 };
inline constexpr Isa all_isas[] = {Isa::portable, Isa::avx2, Isa::avx512};

// the features the rule reads, as the processor reports them
struct CpuFeatures {
  bool avx2 = false, avx512f = false, avx512dq = false, avx512cd = false;
};

// this processor's features; none when the vector code is not compiled in (not x86-64 GCC/Clang)
CpuFeatures cpu_features();
// the rule, on any features (pure, for the tests)
bool isa_runs(Isa isa, const CpuFeatures& cpu);
Isa best_isa_of(const CpuFeatures& cpu);
// the rule on this processor; best_isa() is found once
bool isa_supported(Isa isa);
Isa best_isa();
const char* isa_name(Isa isa);

}  // namespace vipro::core::detail
