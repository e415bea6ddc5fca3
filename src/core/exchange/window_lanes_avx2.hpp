// (no include guard: included inside an anonymous namespace, once per translation unit)
// Internal: the windowed exchange's primitives on four links at a time with AVX2, included inside
// an anonymous namespace by window_avx2.cpp (compiled with -mavx2). AVX2 lacks 64-bit
// multiplies, conversions between doubles and 64-bit integers, and 64-bit max: each is built from
// exact pieces, so the bits match the portable loop. Masks are lanes of all ones.

struct Avx2Lanes {
  static constexpr int width = 4;
  // a delivery's row is found by arithmetic, not in the table of candidate rows: a table lookup
  // (two permutes and a blend) was measured 4 % slower on BM_WindowExchange/1
  static constexpr bool rows_by_table = false;
  using I = __m256i;
  using F = __m256d;
  using M = __m256i;
  struct Table {};  // rows are found by arithmetic (rows_by_table)

  static I set(std::uint64_t v) { return _mm256_set1_epi64x(static_cast<long long>(v)); }
  static I seti(std::int64_t v) { return _mm256_set1_epi64x(v); }
  static I iota(std::size_t e) {
    const auto b = static_cast<long long>(e);
    return _mm256_set_epi64x(b + 3, b + 2, b + 1, b);
  }
  static I load(const std::uint64_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
  static I load(const std::int64_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
  static I load32(const std::int32_t* p) { return _mm256_cvtepi32_epi64(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))); }
  static void store(std::uint64_t* p, I v) { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v); }
  static void store(std::int64_t* p, I v) { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v); }
  static F setf(double v) { return _mm256_set1_pd(v); }
  static F loadf(const double* p) { return _mm256_loadu_pd(p); }
  static void storef(double* p, F v) { _mm256_storeu_pd(p, v); }

  static I add(I a, I b) { return _mm256_add_epi64(a, b); }
  static I sub(I a, I b) { return _mm256_sub_epi64(a, b); }
  static I mul(I a, I b) {  // a * b mod 2^64 from 32-bit halves
    const I cross = _mm256_add_epi64(_mm256_mul_epu32(_mm256_srli_epi64(a, 32), b), _mm256_mul_epu32(a, _mm256_srli_epi64(b, 32)));
    return _mm256_add_epi64(_mm256_mul_epu32(a, b), _mm256_slli_epi64(cross, 32));
  }
  static I mul32(I a, I b) { return _mm256_mul_epu32(a, b); }
  static I xor_(I a, I b) { return _mm256_xor_si256(a, b); }
  static I and_(I a, I b) { return _mm256_and_si256(a, b); }
  static I or_(I a, I b) { return _mm256_or_si256(a, b); }
  static I andnot(I a, I b) { return _mm256_andnot_si256(a, b); }
  template <int N> static I shl(I a) { return _mm256_slli_epi64(a, N); }
  template <int N> static I shr(I a) { return _mm256_srli_epi64(a, N); }
  static I shlv(I a, I n) { return _mm256_sllv_epi64(a, n); }
  static I shrv(I a, I n) { return _mm256_srlv_epi64(a, n); }
  static F mulf(F a, F b) { return _mm256_mul_pd(a, b); }

  // exact doubles of integers below 2^52 (2^52 + x has x as its low mantissa bits), and below 2^53
  static F u26_to_f(I x) {
    const F magic = _mm256_set1_pd(0x1.0p52);
    return _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(x, _mm256_castpd_si256(magic))), magic);
  }
  static F u53_to_f(I x) {  // hi * 2^26 + lo: both exact, and so the sum
    const F hi = _mm256_mul_pd(u26_to_f(_mm256_srli_epi64(x, 26)), _mm256_set1_pd(0x1.0p26));
    return _mm256_add_pd(hi, u26_to_f(_mm256_and_si256(x, set((std::uint64_t{1} << 26) - 1))));
  }
  static I trunc_small(F x) { return _mm256_cvtepi32_epi64(_mm256_cvttpd_epi32(x)); }

  static M lt_f(F a, F b) { return _mm256_castpd_si256(_mm256_cmp_pd(a, b, _CMP_LT_OQ)); }
  static M gt(I a, I b) { return _mm256_cmpgt_epi64(a, b); }
  static M ge(I a, I b) { return _mm256_cmpgt_epi64(a, _mm256_sub_epi64(b, seti(1))); }  // no overflow here
  static M ne0(I a) { return _mm256_cmpgt_epi64(a, _mm256_setzero_si256()); }  // a below 2^63: a byte here
  static M bit0(I a) { return _mm256_cmpeq_epi64(_mm256_and_si256(a, seti(1)), seti(1)); }
  static M m_and(M a, M b) { return _mm256_and_si256(a, b); }
  static M m_or(M a, M b) { return _mm256_or_si256(a, b); }
  static M m_andnot(M a, M b) { return _mm256_andnot_si256(a, b); }
  static M none() { return _mm256_setzero_si256(); }
  static bool any(M m) { return !_mm256_testz_si256(m, m); }
  static int count(M m) { return __builtin_popcount(static_cast<unsigned>(_mm256_movemask_pd(_mm256_castsi256_pd(m)))); }
  static I select(M m, I t, I f) { return _mm256_blendv_epi8(f, t, m); }
  static F selectf(M m, F t, F f) { return _mm256_blendv_pd(f, t, _mm256_castsi256_pd(m)); }
  static I inc(I x, M m) { return _mm256_sub_epi64(x, m); }
  static I dec(I x, M m) { return _mm256_add_epi64(x, m); }
  static I max(I a, I b) { return _mm256_blendv_epi8(a, b, _mm256_cmpgt_epi64(b, a)); }
  // highest occupied byte: q's top byte is at most 8, so signed compares do
  static I top_byte(I q) {
    I last = _mm256_setzero_si256();
    for (int j = 1; j < 8; ++j) last = _mm256_sub_epi64(last, _mm256_cmpgt_epi64(q, set((std::uint64_t{1} << (8 * j)) - 1)));
    return last;
  }
  static F gather(M m, const double* base, I idx, F fallback) {
    return _mm256_mask_i64gather_pd(fallback, base, idx, _mm256_castsi256_pd(m), 8);
  }
  static std::uint64_t lane0(I a) { return static_cast<std::uint64_t>(_mm256_extract_epi64(a, 0)); }
};
