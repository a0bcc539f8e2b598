// smallGemm against Eigen's own product for the three operand layouts the networks use (weights
// times activations, a weight gradient with the activations read transposed, transposed weights
// times deltas), sizes that hit the two-packet blocks, the one-packet block, the row tail and every
// column remainder, in float and double, with each fused activation.
#include "asc_fish/core/learning/small_gemm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>
#include <random>
#include <stdexcept>

namespace asc_fish {
namespace {

template <typename S>
void checkShapes(S tol) {
  using M = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  using V = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  for (int m : {1, 2, 3, 4, 7, 8, 9, 16, 17, 24, 33, 64, 113}) {
    for (int n : {1, 5, 6, 7, 13, 100}) {
      for (int k : {1, 3, 4, 22, 64}) {
        const M a = M::Random(m, k), b = M::Random(k, n);
        const V bias = V::Random(m);
        const M ab = a * b;
        // C = act(A B + bias), B column-major.
        for (GemmActivation act : {GemmActivation::kNone, GemmActivation::kTanh, GemmActivation::kRelu}) {
          M c(m, n);
          smallGemm<S>(m, n, k, a.data(), m, b.data(), 1, k, c.data(), m, false, bias.data(), act);
          M ref = ab.colwise() + bias;
          if (act == GemmActivation::kTanh) ref = ref.array().tanh();
          if (act == GemmActivation::kRelu) ref = ref.cwiseMax(S(0));
          ASSERT_LE((c - ref).cwiseAbs().maxCoeff(), tol) << m << "x" << k << " by " << k << "x" << n;
        }
        // C += A B with B stored transposed (as a weight gradient reads the activations).
        const M bt = b.transpose();
        M c = M::Ones(m, n);
        smallGemm<S>(m, n, k, a.data(), m, bt.data(), n, 1, c.data(), m, true, nullptr);
        ASSERT_LE((c - (ab.array() + S(1)).matrix()).cwiseAbs().maxCoeff(), tol) << "transposed " << m << " " << n << " " << k;
        // Into a block of a larger matrix (leading dimension > rows), as a layer's weights in the flat vector.
        M big = M::Zero(m + 3, n);
        smallGemm<S>(m, n, k, a.data(), m, b.data(), 1, k, big.data(), m + 3, false, nullptr);
        ASSERT_LE((big.topRows(m) - ab).cwiseAbs().maxCoeff(), tol);
        ASSERT_EQ(big.bottomRows(3).cwiseAbs().maxCoeff(), S(0)) << "wrote past the block";
      }
    }
  }
}

template <typename S>
void checkTranspose() {
  using M = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  for (int rows : {1, 3, 4, 8, 9, 17, 64}) {
    for (int cols : {1, 2, 4, 8, 13, 64}) {
      const M in = M::Random(rows + 2, cols);  // leading dimension rows + 2: a block of a larger matrix
      M out(cols, rows);
      smallTranspose<S>(rows, cols, in.data(), rows + 2, out.data());
      ASSERT_TRUE(out == in.topRows(rows).transpose()) << rows << " x " << cols;
    }
  }
}

TEST(SmallGemm, TransposeIsExact) {
  checkTranspose<float>();
  checkTranspose<double>();
}

TEST(SmallGemm, MatchesEigenInDouble) { checkShapes<double>(1e-12); }
TEST(SmallGemm, MatchesEigenInFloat) { checkShapes<float>(2e-5f); }

// The AVX-512 kernel must give the portable kernel's bits, not just close values: seeded results
// (every byte-identical test, the docs' seeded tables) must not depend on the machine's CPU.
// Random shapes over every block size of both kernels, the three layouts, bias, accumulate and
// each activation; inputs with exact zeros and negative zeros (ReLU of -0, sums that cancel).
TEST(SmallGemm, Avx512KernelGivesThePortableKernelsBits) {
  if (!gemmKernelAvailable(GemmKernel::kAvx512)) {
    GTEST_SKIP() << "the AVX-512 kernel is not available here (a build other than the default "
                    "AVX2 + FMA one, or a CPU without AVX-512F): nothing to compare";
  }
  using M = Eigen::MatrixXf;
  std::mt19937 gen(17);
  std::uniform_int_distribution<int> size(1, 140), inner(1, 300), coin(0, 3);
  std::uniform_real_distribution<float> value(-1.0f, 1.0f);
  auto random = [&](Eigen::Index rows, Eigen::Index cols) {
    M x(rows, cols);
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      const int c = coin(gen);
      x.data()[i] = c == 0 ? (value(gen) < 0 ? -0.0f : 0.0f) : value(gen) * (c == 1 ? 1e3f : 1.0f);
    }
    return x;
  };
  for (int trial = 0; trial < 400; ++trial) {
    const int m = trial < 8 ? 8 * (trial + 1) : size(gen);
    const int n = size(gen) * 2, k = trial % 3 == 0 ? inner(gen) : size(gen) / 4 + 1;
    const bool transposed_b = coin(gen) == 0, accumulate = coin(gen) == 0;
    const int lda = m + coin(gen), ldc = m + coin(gen);
    const M a = random(lda, k), bias = random(m, 1);
    const M b = transposed_b ? random(n, k) : random(k, n);  // B(p, j) = b(j, p) when transposed
    const Eigen::Index b_rs = transposed_b ? n : 1, b_cs = transposed_b ? 1 : k;
    const GemmActivation act = accumulate ? GemmActivation::kNone : static_cast<GemmActivation>(coin(gen) % 3);
    const float* bias_p = !accumulate && coin(gen) != 0 ? bias.data() : nullptr;
    const M start = random(ldc, n);
    M portable = start, wide = start;
    smallGemmWith(GemmKernel::kPortable, m, n, k, a.data(), lda, b.data(), b_rs, b_cs, portable.data(),
                  ldc, accumulate, bias_p, act);
    smallGemmWith(GemmKernel::kAvx512, m, n, k, a.data(), lda, b.data(), b_rs, b_cs, wide.data(), ldc,
                  accumulate, bias_p, act);
    ASSERT_EQ(std::memcmp(portable.data(), wide.data(), sizeof(float) * portable.size()), 0)
        << "trial " << trial << ": " << m << "x" << k << " by " << k << "x" << n << (transposed_b ? " (B transposed)" : "")
        << (accumulate ? " accumulate" : "") << " activation " << static_cast<int>(act);
    // A sanity check that the comparison compares something: the product is right too.
    const M bm = transposed_b ? M(b.transpose()) : b;
    M ref = a.topRows(m) * bm;
    if (accumulate) ref += start.topRows(m);
    if (bias_p != nullptr) ref.colwise() += bias.col(0);
    if (act == GemmActivation::kTanh) ref = ref.array().tanh();
    if (act == GemmActivation::kRelu) ref = ref.cwiseMax(0.0f);
    ASSERT_LE((wide.topRows(m) - ref).cwiseAbs().maxCoeff(), 2e-3f * (1.0f + ref.cwiseAbs().maxCoeff()));
  }
}

// The fused activations over their whole range, not only where random products land: tanh's small
// arguments (|x| < 0.0004 returns x), its polynomial, its clamp near +-8 and beyond, infinities,
// NaN and signed zeros; C = act(1 * x + 0), so each result is act(x) (or act(+0) for x = -0).
TEST(SmallGemm, Avx512KernelActivationsGiveThePortableBitsOverTheirRange) {
  if (!gemmKernelAvailable(GemmKernel::kAvx512)) {
    GTEST_SKIP() << "the AVX-512 kernel is not available here: nothing to compare";
  }
  std::vector<float> x = {0.0f, -0.0f, 0.0004f, -0.0004f, 7.99881172180175781f, -7.99881172180175781f,
                          std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                          std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::denorm_min()};
  for (float e = -8.0f; e < 2.0f; e += 0.0007f) {
    x.push_back(std::pow(10.0f, e));
    x.push_back(-std::pow(10.0f, e));
  }
  const Eigen::Index n = static_cast<Eigen::Index>(x.size());
  // C = ones(rows x 1) * x(1 x n): every row of column j is act(x[j]), in every zmm and ymm block.
  const Eigen::VectorXf ones = Eigen::VectorXf::Ones(64);
  for (const Eigen::Index rows : {Eigen::Index{64}, Eigen::Index{32}, Eigen::Index{16}, Eigen::Index{8}}) {
    for (GemmActivation act : {GemmActivation::kTanh, GemmActivation::kRelu}) {
      Eigen::MatrixXf portable(rows, n), wide(rows, n);
      smallGemmWith(GemmKernel::kPortable, rows, n, 1, ones.data(), rows, x.data(), 1, 1, portable.data(), rows,
                    false, nullptr, act);
      smallGemmWith(GemmKernel::kAvx512, rows, n, 1, ones.data(), rows, x.data(), 1, 1, wide.data(), rows, false,
                    nullptr, act);
      ASSERT_EQ(std::memcmp(portable.data(), wide.data(), sizeof(float) * portable.size()), 0)
          << rows << " rows, activation " << static_cast<int>(act);
      if (act == GemmActivation::kTanh) {
        EXPECT_NEAR(wide(rows - 1, 20), std::tanh(x[20]), 1e-6f);
      }
    }
  }
}

TEST(SmallGemm, AnUnavailableKernelIsRefusedByName) {
  if (gemmKernelAvailable(GemmKernel::kAvx512)) {
    GTEST_SKIP() << "AVX-512 is available here, so nothing is refused";
  }
  float x = 1.0f, y = 0.0f;
  EXPECT_EQ(gemmKernel(), GemmKernel::kPortable);
  try {
    smallGemmWith(GemmKernel::kAvx512, 1, 1, 1, &x, 1, &x, 1, 1, &y, 1, false, nullptr);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("AVX-512"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace asc_fish
