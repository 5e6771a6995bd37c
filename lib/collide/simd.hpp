// The wide types of the SIMD contact kernels (docs/performance.md), in the
// manner of Box2D's b2FloatW: a vector F of N doubles (one lane per pair), a
// lane mask M, and the handful of operations the kernels use. Every operation
// is the IEEE operation of the scalar code applied lane by lane: no FMA (the
// ISA files are compiled with -mno-fma and -ffp-contract=off), no
// reciprocal or rsqrt approximations, so each lane gives the scalar bits.
//
// Scalar (N = 1) is always defined; Avx2 (N = 4) only in a translation unit
// compiled with -mavx2 and without AVX-512, Avx512 (N = 8) only with
// -mavx512f/dq/vl. Everything is in an unnamed namespace: a unit compiled for
// one instruction set never lends an inline function to another.
#pragma once
#include <cmath>
#include <cstdint>
#if defined(__AVX2__) || defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace breccia::simd {
namespace {

// ---- scalar: one lane, the reference ------------------------------------------
struct Scalar {
  static constexpr int N = 1;
  using F = double;
  using M = bool;
  static F load(const double* p) { return *p; }
  static void store(double* p, F v) { *p = v; }
  static F set1(double v) { return v; }
  static F sqrt(F a) { return std::sqrt(a); }
  static F select(M m, F a, F b) { return m ? a : b; }  // a where m
  static M select(M m, M a, M b) { return m ? a : b; }
  static M ge(F a, F b) { return a >= b; }
  static M gt(F a, F b) { return a > b; }
  static M lt(F a, F b) { return a < b; }
  static M eq(F a, F b) { return a == b; }
  static M neq(F a, F b) { return a != b; }
  static M mand(M a, M b) { return a && b; }
  static M mor(M a, M b) { return a || b; }
  static M mxor(M a, M b) { return a != b; }
  static M mandnot(M a, M b) { return !a && b; }  // ~a & b
  static M mnot(M a) { return !a; }
  static M mtrue() { return true; }
  static M mfalse() { return false; }
  static bool any(M m) { return m; }
  static unsigned bits(M m) { return m ? 1u : 0u; }
  static M from_bits(unsigned b) { return (b & 1u) != 0; }
  static F min(F a, F b) { return b < a ? b : a; }  // classification only (not in the results)
  static F max(F a, F b) { return a < b ? b : a; }
  // 64-bit integer lanes: vertex indices.
  using I = std::int64_t;
  static I loadi(const std::int64_t* p) { return *p; }
  static I set1i(std::int64_t v) { return v; }
  static I addi(I a, I b) { return a + b; }
  static I andi(I a, I b) { return a & b; }
  static I srli(I a, int n) { return static_cast<I>(static_cast<std::uint64_t>(a) >> n); }
  static M lti(I a, I b) { return a < b; }
  static M eqi(I a, I b) { return a == b; }
  static I selecti(M m, I a, I b) { return m ? a : b; }
  static F gather(const double* base, I idx) { return base[idx]; }
  /// Vertex s of each lane's polygon (x, y interleaved at src + base[l], count[l]
  /// vertices) into x[s], y[s] for s < nslots; slots past a lane's count are
  /// left unspecified, and nothing past its last vertex is read.
  static void load_polygons(const double* src, const std::int64_t* base, const std::int64_t* count, int nslots,
                            double (*x)[N], double (*y)[N]) {
    const int n = static_cast<int>(count[0] < nslots ? count[0] : nslots);
    for (int k = 0; k < n; ++k) {
      x[k][0] = src[base[0] + 2 * k];
      y[k][0] = src[base[0] + 2 * k + 1];
    }
  }
};

#if defined(__AVX2__) && !defined(__AVX512F__)
// ---- AVX2: four lanes; a mask is a vector of all-ones / all-zeros lanes ---------
struct Avx2 {
  static constexpr int N = 4;
  struct F {
    __m256d v;
    friend F operator+(F a, F b) { return {_mm256_add_pd(a.v, b.v)}; }
    friend F operator-(F a, F b) { return {_mm256_sub_pd(a.v, b.v)}; }
    friend F operator*(F a, F b) { return {_mm256_mul_pd(a.v, b.v)}; }
    friend F operator/(F a, F b) { return {_mm256_div_pd(a.v, b.v)}; }
    friend F operator-(F a) { return {_mm256_xor_pd(a.v, _mm256_set1_pd(-0.0))}; }
  };
  struct M {
    __m256d v;
  };
  static F load(const double* p) { return {_mm256_load_pd(p)}; }
  static void store(double* p, F a) { _mm256_store_pd(p, a.v); }
  static F set1(double a) { return {_mm256_set1_pd(a)}; }
  static F sqrt(F a) { return {_mm256_sqrt_pd(a.v)}; }
  static F select(M m, F a, F b) { return {_mm256_blendv_pd(b.v, a.v, m.v)}; }
  static M select(M m, M a, M b) { return {_mm256_blendv_pd(b.v, a.v, m.v)}; }
  // Ordered, non-signalling predicates: false for NaN like the C++ operators,
  // except != which is true for NaN.
  static M ge(F a, F b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_GE_OQ)}; }
  static M gt(F a, F b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)}; }
  static M lt(F a, F b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ)}; }
  static M eq(F a, F b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_EQ_OQ)}; }
  static M neq(F a, F b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_NEQ_UQ)}; }
  static M mand(M a, M b) { return {_mm256_and_pd(a.v, b.v)}; }
  static M mor(M a, M b) { return {_mm256_or_pd(a.v, b.v)}; }
  static M mxor(M a, M b) { return {_mm256_xor_pd(a.v, b.v)}; }
  static M mandnot(M a, M b) { return {_mm256_andnot_pd(a.v, b.v)}; }
  static M mnot(M a) { return {_mm256_xor_pd(a.v, mtrue().v)}; }
  static M mtrue() { return {_mm256_castsi256_pd(_mm256_set1_epi64x(-1))}; }
  static M mfalse() { return {_mm256_setzero_pd()}; }
  static bool any(M m) { return _mm256_movemask_pd(m.v) != 0; }
  static unsigned bits(M m) { return static_cast<unsigned>(_mm256_movemask_pd(m.v)); }
  static M from_bits(unsigned b) {
    const __m256i sel = _mm256_set_epi64x(8, 4, 2, 1);
    const __m256i v = _mm256_and_si256(_mm256_set1_epi64x(static_cast<long long>(b)), sel);
    return {_mm256_castsi256_pd(_mm256_cmpeq_epi64(v, sel))};
  }
  static F min(F a, F b) { return {_mm256_min_pd(a.v, b.v)}; }
  static F max(F a, F b) { return {_mm256_max_pd(a.v, b.v)}; }
  struct I {
    __m256i v;
  };
  static I loadi(const std::int64_t* p) { return {_mm256_load_si256(reinterpret_cast<const __m256i*>(p))}; }
  static I set1i(std::int64_t a) { return {_mm256_set1_epi64x(a)}; }
  static I addi(I a, I b) { return {_mm256_add_epi64(a.v, b.v)}; }
  static I andi(I a, I b) { return {_mm256_and_si256(a.v, b.v)}; }
  static I srli(I a, int n) { return {_mm256_srlv_epi64(a.v, _mm256_set1_epi64x(n))}; }
  static M lti(I a, I b) { return {_mm256_castsi256_pd(_mm256_cmpgt_epi64(b.v, a.v))}; }
  static M eqi(I a, I b) { return {_mm256_castsi256_pd(_mm256_cmpeq_epi64(a.v, b.v))}; }
  static I selecti(M m, I a, I b) { return {_mm256_castpd_si256(_mm256_blendv_pd(_mm256_castsi256_pd(b.v), _mm256_castsi256_pd(a.v), m.v))}; }
  static F gather(const double* base, I idx) { return {_mm256_i64gather_pd(base, idx.v, 8)}; }
  // Two vertices of four lanes per step: masked loads and a 4 x 4 transpose.
  static void load_polygons(const double* src, const std::int64_t* base, const std::int64_t* count, int nslots,
                            double (*x)[N], double (*y)[N]) {
    const __m256i ramp = _mm256_set_epi64x(3, 2, 1, 0);
    for (int c = 0; 2 * c < nslots; ++c) {
      __m256d r[4];
      for (int l = 0; l < 4; ++l) {
        const __m256i left = _mm256_set1_epi64x(2 * count[l] - 4 * c);  // doubles left in this lane
        r[l] = _mm256_maskload_pd(src + base[l] + 4 * c, _mm256_cmpgt_epi64(left, ramp));
      }
      const __m256d t0 = _mm256_unpacklo_pd(r[0], r[1]), t1 = _mm256_unpackhi_pd(r[0], r[1]);
      const __m256d t2 = _mm256_unpacklo_pd(r[2], r[3]), t3 = _mm256_unpackhi_pd(r[2], r[3]);
      _mm256_store_pd(x[2 * c], _mm256_permute2f128_pd(t0, t2, 0x20));
      _mm256_store_pd(y[2 * c], _mm256_permute2f128_pd(t1, t3, 0x20));
      if (2 * c + 1 < nslots) {
        _mm256_store_pd(x[2 * c + 1], _mm256_permute2f128_pd(t0, t2, 0x31));
        _mm256_store_pd(y[2 * c + 1], _mm256_permute2f128_pd(t1, t3, 0x31));
      }
    }
  }
};
#endif

