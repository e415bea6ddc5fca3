#pragma once
// Internal: W doubles in one register, for kernels written once and compiled for each instruction
// set they dispatch to (ring_kernel.cpp, second_order_ring.cpp). Include only from such files:
// the helpers are always inlined into functions compiled for one instruction set.
#pragma GCC diagnostic ignored "-Wpsabi"

#include <utility>

namespace vipro::core::detail {

// W doubles in one register (GCC/Clang vector extension: SSE2, AVX2, AVX-512 or NEON). Every
// operation is element-wise and min/max are exact, so each width gives the same bits.
typedef double v2d __attribute__((vector_size(16)));
typedef double v4d __attribute__((vector_size(32)));
typedef double v8d __attribute__((vector_size(64)));
typedef long long m2 __attribute__((vector_size(16)));  // shuffle masks
typedef long long m4 __attribute__((vector_size(32)));
typedef long long m8 __attribute__((vector_size(64)));
template <int W> struct WideType;
template <> struct WideType<2> { using type = v2d; using mask = m2; };
template <> struct WideType<4> { using type = v4d; using mask = m4; };
template <> struct WideType<8> { using type = v8d; using mask = m8; };

template <int W>
struct Wide {
  using type = typename WideType<W>::type;
  [[gnu::always_inline]] static type load(const double* p) {
    type v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
  }
  [[gnu::always_inline]] static void store(double* p, type v) { __builtin_memcpy(p, &v, sizeof v); }
  // W consecutive lanes of the concatenation (a, b), from lane Start: one shuffle
  template <int Start, int... I>
  [[gnu::always_inline]] static type window(type a, type b, std::integer_sequence<int, I...>) {
#if defined(__clang__)
    return __builtin_shufflevector(a, b, (Start + I)...);
#else
    using mask = typename WideType<W>::mask;
    return __builtin_shuffle(a, b, mask{(Start + I)...});
#endif
  }
  // (p[W-1], s[0], ..., s[W-2]): the left neighbours of block s
  [[gnu::always_inline]] static type shift_in(type p, type s) {
    return window<W - 1>(p, s, std::make_integer_sequence<int, W>{});
  }
  // (s[1], ..., s[W-1], q[0]): the right neighbours of block s
  [[gnu::always_inline]] static type shift_out(type s, type q) {
    return window<1>(s, q, std::make_integer_sequence<int, W>{});
  }
  [[gnu::always_inline]] static type splat(double x) {
    type v;
    for (int j = 0; j < W; ++j) v[j] = x;
    return v;
  }
};

}  // namespace vipro::core::detail
