// smallGemm against Eigen's own product for the three operand layouts the networks use (weights
// times activations, a weight gradient with the activations read transposed, transposed weights
// times deltas), sizes that hit the two-packet blocks, the one-packet block, the row tail and every
// column remainder, in float and double, with each fused activation.
#include "asc_fish/core/learning/small_gemm.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace asc_fish
