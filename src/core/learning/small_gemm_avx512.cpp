#include "small_gemm_avx512.h"

#if ASC_FISH_GEMM_AVX512_DISPATCH

// GCC 12 raises false -W(maybe-)uninitialized inside its own AVX-512 intrinsics (the half
// extraction's undefined pass-through operand); the warnings are errors in this build.
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

#include <atomic>
#include <cstdlib>

// Eigen's packet types carry alignment attributes that a template argument drops; harmless here.
#pragma GCC diagnostic ignored "-Wignored-attributes"

// Only the functions below are compiled for AVX-512 (the target attribute), not the file: every
// inline function of Eigen this file instantiates stays built for the portable instruction set, so
// the linker cannot hand an AVX-512 copy of one of them to the portable code.
#define ASC_FISH_AVX512 __attribute__((target("avx512f,avx2,fma")))

namespace asc_fish {
namespace detail {

namespace {

using Eigen::Index;
using Eigen::internal::Packet8f;

// The element-wise steps of a register block, on 16 floats (zmm) or 8 (ymm). Each lane does what
// the portable kernel does to it: acc = fma(a, b, acc) over k in order from zero, then base + acc,
// then the activation, Eigen's (the ymm registers call it; the zmm ones repeat its steps, checked
// bit for bit against it by small_gemm_test), so the bits are the same.
// Eight results stored, with the activation Eigen's portable kernel applies.
ASC_FISH_AVX512 inline void storeEight(float* p, Packet8f v, GemmActivation act) {
  if (act == GemmActivation::kRelu) {
    v = Eigen::internal::pmax(v, Eigen::internal::pset1<Packet8f>(0.0f));
  } else if (act == GemmActivation::kTanh) {
    v = Eigen::internal::ptanh(v);
  }
  _mm256_storeu_ps(p, v);
}

struct Zmm {
  using V = __m512;
  static constexpr int kWidth = 16;
  ASC_FISH_AVX512 static V zero() { return _mm512_setzero_ps(); }
  ASC_FISH_AVX512 static V load(const float* p) { return _mm512_loadu_ps(p); }
  ASC_FISH_AVX512 static V broadcast(float x) { return _mm512_set1_ps(x); }
  ASC_FISH_AVX512 static V fma(V a, V b, V c) { return _mm512_fmadd_ps(a, b, c); }
  ASC_FISH_AVX512 static V add(V a, V b) { return _mm512_add_ps(a, b); }
  ASC_FISH_AVX512 static void store(float* p, V v, GemmActivation act) {
    if (act == GemmActivation::kRelu) {
      v = _mm512_max_ps(_mm512_setzero_ps(), v);  // Eigen's pmax(v, 0): max_ps(0, v), -0 and NaN kept
    } else if (act == GemmActivation::kTanh) {
      v = tanh(v);
    }
    _mm512_storeu_ps(p, v);
  }
  // Eigen's generic_fast_tanh_float (its ptanh of 8 floats in an FMA build), step by step on 16:
  // the same clamp (min then max, Eigen's operand order), the same multiply-adds in the same order,
  // the same division and the same small-argument select, so each lane gets the same bits.
  ASC_FISH_AVX512 static V tanh(V a) {
    const V x = _mm512_max_ps(_mm512_set1_ps(-7.99881172180175781f),
                              _mm512_min_ps(_mm512_set1_ps(7.99881172180175781f), a));
    const V abs = _mm512_castsi512_ps(
        _mm512_and_si512(_mm512_castps_si512(a), _mm512_set1_epi32(0x7fffffff)));
    const __mmask16 tiny = _mm512_cmp_ps_mask(abs, _mm512_set1_ps(0.0004f), _CMP_LT_OQ);
    const V x2 = _mm512_mul_ps(x, x);
    V p = _mm512_fmadd_ps(x2, _mm512_set1_ps(-2.76076847742355e-16f), _mm512_set1_ps(2.00018790482477e-13f));
    p = _mm512_fmadd_ps(x2, p, _mm512_set1_ps(-8.60467152213735e-11f));
    p = _mm512_fmadd_ps(x2, p, _mm512_set1_ps(5.12229709037114e-08f));
    p = _mm512_fmadd_ps(x2, p, _mm512_set1_ps(1.48572235717979e-05f));
    p = _mm512_fmadd_ps(x2, p, _mm512_set1_ps(6.37261928875436e-04f));
    p = _mm512_fmadd_ps(x2, p, _mm512_set1_ps(4.89352455891786e-03f));
    p = _mm512_mul_ps(x, p);
    V q = _mm512_fmadd_ps(x2, _mm512_set1_ps(1.19825839466702e-06f), _mm512_set1_ps(1.18534705686654e-04f));
    q = _mm512_fmadd_ps(x2, q, _mm512_set1_ps(2.26843463243900e-03f));
    q = _mm512_fmadd_ps(x2, q, _mm512_set1_ps(4.89352518554385e-03f));
    return _mm512_mask_blend_ps(tiny, _mm512_div_ps(p, q), x);
  }
};

struct Ymm {
  using V = __m256;
  static constexpr int kWidth = 8;
  ASC_FISH_AVX512 static V zero() { return _mm256_setzero_ps(); }
  ASC_FISH_AVX512 static V load(const float* p) { return _mm256_loadu_ps(p); }
  ASC_FISH_AVX512 static V broadcast(float x) { return _mm256_set1_ps(x); }
  ASC_FISH_AVX512 static V fma(V a, V b, V c) { return _mm256_fmadd_ps(a, b, c); }
  ASC_FISH_AVX512 static V add(V a, V b) { return _mm256_add_ps(a, b); }
  ASC_FISH_AVX512 static void store(float* p, V v, GemmActivation act) { storeEight(p, v, act); }
};

// MR vectors of rows by NR columns, the whole inner dimension at once.
template <typename T, int MR, int NR>
ASC_FISH_AVX512 inline void block(Index k, const float* a, Index lda, const float* b, Index b_rs,
                                  Index b_cs, float* c, Index ldc, bool accumulate,
                                  const float* bias, GemmActivation act) {
  using V = typename T::V;
  constexpr int W = T::kWidth;
  V acc[MR][NR];
  for (int i = 0; i < MR; ++i) {
    for (int j = 0; j < NR; ++j) acc[i][j] = T::zero();
  }
  for (Index p = 0; p < k; ++p) {
    V av[MR];
    for (int i = 0; i < MR; ++i) av[i] = T::load(a + p * lda + i * W);
    const float* bp = b + p * b_rs;
    for (int j = 0; j < NR; ++j) {
      const V bv = T::broadcast(bp[j * b_cs]);
      for (int i = 0; i < MR; ++i) acc[i][j] = T::fma(av[i], bv, acc[i][j]);
    }
  }
  for (int i = 0; i < MR; ++i) {
    const V bv = bias != nullptr ? T::load(bias + i * W) : T::zero();
    for (int j = 0; j < NR; ++j) {
      float* dst = c + j * ldc + i * W;
      T::store(dst, T::add(accumulate ? T::load(dst) : bv, acc[i][j]), act);
    }
  }
}

template <typename T, int MR, int NR>
ASC_FISH_AVX512 void columnRemainder(Index cols, Index k, const float* a, Index lda, const float* b,
                                     Index b_rs, Index b_cs, float* c, Index ldc, bool accumulate,
                                     const float* bias, GemmActivation act) {
  if constexpr (NR > 0) {
    if (cols == NR) {
      block<T, MR, NR>(k, a, lda, b, b_rs, b_cs, c, ldc, accumulate, bias, act);
    } else {
      columnRemainder<T, MR, NR - 1>(cols, k, a, lda, b, b_rs, b_cs, c, ldc, accumulate, bias, act);
    }
  }
}

// One band of MR * width rows starting at row r, NR columns at a time.
template <typename T, int MR, int NR>
ASC_FISH_AVX512 void band(Index r, Index n, Index k, const float* a, Index lda, const float* b,
                          Index b_rs, Index b_cs, float* c, Index ldc, bool accumulate,
                          const float* bias, GemmActivation act) {
  const float* bias_r = bias != nullptr ? bias + r : nullptr;
  Index j = 0;
  for (; j + NR <= n; j += NR) {
    block<T, MR, NR>(k, a + r, lda, b + j * b_cs, b_rs, b_cs, c + j * ldc + r, ldc, accumulate,
                     bias_r, act);
  }
  if (j < n) {
    columnRemainder<T, MR, NR - 1>(n - j, k, a + r, lda, b + j * b_cs, b_rs, b_cs, c + j * ldc + r,
                                   ldc, accumulate, bias_r, act);
  }
}

}  // namespace

// 32 vector registers: 64 rows by 6 columns (24 accumulators, 4 row loads, a broadcast), then
// 32 rows by 12 columns, 16 by 12, and a last 8 rows in a ymm register by 12.
ASC_FISH_AVX512 void smallGemmAvx512Rows(Index rows, Index n, Index k, const float* a, Index lda,
                                         const float* b, Index b_rs, Index b_cs, float* c,
                                         Index ldc, bool accumulate, const float* bias,
                                         GemmActivation act) {
  Index r = 0;
  for (; r + 64 <= rows; r += 64) band<Zmm, 4, 6>(r, n, k, a, lda, b, b_rs, b_cs, c, ldc, accumulate, bias, act);
  if (r + 32 <= rows) {
    band<Zmm, 2, 12>(r, n, k, a, lda, b, b_rs, b_cs, c, ldc, accumulate, bias, act);
    r += 32;
  }
  if (r + 16 <= rows) {
    band<Zmm, 1, 12>(r, n, k, a, lda, b, b_rs, b_cs, c, ldc, accumulate, bias, act);
    r += 16;
  }
  if (r + 8 <= rows) band<Ymm, 1, 12>(r, n, k, a, lda, b, b_rs, b_cs, c, ldc, accumulate, bias, act);
}

bool avx512Available() {
  static const bool available = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") != 0;
  }();
  return available;
}

std::atomic<bool>& avx512Chosen() {
  static std::atomic<bool> chosen([] {
    const char* off = std::getenv("ASC_FISH_NO_AVX512");
    return avx512Available() && !(off != nullptr && off[0] != '\0' && off[0] != '0');
  }());
  return chosen;
}

}  // namespace detail
}  // namespace asc_fish

#endif
