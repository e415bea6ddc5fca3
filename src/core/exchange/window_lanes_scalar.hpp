// (no include guard: included inside an anonymous namespace, once per translation unit)
// Internal: the windowed exchange's primitives on one link at a time (portable C++). Included
// inside an anonymous namespace by each translation unit that runs the loop (window_loop.hpp), so
// every copy has internal linkage and the one compiled with AVX-512 flags is never shared.
// Selects, not branches: losses, arrivals and fresher values are coin flips to a branch predictor.

struct ScalarLanes {
  static constexpr int width = 1;
  // a delivery finds its row under one base delay in the table of candidate rows (a load)
  static constexpr bool rows_by_table = true;
  using I = std::uint64_t;  // 64-bit lanes; compares that need a sign say so
  using F = double;
  using M = bool;
  struct Table {
    const std::int64_t* t;
  };

  [[gnu::always_inline]] static I set(std::uint64_t v) { return v; }
  [[gnu::always_inline]] static I seti(std::int64_t v) { return static_cast<I>(v); }
  [[gnu::always_inline]] static I iota(std::size_t e) { return e; }
  [[gnu::always_inline]] static I load(const std::uint64_t* p) { return *p; }
  [[gnu::always_inline]] static I load(const std::int64_t* p) { return static_cast<I>(*p); }
  [[gnu::always_inline]] static I load32(const std::int32_t* p) { return static_cast<I>(static_cast<std::int64_t>(*p)); }
  [[gnu::always_inline]] static void store(std::uint64_t* p, I v) { *p = v; }
  [[gnu::always_inline]] static void store(std::int64_t* p, I v) { *p = static_cast<std::int64_t>(v); }
  [[gnu::always_inline]] static F setf(double v) { return v; }
  [[gnu::always_inline]] static F loadf(const double* p) { return *p; }
  [[gnu::always_inline]] static void storef(double* p, F v) { *p = v; }

  [[gnu::always_inline]] static I add(I a, I b) { return a + b; }
  [[gnu::always_inline]] static I sub(I a, I b) { return a - b; }
  [[gnu::always_inline]] static I mul(I a, I b) { return a * b; }
  [[gnu::always_inline]] static I mul32(I a, I b) { return a * b; }  // both below 2^32
  [[gnu::always_inline]] static I xor_(I a, I b) { return a ^ b; }
  [[gnu::always_inline]] static I and_(I a, I b) { return a & b; }
  [[gnu::always_inline]] static I or_(I a, I b) { return a | b; }
  [[gnu::always_inline]] static I andnot(I a, I b) { return ~a & b; }
  template <int N> [[gnu::always_inline]] static I shl(I a) { return a << N; }
  template <int N> [[gnu::always_inline]] static I shr(I a) { return a >> N; }
  [[gnu::always_inline]] static I shlv(I a, I n) { return a << n; }
  [[gnu::always_inline]] static I shrv(I a, I n) { return a >> n; }
  [[gnu::always_inline]] static F mulf(F a, F b) { return a * b; }

  // exact conversions of integers below 2^26 and below 2^53 (through int64: one instruction)
  [[gnu::always_inline]] static F u26_to_f(I x) { return static_cast<double>(static_cast<std::int64_t>(x)); }
  [[gnu::always_inline]] static F u53_to_f(I x) { return static_cast<double>(static_cast<std::int64_t>(x)); }
  [[gnu::always_inline]] static I trunc_small(F x) { return static_cast<I>(static_cast<std::int64_t>(x)); }

  [[gnu::always_inline]] static M lt_f(F a, F b) { return a < b; }
  [[gnu::always_inline]] static M gt(I a, I b) { return static_cast<std::int64_t>(a) > static_cast<std::int64_t>(b); }
  [[gnu::always_inline]] static M ge(I a, I b) { return static_cast<std::int64_t>(a) >= static_cast<std::int64_t>(b); }
  [[gnu::always_inline]] static M ne0(I a) { return a != 0; }
  [[gnu::always_inline]] static M bit0(I a) { return (a & 1) != 0; }
  [[gnu::always_inline]] static M m_and(M a, M b) { return a && b; }
  [[gnu::always_inline]] static M m_or(M a, M b) { return a || b; }
  [[gnu::always_inline]] static M m_andnot(M a, M b) { return !a && b; }
  [[gnu::always_inline]] static M none() { return false; }
  [[gnu::always_inline]] static bool any(M m) { return m; }
  [[gnu::always_inline]] static int count(M m) { return m ? 1 : 0; }
  [[gnu::always_inline]] static I select(M m, I t, I f) { return m ? t : f; }
  [[gnu::always_inline]] static F selectf(M m, F t, F f) { return m ? t : f; }
  [[gnu::always_inline]] static I inc(I x, M m) { return x + static_cast<I>(m); }
  [[gnu::always_inline]] static I dec(I x, M m) { return x - static_cast<I>(m); }
  [[gnu::always_inline]] static I max(I a, I b) { return gt(a, b) ? a : b; }
  // the index of the highest nonzero byte (0 for none)
  [[gnu::always_inline]] static I top_byte(I q) { return static_cast<I>((63 - __builtin_clzll(q | 1)) / 8); }
  // an unconditional load, then a select: idx is always a row that was written (window_loop.hpp)
  [[gnu::always_inline]] static F gather(M m, const double* base, I idx, F fallback) {
    const double v = base[idx];
    return m ? v : fallback;
  }
  [[gnu::always_inline]] static Table table(const std::int64_t* t) { return {t}; }
  [[gnu::always_inline]] static I lookup(const Table& t, I idx) { return static_cast<I>(t.t[idx]); }
  [[gnu::always_inline]] static std::uint64_t lane0(I a) { return a; }
};