#if defined(__AVX512F__)
// ---- AVX-512: eight lanes; a mask is a k-register ------------------------------
struct Avx512 {
  static constexpr int N = 8;
  struct F {
    __m512d v;
    friend F operator+(F a, F b) { return {_mm512_add_pd(a.v, b.v)}; }
    friend F operator-(F a, F b) { return {_mm512_sub_pd(a.v, b.v)}; }
    friend F operator*(F a, F b) { return {_mm512_mul_pd(a.v, b.v)}; }
    friend F operator/(F a, F b) { return {_mm512_div_pd(a.v, b.v)}; }
    friend F operator-(F a) {
      return {_mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(a.v), _mm512_set1_epi64(INT64_MIN)))};
    }
  };
  struct M {
    __mmask8 v;
  };
  static F load(const double* p) { return {_mm512_load_pd(p)}; }
  static void store(double* p, F a) { _mm512_store_pd(p, a.v); }
  static F set1(double a) { return {_mm512_set1_pd(a)}; }
  static F sqrt(F a) { return {_mm512_maskz_sqrt_pd(static_cast<__mmask8>(0xff), a.v)}; }  // (GCC 12: no -Wmaybe-uninitialized)
  static F select(M m, F a, F b) { return {_mm512_mask_blend_pd(m.v, b.v, a.v)}; }
  static M select(M m, M a, M b) { return {static_cast<__mmask8>((m.v & a.v) | (~m.v & b.v))}; }
  static M ge(F a, F b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GE_OQ)}; }
  static M gt(F a, F b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ)}; }
  static M lt(F a, F b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ)}; }
  static M eq(F a, F b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_EQ_OQ)}; }
  static M neq(F a, F b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_NEQ_UQ)}; }
  static M mand(M a, M b) { return {static_cast<__mmask8>(a.v & b.v)}; }
  static M mor(M a, M b) { return {static_cast<__mmask8>(a.v | b.v)}; }
  static M mxor(M a, M b) { return {static_cast<__mmask8>(a.v ^ b.v)}; }
  static M mandnot(M a, M b) { return {static_cast<__mmask8>(~a.v & b.v)}; }
  static M mnot(M a) { return {static_cast<__mmask8>(~a.v)}; }
  static M mtrue() { return {static_cast<__mmask8>(0xff)}; }
  static M mfalse() { return {static_cast<__mmask8>(0)}; }
  static bool any(M m) { return m.v != 0; }
  static unsigned bits(M m) { return m.v; }
  static M from_bits(unsigned b) { return {static_cast<__mmask8>(b)}; }
  static F min(F a, F b) { return {_mm512_min_pd(a.v, b.v)}; }
  static F max(F a, F b) { return {_mm512_max_pd(a.v, b.v)}; }
  struct I {
    __m512i v;
  };
  static I loadi(const std::int64_t* p) { return {_mm512_load_si512(p)}; }
  static I set1i(std::int64_t a) { return {_mm512_set1_epi64(a)}; }
  static I addi(I a, I b) { return {_mm512_add_epi64(a.v, b.v)}; }
  static I andi(I a, I b) { return {_mm512_and_si512(a.v, b.v)}; }
  static I srli(I a, int n) { return {_mm512_srlv_epi64(a.v, _mm512_set1_epi64(n))}; }
  static M lti(I a, I b) { return {_mm512_cmplt_epi64_mask(a.v, b.v)}; }
  static M eqi(I a, I b) { return {_mm512_cmpeq_epi64_mask(a.v, b.v)}; }
  static I selecti(M m, I a, I b) { return {_mm512_mask_blend_epi64(m.v, b.v, a.v)}; }
  static F gather(const double* base, I idx) { return {_mm512_i64gather_pd(idx.v, base, 8)}; }
  // Four vertices of eight lanes per step: masked loads and an 8 x 8 transpose.
  static void load_polygons(const double* src, const std::int64_t* base, const std::int64_t* count, int nslots,
                            double (*x)[N], double (*y)[N]) {
    const __m512i lo = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0), hi = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
    for (int c = 0; 4 * c < nslots; ++c) {
      __m512d r[8];
      for (int l = 0; l < 8; ++l) {
        const std::int64_t left = 2 * count[l] - 8 * c;  // doubles left in this lane
        const __mmask8 m = left >= 8 ? static_cast<__mmask8>(0xff)
                           : left <= 0 ? static_cast<__mmask8>(0) : static_cast<__mmask8>((1u << left) - 1u);
        r[l] = _mm512_maskz_loadu_pd(m, src + base[l] + 8 * c);
      }
      __m512d t[8], u[8];
      for (int q = 0; q < 4; ++q) {
        t[2 * q] = _mm512_unpacklo_pd(r[2 * q], r[2 * q + 1]);
        t[2 * q + 1] = _mm512_unpackhi_pd(r[2 * q], r[2 * q + 1]);
      }
      // u[0]: column 0 and 4 of rows 0-3 (lo) ... as (r0 r1 r2 r3 | r0 r1 r2 r3) per 256 bits
      u[0] = _mm512_permutex2var_pd(t[0], lo, t[2]);
      u[1] = _mm512_permutex2var_pd(t[1], lo, t[3]);
      u[2] = _mm512_permutex2var_pd(t[0], hi, t[2]);
      u[3] = _mm512_permutex2var_pd(t[1], hi, t[3]);
      u[4] = _mm512_permutex2var_pd(t[4], lo, t[6]);
      u[5] = _mm512_permutex2var_pd(t[5], lo, t[7]);
      u[6] = _mm512_permutex2var_pd(t[4], hi, t[6]);
      u[7] = _mm512_permutex2var_pd(t[5], hi, t[7]);
      // column k: rows 0-3 from u[k % 4] (first or second half), rows 4-7 from u[4 + k % 4]
      const __m512d col[8] = {
          _mm512_shuffle_f64x2(u[0], u[4], 0x44), _mm512_shuffle_f64x2(u[1], u[5], 0x44),
          _mm512_shuffle_f64x2(u[2], u[6], 0x44), _mm512_shuffle_f64x2(u[3], u[7], 0x44),
          _mm512_shuffle_f64x2(u[0], u[4], 0xee), _mm512_shuffle_f64x2(u[1], u[5], 0xee),
          _mm512_shuffle_f64x2(u[2], u[6], 0xee), _mm512_shuffle_f64x2(u[3], u[7], 0xee)};
      for (int k = 0; k < 4 && 4 * c + k < nslots; ++k) {
        _mm512_store_pd(x[4 * c + k], col[2 * k]);
        _mm512_store_pd(y[4 * c + k], col[2 * k + 1]);
      }
    }
  }
};
#endif

}  // namespace
}  // namespace breccia::simd
