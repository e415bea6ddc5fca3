// The one processor check behind every vector dispatch in core (isa.hpp gives the rule and why).
#include "isa.hpp"

namespace vipro::core::detail {

CpuFeatures cpu_features() {
  CpuFeatures cpu;
#if VIPRO_X86_ISAS
  __builtin_cpu_init();
  cpu.avx2 = __builtin_cpu_supports("avx2");
  cpu.avx512f = __builtin_cpu_supports("avx512f");
  cpu.avx512dq = __builtin_cpu_supports("avx512dq");
  cpu.avx512cd = __builtin_cpu_supports("avx512cd");
#endif
  return cpu;
}

bool isa_runs(Isa isa, const CpuFeatures& cpu) {
  switch (isa) {
    case Isa::portable: return true;
    case Isa::avx2: return cpu.avx2;
    case Isa::avx512: return cpu.avx2 && cpu.avx512f && cpu.avx512dq && cpu.avx512cd;
  }
  return false;
}

Isa best_isa_of(const CpuFeatures& cpu) {
  if (isa_runs(Isa::avx512, cpu)) return Isa::avx512;
  if (isa_runs(Isa::avx2, cpu)) return Isa::avx2;
  return Isa::portable;
}

bool isa_supported(Isa isa) { return isa_runs(isa, cpu_features()); }

Isa best_isa() {
  static const Isa best = best_isa_of(cpu_features());
  return best;
}

const char* isa_name(Isa isa) {
  switch (isa) {
    case Isa::portable: return "portable";
    case Isa::avx2: return "AVX2";
    case Isa::avx512: return "AVX-512 F+DQ+CD";
  }
  return "?";
}

}  // namespace vipro::core::detail
