#include "small_gemm_avx512.h"

#if ASC_FISH_GEMM_AVX512_DISPATCH

// GCC 12 raises false -W(maybe-)uninitialized inside its own AVX-512 intrinsics headers (their
// undefined pass-through operands), as the native build notes; the warnings are errors here.
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

#include <atomic>
#include <cstdlib>

// Only the functions below are compiled for AVX-512 (the target attribute), not the file, and they
// call nothing but intrinsics: no inline function shared with other files (Eigen's) gets an
// AVX-512 copy the linker could hand to the portable code.
#define ASC_FISH_AVX512 __attribute__((target("avx512f,avx2,fma")))

namespace asc_fish {
namespace detail {

namespace {

using Eigen::Index;
using V = __m512;

// The element-wise steps of a register block on 16 floats, or on the first 8 of them (kHalf: the
// masked lanes load zeros and are never stored). Each lane does what the portable kernel does to
// it: acc = fma(a, b, acc) over k in order from zero, then base + acc, then the activation,
// Eigen's (repeated step by step here, checked bit for bit against it by small_gemm_test), so the
// bits are the same.
template <bool kHalf>
ASC_FISH_AVX512 inline V load(const float* p) {
  if constexpr (kHalf) {
    return _mm512_maskz_loadu_ps(0x00ff, p);
  } else {
    return _mm512_loadu_ps(p);
  }
}

// Eigen's generic_fast_tanh_float (its ptanh of 8 floats in an FMA build) on 16: the same clamp
// (min then max, Eigen's operand order), the same multiply-adds in the same order, the same
// division and the same small-argument select.
ASC_FISH_AVX512 inline V tanh16(V a) {
  const V x = _mm512_max_ps(_mm512_set1_ps(-7.99881172180175781f),
                            _mm512_min_ps(_mm512_set1_ps(7.99881172180175781f), a));
  const V abs = _mm512_castsi512_ps(_mm512_and_si512(_mm512_castps_si512(a), _mm512_set1_epi32(0x7fffffff)));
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

template <bool kHalf>
ASC_FISH_AVX512 inline void store(float* p, V v, GemmActivation act) {
  if (act == GemmActivation::kRelu) {
    v = _mm512_max_ps(_mm512_setzero_ps(), v);  // Eigen's pmax(v, 0) is max_ps(0, v): -0, NaN kept
  } else if (act == GemmActivation::kTanh) {
    v = tanh16(v);
  }
  if constexpr (kHalf) {
    _mm512_mask_storeu_ps(p, 0x00ff, v);
  } else {
    _mm512_storeu_ps(p, v);
  }
}

// MR vectors of rows (16 floats each, or 8 with kHalf) by NR columns, the whole inner dimension.
template <int MR, int NR, bool kHalf>
ASC_FISH_AVX512 inline void block(Index k, const float* a, Index lda, const float* b, Index b_rs,
                                  Index b_cs, float* c, Index ldc, bool accumulate,
                                  const float* bias, GemmActivation act) {
  V acc[MR][NR];
  for (int i = 0; i < MR; ++i) {
    for (int j = 0; j < NR; ++j) acc[i][j] = _mm512_setzero_ps();
  }
  for (Index p = 0; p < k; ++p) {
    V av[MR];
    for (int i = 0; i < MR; ++i) av[i] = load<kHalf>(a + p * lda + i * 16);
    const float* bp = b + p * b_rs;
    for (int j = 0; j < NR; ++j) {
      const V bv = _mm512_set1_ps(bp[j * b_cs]);
      for (int i = 0; i < MR; ++i) acc[i][j] = _mm512_fmadd_ps(av[i], bv, acc[i][j]);
    }
  }
  for (int i = 0; i < MR; ++i) {
    const V bv = bias != nullptr ? load<kHalf>(bias + i * 16) : _mm512_setzero_ps();
    for (int j = 0; j < NR; ++j) {
      float* dst = c + j * ldc + i * 16;
      store<kHalf>(dst, _mm512_add_ps(accumulate ? load<kHalf>(dst) : bv, acc[i][j]), act);
    }
  }
}

// One band of rows starting at row r: NR columns at a time, then the last ones in blocks of 8, 4,
// 2 and 1 (each column's arithmetic is the same in any block).
template <int MR, int NR, bool kHalf = false>
ASC_FISH_AVX512 void band(Index r, Index n, Index k, const float* a, Index lda, const float* b,
                          Index b_rs, Index b_cs, float* c, Index ldc, bool accumulate,
                          const float* bias, GemmActivation act) {
  const float* bias_r = bias != nullptr ? bias + r : nullptr;
  Index j = 0;
  for (; j + NR <= n; j += NR) {
    block<MR, NR, kHalf>(k, a + r, lda, b + j * b_cs, b_rs, b_cs, c + j * ldc + r, ldc, accumulate, bias_r, act);
  }
  if constexpr (NR > 8) {
    if (n - j >= 8) {
      block<MR, 8, kHalf>(k, a + r, lda, b + j * b_cs, b_rs, b_cs, c + j * ldc + r, ldc, accumulate, bias_r, act);
      j += 8;
    }
  }
  if (n - j >= 4) {
    block<MR, 4, kHalf>(k, a + r, lda, b + j * b_cs, b_rs, b_cs, c + j * ldc + r, ldc, accumulate, bias_r, act);
    j += 4;
  }
  if (n - j >= 2) {
    block<MR, 2, kHalf>(k, a + r, lda, b + j * b_cs, b_rs, b_cs, c + j * ldc + r, ldc, accumulate, bias_r, act);
    j += 2;
  }
  if (n - j >= 1) block<MR, 1, kHalf>(k, a + r, lda, b + j * b_cs, b_rs, b_cs, c + j * ldc + r, ldc, accumulate, bias_r, act);
}

}  // namespace

// 32 vector registers: 64 rows by 6 columns (24 accumulators, 4 row loads, a broadcast), then
// 32 rows by 12 columns, 16 by 12, and a last 8 rows (half registers) by 12.
ASC_FISH_AVX512 void smallGemmAvx512Rows(Index rows, Index n, Index k, const float* a, Index lda,
                                         const float* b, Index b_rs, Index b_cs, float* c,
                                         Index ldc, bool accumulate, const float* bias,
                                         GemmActivation act) {
  Index r = 0;
  for (; r + 64 <= rows; r += 64) band<4, 6>(r, n, k, a, lda, b, b_rs, b_cs, c, ldc, accumulate, bias, act);
  if (r + 32 <= rows) {
    band<2, 12>(r, n, k, a, lda, b, b_rs, b_cs, c, ldc, accumulate, bias, act);
    r += 32;
  }
  if (r + 16 <= rows) {
    band<1, 12>(r, n, k, a, lda, b, b_rs, b_cs, c, ldc, accumulate, bias, act);
    r += 16;
  }
  if (r + 8 <= rows) band<1, 12, true>(r, n, k, a, lda, b, b_rs, b_cs, c, ldc, accumulate, bias, act);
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
