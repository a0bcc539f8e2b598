#include "asc_fish/core/learning/small_gemm.h"

#include <stdexcept>
#include <type_traits>

#include "small_gemm_avx512.h"

// Eigen's packet types carry alignment attributes that a template argument drops; harmless here,
// the loads and stores are unaligned ones.
#pragma GCC diagnostic ignored "-Wignored-attributes"

namespace asc_fish {

namespace {

using Eigen::Index;

// One register block: MR packets of rows by NR columns, the whole inner dimension at once.
// Whether act is applied in the register blocks (Eigen has a packet tanh for this scalar type).
template <typename S>
bool fusedActivation(GemmActivation act) {
  return act != GemmActivation::kTanh || Eigen::internal::packet_traits<S>::HasTanh;
}

template <typename S, int MR, int NR>
inline void block(Index k, const S* a, Index lda, const S* b, Index b_rs, Index b_cs, S* c,
                  Index ldc, bool accumulate, const S* bias, GemmActivation act) {
  using Packet = typename Eigen::internal::packet_traits<S>::type;
  constexpr int P = Eigen::internal::unpacket_traits<Packet>::size;
  Packet acc[MR][NR];
  for (int i = 0; i < MR; ++i) {
    for (int j = 0; j < NR; ++j) acc[i][j] = Eigen::internal::pset1<Packet>(S(0));
  }
  for (Index p = 0; p < k; ++p) {
    Packet av[MR];
    for (int i = 0; i < MR; ++i) av[i] = Eigen::internal::ploadu<Packet>(a + p * lda + i * P);
    const S* bp = b + p * b_rs;
    for (int j = 0; j < NR; ++j) {
      const Packet bv = Eigen::internal::pset1<Packet>(bp[j * b_cs]);
      for (int i = 0; i < MR; ++i) acc[i][j] = Eigen::internal::pmadd(av[i], bv, acc[i][j]);
    }
  }
  for (int i = 0; i < MR; ++i) {
    const Packet bv = bias != nullptr ? Eigen::internal::ploadu<Packet>(bias + i * P)
                                      : Eigen::internal::pset1<Packet>(S(0));
    for (int j = 0; j < NR; ++j) {
      S* dst = c + j * ldc + i * P;
      const Packet base = accumulate ? Eigen::internal::ploadu<Packet>(dst) : bv;
      Packet v = Eigen::internal::padd(base, acc[i][j]);
      if (act == GemmActivation::kRelu) {
        v = Eigen::internal::pmax(v, Eigen::internal::pset1<Packet>(S(0)));
      } else if constexpr (Eigen::internal::packet_traits<S>::HasTanh) {
        if (act == GemmActivation::kTanh) v = Eigen::internal::ptanh(v);
      }
      Eigen::internal::pstoreu(dst, v);
    }
  }
}

template <typename S, int MR, int NR>
void columnRemainder(Index cols, Index k, const S* a, Index lda, const S* b, Index b_rs,
                     Index b_cs, S* c, Index ldc, bool accumulate, const S* bias, GemmActivation act) {
  if constexpr (NR > 0) {
    if (cols == NR) {
      block<S, MR, NR>(k, a, lda, b, b_rs, b_cs, c, ldc, accumulate, bias, act);
    } else {
      columnRemainder<S, MR, NR - 1>(cols, k, a, lda, b, b_rs, b_cs, c, ldc, accumulate, bias, act);
    }
  }
}

// Rows [0, MR * P * blocks) of the product, NR columns at a time.
template <typename S, int MR, int NR>
void rowBlocks(Index blocks, Index n, Index k, const S* a, Index lda, const S* b, Index b_rs,
               Index b_cs, S* c, Index ldc, bool accumulate, const S* bias, GemmActivation act) {
  using Packet = typename Eigen::internal::packet_traits<S>::type;
  constexpr int P = Eigen::internal::unpacket_traits<Packet>::size;
  for (Index rb = 0; rb < blocks; ++rb) {
    const Index r = rb * MR * P;
    const S* bias_r = bias != nullptr ? bias + r : nullptr;
    Index j = 0;
    for (; j + NR <= n; j += NR) {
      block<S, MR, NR>(k, a + r, lda, b + j * b_cs, b_rs, b_cs, c + j * ldc + r, ldc, accumulate,
                       bias_r, act);
    }
    if (j < n) {
      columnRemainder<S, MR, NR - 1>(n - j, k, a + r, lda, b + j * b_cs, b_rs, b_cs,
                                     c + j * ldc + r, ldc, accumulate, bias_r, act);
    }
  }
}

// One row past the last full packet (an output layer's one or two units, a first layer's three or
// four inputs): vectorised along whichever of B's dimensions is contiguous.
template <typename S>
void tailRow(Index n, Index k, const S* a, Index lda, const S* b, Index b_rs, Index b_cs, S* c,
             Index ldc, bool accumulate, const S* bias) {
  using Vector = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  using Stride = Eigen::InnerStride<Eigen::Dynamic>;
  Eigen::Map<Vector, 0, Stride> row(c, n, Stride(ldc));
  const Eigen::Map<const Vector, 0, Stride> arow(a, k, Stride(lda));
  if (b_rs == 1) {
    // C(0, j) = dot(A's row, B's column j): B's columns are contiguous.
    thread_local Vector a_contiguous;
    a_contiguous = arow;
    for (Index j = 0; j < n; ++j) {
      const S dot = a_contiguous.dot(Eigen::Map<const Vector>(b + j * b_cs, k));
      row[j] = (accumulate ? row[j] : (bias != nullptr ? *bias : S(0))) + dot;
    }
  } else {
    // C's row = sum over p of A(0, p) times B's row p: B's rows are contiguous (b_cs == 1).
    thread_local Vector sum;
    sum.setZero(n);
    for (Index p = 0; p < k; ++p) {
      sum += arow[p] * Eigen::Map<const Vector, 0, Stride>(b + p * b_rs, n, Stride(b_cs));
    }
    if (accumulate) {
      row += sum;
    } else {
      row = sum.array() + (bias != nullptr ? *bias : S(0));
    }
  }
}

// Rows [0, the last full packet) of the product, in register blocks; returns how many.
template <typename S>
Index portableRows(Index m, Index n, Index k, const S* a, Index lda, const S* b, Index b_rs,
                   Index b_cs, S* c, Index ldc, bool accumulate, const S* bias, GemmActivation act) {
  using Packet = typename Eigen::internal::packet_traits<S>::type;
  constexpr int P = Eigen::internal::unpacket_traits<Packet>::size;
  // Two packets by six columns: 12 accumulators, 2 row loads and a broadcast fit the 16 vector
  // registers of AVX2; one packet by six for a last odd packet of rows. With AVX-512's 32
  // registers, four packets by six (24 + 4 + 1) first: a 64-unit layer's rows in one block, so
  // each element of B is broadcast once instead of twice.
  // (if constexpr, not #if: SSE's register count is written with sizeof, which #if cannot read.)
  Index done = 0;
  if constexpr (EIGEN_ARCH_DEFAULT_NUMBER_OF_REGISTERS >= 32) {
    const Index quads = m / (4 * P);
    rowBlocks<S, 4, 6>(quads, n, k, a, lda, b, b_rs, b_cs, c, ldc, accumulate, bias, act);
    done = quads * 4 * P;
  }
  const Index pairs = (m - done) / (2 * P);
  rowBlocks<S, 2, 6>(pairs, n, k, a + done, lda, b, b_rs, b_cs, c + done, ldc, accumulate,
                     bias != nullptr ? bias + done : nullptr, act);
  done += pairs * 2 * P;
  if (m - done >= P) {
    rowBlocks<S, 1, 6>(1, n, k, a + done, lda, b, b_rs, b_cs, c + done, ldc, accumulate,
                       bias != nullptr ? bias + done : nullptr, act);
    done += P;
  }
  return done;
}

template <typename S>
void gemm(bool avx512, Index m, Index n, Index k, const S* a, Index lda, const S* b, Index b_rs,
          Index b_cs, S* c, Index ldc, bool accumulate, const S* bias, GemmActivation act) {
  const GemmActivation in_blocks = fusedActivation<S>(act) ? act : GemmActivation::kNone;
  Index done = 0;
#if ASC_FISH_GEMM_AVX512_DISPATCH
  if constexpr (std::is_same_v<S, float>) {
    if (avx512) {
      done = m / 8 * 8;  // the rows portableRows does in 8-float packets
      detail::smallGemmAvx512Rows(done, n, k, a, lda, b, b_rs, b_cs, c, ldc, accumulate, bias, in_blocks);
    }
  }
  if (!avx512) done = portableRows<S>(m, n, k, a, lda, b, b_rs, b_cs, c, ldc, accumulate, bias, in_blocks);
#else
  (void)avx512;
  done = portableRows<S>(m, n, k, a, lda, b, b_rs, b_cs, c, ldc, accumulate, bias, in_blocks);
#endif
  const Index blocked = done;
  for (; done < m; ++done) {
    tailRow<S>(n, k, a + done, lda, b, b_rs, b_cs, c + done, ldc, accumulate,
               bias != nullptr ? bias + done : nullptr);
  }
  // The activation of the rows the blocks did not apply it to.
  const Index from = in_blocks == act ? blocked : 0;
  if (act == GemmActivation::kNone || from == m) return;
  using Matrix = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  Eigen::Map<Matrix, 0, Eigen::OuterStride<>> rest(c + from, m - from, n, Eigen::OuterStride<>(ldc));
  if (act == GemmActivation::kTanh) {
    rest = rest.array().tanh();
  } else {
    rest = rest.cwiseMax(S(0));
  }
}

}  // namespace

bool gemmKernelAvailable(GemmKernel kernel) {
#if ASC_FISH_GEMM_AVX512_DISPATCH
  if (kernel == GemmKernel::kAvx512) return detail::avx512Available();
#endif
  return kernel == GemmKernel::kPortable;
}

GemmKernel gemmKernel() {
#if ASC_FISH_GEMM_AVX512_DISPATCH
  if (detail::avx512Chosen().load(std::memory_order_relaxed)) return GemmKernel::kAvx512;
#endif
  return GemmKernel::kPortable;
}

void setGemmKernel(GemmKernel kernel) {
  if (!gemmKernelAvailable(kernel)) {
    throw std::invalid_argument("setGemmKernel: the AVX-512 kernel is not available here (not built "
                                "for this instruction set, or the CPU lacks AVX-512F)");
  }
#if ASC_FISH_GEMM_AVX512_DISPATCH
  detail::avx512Chosen().store(kernel == GemmKernel::kAvx512, std::memory_order_relaxed);
#endif
}

void smallGemmWith(GemmKernel kernel, Index m, Index n, Index k, const float* a, Index lda,
                   const float* b, Index b_rs, Index b_cs, float* c, Index ldc, bool accumulate,
                   const float* bias, GemmActivation act) {
  if (!gemmKernelAvailable(kernel)) {
    throw std::invalid_argument("smallGemmWith: the AVX-512 kernel is not available here (not built "
                                "for this instruction set, or the CPU lacks AVX-512F)");
  }
  gemm<float>(kernel == GemmKernel::kAvx512, m, n, k, a, lda, b, b_rs, b_cs, c, ldc, accumulate, bias, act);
}

template <typename S>
void smallGemm(Index m, Index n, Index k, const S* a, Index lda, const S* b, Index b_rs,
               Index b_cs, S* c, Index ldc, bool accumulate, const S* bias, GemmActivation act) {
  bool avx512 = false;
#if ASC_FISH_GEMM_AVX512_DISPATCH
  if constexpr (std::is_same_v<S, float>) avx512 = detail::avx512Chosen().load(std::memory_order_relaxed);
#endif
  gemm<S>(avx512, m, n, k, a, lda, b, b_rs, b_cs, c, ldc, accumulate, bias, act);
}

template <typename S>
void smallTranspose(Index rows, Index cols, const S* in, Index ldi, S* out) {
  using Packet = typename Eigen::internal::packet_traits<S>::type;
  constexpr int P = Eigen::internal::unpacket_traits<Packet>::size;
  const Index full_r = rows / P * P, full_c = cols / P * P;
  for (Index c0 = 0; c0 < full_c; c0 += P) {
    for (Index r0 = 0; r0 < full_r; r0 += P) {
      Eigen::internal::PacketBlock<Packet, P> tile;
      for (int j = 0; j < P; ++j) tile.packet[j] = Eigen::internal::ploadu<Packet>(in + (c0 + j) * ldi + r0);
      Eigen::internal::ptranspose(tile);
      for (int i = 0; i < P; ++i) Eigen::internal::pstoreu(out + (r0 + i) * cols + c0, tile.packet[i]);
    }
  }
  // The edges past the last full tile, element by element.
  for (Index c = 0; c < cols; ++c) {
    for (Index r = (c < full_c ? full_r : 0); r < rows; ++r) out[r * cols + c] = in[c * ldi + r];
  }
}

template void smallTranspose<float>(Index, Index, const float*, Index, float*);
template void smallTranspose<double>(Index, Index, const double*, Index, double*);

template void smallGemm<float>(Index, Index, Index, const float*, Index, const float*, Index,
                               Index, float*, Index, bool, const float*, GemmActivation);
template void smallGemm<double>(Index, Index, Index, const double*, Index, const double*, Index,
                                Index, double*, Index, bool, const double*, GemmActivation);

}  // namespace asc_fish
