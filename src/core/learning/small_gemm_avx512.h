#pragma once
// The AVX-512 kernel smallGemm<float> dispatches to at run time (small_gemm.h says why the bits
// are the same). Built only where the portable build is AVX2 + FMA (its float packet is 8 floats,
// multiply-adds fused): there the per-element arithmetic is the AVX-512 kernel's; on any other
// instruction set (SSE2 without FMA, or a native AVX-512 build that needs no dispatch) it is not.
#include <Eigen/Core>
#include <atomic>

#include "asc_fish/core/learning/small_gemm.h"

#if defined(__GNUC__) && defined(__x86_64__) && defined(__AVX2__) && defined(__FMA__) && \
    !defined(__AVX512F__)
#define ASC_FISH_GEMM_AVX512_DISPATCH 1
#else
#define ASC_FISH_GEMM_AVX512_DISPATCH 0
#endif

namespace asc_fish {
namespace detail {

#if ASC_FISH_GEMM_AVX512_DISPATCH
// Rows [0, rows) of C = act(A B + bias) (or C += A B), rows a multiple of 8: the rows the portable
// kernel does in packets.
void smallGemmAvx512Rows(Eigen::Index rows, Eigen::Index n, Eigen::Index k, const float* a,
                         Eigen::Index lda, const float* b, Eigen::Index b_rs, Eigen::Index b_cs,
                         float* c, Eigen::Index ldc, bool accumulate, const float* bias,
                         GemmActivation act);
// The CPU has AVX-512F.
bool avx512Available();
// Whether smallGemm<float> uses it: at first available and not switched off by ASC_FISH_NO_AVX512
// in the environment; setGemmKernel changes it.
std::atomic<bool>& avx512Chosen();
#endif

}  // namespace detail
}  // namespace asc_fish
