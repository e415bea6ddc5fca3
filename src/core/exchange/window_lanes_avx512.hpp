// (no include guard: included inside an anonymous namespace, once per translation unit)
// Internal: the windowed exchange's primitives on eight links at a time with AVX-512 F+DQ+CD,
// included inside an anonymous namespace by window_avx512.cpp (compiled with those flags). Every
// operation is an integer one or an exact conversion, apart from the jitter's product, which is the
// same IEEE multiply: the bits match the portable loop.

struct Avx512Lanes {
  static constexpr int width = 8;
  // a delivery finds its row under one base delay in the table of candidate rows (one permute)
  static constexpr bool rows_by_table = true;
  using I = __m512i;
  using F = __m512d;
  using M = __mmask8;
  struct Table {  // 16 entries in two registers: a lookup is one permute
    __m512i lo, hi;
  };

  static I set(std::uint64_t v) { return _mm512_set1_epi64(static_cast<long long>(v)); }
  static I seti(std::int64_t v) { return _mm512_set1_epi64(v); }
  static I iota(std::size_t e) { return _mm512_add_epi64(_mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0), seti(static_cast<std::int64_t>(e))); }
  static I load(const std::uint64_t* p) { return _mm512_loadu_si512(p); }
  static I load(const std::int64_t* p) { return _mm512_loadu_si512(p); }
  static I load32(const std::int32_t* p) { return _mm512_cvtepi32_epi64(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p))); }
  static void store(std::uint64_t* p, I v) { _mm512_storeu_si512(p, v); }
  static void store(std::int64_t* p, I v) { _mm512_storeu_si512(p, v); }
  static F setf(double v) { return _mm512_set1_pd(v); }
  static F loadf(const double* p) { return _mm512_loadu_pd(p); }
  static void storef(double* p, F v) { _mm512_storeu_pd(p, v); }

  static I add(I a, I b) { return _mm512_add_epi64(a, b); }
  static I sub(I a, I b) { return _mm512_sub_epi64(a, b); }
  static I mul(I a, I b) { return _mm512_mullo_epi64(a, b); }
  static I mul32(I a, I b) { return _mm512_mullo_epi64(a, b); }  // exact for any row size
  static I xor_(I a, I b) { return _mm512_xor_si512(a, b); }
  static I and_(I a, I b) { return _mm512_and_si512(a, b); }
  static I or_(I a, I b) { return _mm512_or_si512(a, b); }
  static I andnot(I a, I b) { return _mm512_andnot_si512(a, b); }
  template <int N> static I shl(I a) { return _mm512_slli_epi64(a, N); }
  template <int N> static I shr(I a) { return _mm512_srli_epi64(a, N); }
  static I shlv(I a, I n) { return _mm512_sllv_epi64(a, n); }
  static I shrv(I a, I n) { return _mm512_srlv_epi64(a, n); }
  static F mulf(F a, F b) { return _mm512_mul_pd(a, b); }

  static F u26_to_f(I x) { return _mm512_cvtepu64_pd(x); }
  static F u53_to_f(I x) { return _mm512_cvtepu64_pd(x); }
  static I trunc_small(F x) { return _mm512_cvttpd_epi64(x); }

  static M lt_f(F a, F b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
  static M gt(I a, I b) { return _mm512_cmpgt_epi64_mask(a, b); }
  static M ge(I a, I b) { return _mm512_cmpge_epi64_mask(a, b); }
  static M ne0(I a) { return _mm512_test_epi64_mask(a, a); }
  static M bit0(I a) { return _mm512_test_epi64_mask(a, seti(1)); }
  static M m_and(M a, M b) { return a & b; }
  static M m_or(M a, M b) { return a | b; }
  static M m_andnot(M a, M b) { return static_cast<M>(~a & b); }
  static M none() { return 0; }
  static bool any(M m) { return m != 0; }
  static int count(M m) { return __builtin_popcount(m); }
  static I select(M m, I t, I f) { return _mm512_mask_mov_epi64(f, m, t); }
  static F selectf(M m, F t, F f) { return _mm512_mask_mov_pd(f, m, t); }
  static I inc(I x, M m) { return _mm512_mask_add_epi64(x, m, x, seti(1)); }
  static I dec(I x, M m) { return _mm512_mask_sub_epi64(x, m, x, seti(1)); }
  static I max(I a, I b) { return _mm512_max_epi64(a, b); }
  // (63 - lzcnt) / 8; lzcnt(0) = 64 gives -1, below any offset it is compared with
  static I top_byte(I q) { return _mm512_srai_epi64(_mm512_sub_epi64(seti(63), _mm512_lzcnt_epi64(q)), 3); }
  static F gather(M m, const double* base, I idx, F fallback) { return _mm512_mask_i64gather_pd(fallback, m, idx, base, 8); }
  static Table table(const std::int64_t* t) { return {_mm512_loadu_si512(t), _mm512_loadu_si512(t + 8)}; }
  static I lookup(const Table& t, I idx) { return _mm512_permutex2var_epi64(t.lo, idx, t.hi); }
  static std::uint64_t lane0(I a) { return static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm512_castsi512_si128(a))); }
};
