#pragma once
// smallGemm: C (+)= A * B for the compensator's layer shapes (tens of rows, a hundred or a few
// hundred columns), written for them because Eigen's general product is tuned for large matrices:
// each call packs both operands into scratch panels, zeroes the destination first and sizes its
// cache blocks, which at 64 x 64 by 64 x 100 costs as much as a fifth of the product and at the
// input and output layers (3-22 inputs, 1-8 outputs) more than the product itself. Here the rows of
// A are walked in register blocks of 2 packets by 6 columns straight from A's column-major storage
// (a layer's weights fit in L1, so packing buys nothing), and the bias is added in the same pass.
//
// A is column-major M x K with leading dimension lda; B is read element by element as
// B(k, j) = b[k * b_rs + j * b_cs], so a transposed operand (a weight gradient's activations) needs
// no copy; one of b_rs, b_cs must be 1. C is column-major with leading dimension ldc. Rows past
// the last full packet are done one at a time, vectorised along B's contiguous dimension.
//
// Written with Eigen's packet primitives, so it is the same code in float and double (the double
// build is the one the finite-difference tests check) on every instruction set Eigen supports.
//
// Run-time dispatch (float, in the default AVX2 + FMA build): on a CPU with AVX-512 the rows done in
// packets go to a kernel of 16-float registers (32 of them, so larger blocks), chosen once at the
// first call. It gives the same bits as the 8-float kernel: each element is still accumulated
// from zero over k in the same order with the same fused multiply-adds, then the bias or old
// value added and the activation applied by the same code; the vector width only changes how many
// elements are done at once. The rows past the last packet stay on the portable code. Setting
// ASC_FISH_NO_AVX512=1 in the environment keeps the portable kernel.
#include <Eigen/Core>

namespace asc_fish {

// What is applied to each result before it is stored (a hidden layer's activation), while it is
// still in a register.
enum class GemmActivation { kNone, kTanh, kRelu };

// C = act(A * B + bias) (bias null: none) when accumulate is false; C += A * B when it is true
// (act must then be kNone).
template <typename S>
void smallGemm(Eigen::Index m, Eigen::Index n, Eigen::Index k, const S* a, Eigen::Index lda,
               const S* b, Eigen::Index b_rs, Eigen::Index b_cs, S* c, Eigen::Index ldc,
               bool accumulate, const S* bias, GemmActivation act = GemmActivation::kNone);

// How many of an m-row product's rows smallGemm<S> does in packets (the rest, each on its own, as
// a dot product or a row sum): m rounded down to the portable packet's size.
template <typename S>
Eigen::Index smallGemmPacketRows(Eigen::Index m) {
  constexpr Eigen::Index kPacket = Eigen::internal::packet_traits<S>::size;
  return m / kPacket * kPacket;
}

// The kernel smallGemm<float> runs its packets of rows with.
enum class GemmKernel { kPortable, kAvx512 };
// kAvx512: built for (the default AVX2 + FMA x86-64 build) and the CPU has AVX-512F.
bool gemmKernelAvailable(GemmKernel kernel);
// The one smallGemm<float> uses now: AVX-512 where available unless ASC_FISH_NO_AVX512 is set.
GemmKernel gemmKernel();
// Makes smallGemm<float> use the given kernel from now on, in every thread (a benchmark or test
// comparing the two; not while another thread is in the middle of a computation that must be
// reproducible); throws std::invalid_argument for one not available.
void setGemmKernel(GemmKernel kernel);
// smallGemm<float> with the given kernel; throws std::invalid_argument for one not available.
void smallGemmWith(GemmKernel kernel, Eigen::Index m, Eigen::Index n, Eigen::Index k, const float* a,
                   Eigen::Index lda, const float* b, Eigen::Index b_rs, Eigen::Index b_cs, float* c,
                   Eigen::Index ldc, bool accumulate, const float* bias,
                   GemmActivation act = GemmActivation::kNone);

// out (cols x rows, column-major, leading dimension cols) = the transpose of in (rows x cols,
// column-major, leading dimension ldi), in register-sized square tiles.
template <typename S>
void smallTranspose(Eigen::Index rows, Eigen::Index cols, const S* in, Eigen::Index ldi, S* out);

extern template void smallTranspose<float>(Eigen::Index, Eigen::Index, const float*, Eigen::Index, float*);
extern template void smallTranspose<double>(Eigen::Index, Eigen::Index, const double*, Eigen::Index, double*);

extern template void smallGemm<float>(Eigen::Index, Eigen::Index, Eigen::Index, const float*,
                                      Eigen::Index, const float*, Eigen::Index, Eigen::Index,
                                      float*, Eigen::Index, bool, const float*, GemmActivation);
extern template void smallGemm<double>(Eigen::Index, Eigen::Index, Eigen::Index, const double*,
                                       Eigen::Index, const double*, Eigen::Index, Eigen::Index,
                                       double*, Eigen::Index, bool, const double*, GemmActivation);

}  // namespace asc_fish
