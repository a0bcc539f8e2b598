#include "asc_fish/core/learning/mlp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace asc_fish {
namespace {

using MlpD = Mlp<double>;

// A scalar loss of the output, L = sum(R .* out): d L / d out = R.
double loss(const MlpD& net, const Eigen::MatrixXd& x, const Eigen::MatrixXd& r) {
  MlpD::Cache c;
  return (net.forward(x, c).array() * r.array()).sum();
}

// A 2-3-1 net's output for the columns of x, computed by hand from its parameters (the layout:
// W0 (3 x 2), b0, W1 (1 x 3), b1) with `activation` applied to the hidden layer.
template <typename Activate>
Eigen::MatrixXd byHand(const MlpD& net, const Eigen::MatrixXd& x, Activate activation) {
  const auto w0 = net.weights(0, net.params());
  const auto w1 = net.weights(1, net.params());
  const Eigen::Map<const Eigen::VectorXd> b0(net.params().data() + 6, 3);
  const double b1 = net.params()[6 + 3 + 3];
  Eigen::MatrixXd out(1, x.cols());
  for (int j = 0; j < x.cols(); ++j) {
    out(0, j) = b1;
    for (int h = 0; h < 3; ++h) out(0, j) += w1(0, h) * activation(w0(h, 0) * x(0, j) + w0(h, 1) * x(1, j) + b0[h]);
  }
  return out;
}

TEST(Mlp, ForwardMatchesHandComputation) {
  MlpD net(2, {3}, 1);
  Rng rng(3);
  net.initialise(rng);
  Eigen::MatrixXd x(2, 2);
  x << 0.3, -1.0, 0.7, 2.0;
  MlpD::Cache c;
  const Eigen::MatrixXd out = net.forward(x, c);
  ASSERT_EQ(out.rows(), 1);
  ASSERT_EQ(out.cols(), 2);
  const Eigen::MatrixXd expected = byHand(net, x, [](double v) { return std::tanh(v); });
  for (int j = 0; j < 2; ++j) EXPECT_NEAR(out(0, j), expected(0, j), 1e-14);
  EXPECT_EQ(net.numParams(), 2 * 3 + 3 + 3 * 1 + 1);
}

TEST(Mlp, BiasesAreTheViewAfterEachLayersWeights) {
  // The layout the hand computations above read: W0 (3 x 2), b0, W1 (1 x 3), b1.
  MlpD net(2, {3}, 1);
  EXPECT_EQ(net.biases(0, net.params()).data(), net.params().data() + 6);
  EXPECT_EQ(net.biases(0, net.params()).size(), 3);
  const Eigen::VectorXd grad = Eigen::VectorXd::Zero(net.numParams());
  EXPECT_EQ(net.biases(1, grad).data(), grad.data() + 12);
  EXPECT_EQ(net.biases(1, grad).size(), 1);
  // Written through the view, a bias is what forward adds.
  net.params().setZero();
  net.biases(1, net.params())[0] = 0.75;
  MlpD::Cache c;
  EXPECT_EQ(net.forward(Eigen::MatrixXd::Ones(2, 1), c)(0, 0), 0.75);
}

TEST(Mlp, DefaultInitialisationIsBoundedByFanIn) {
  MlpD net(16, {32, 32}, 4);
  Rng rng(1);
  net.initialise(rng);
  EXPECT_LE(net.weights(0, net.params()).cwiseAbs().maxCoeff(), 1.0 / std::sqrt(16.0));
  EXPECT_LE(net.weights(1, net.params()).cwiseAbs().maxCoeff(), 1.0 / std::sqrt(32.0));
  EXPECT_GT(net.params().cwiseAbs().maxCoeff(), 0.1);  // not all zero
}

// Sizes that reach every path of the layer product (small_gemm.h): rows in two-packet blocks, one
// packet and a tail; batches with column remainders.
struct GradientCase {
  int input;
  std::vector<int> hidden;
  int output;
  int batch;
  Activation activation;
};

class MlpGradient : public ::testing::TestWithParam<GradientCase> {};

TEST_P(MlpGradient, ParameterAndInputGradientsMatchFiniteDifferences) {
  const GradientCase& g = GetParam();
  MlpD net(g.input, g.hidden, g.output, g.activation);
  Rng rng(11);
  net.initialise(rng);
  Eigen::MatrixXd x = Eigen::MatrixXd::Random(g.input, g.batch);
  const Eigen::MatrixXd r = Eigen::MatrixXd::Random(g.output, g.batch);
  MlpD::Cache c;
  net.forward(x, c);
  Eigen::VectorXd grad = Eigen::VectorXd::Zero(net.numParams());
  Eigen::MatrixXd d_input;
  net.backward(c, r, &grad, &d_input);

  const double h = 1e-6;
  for (Eigen::Index i = 0; i < net.numParams(); ++i) {
    const double keep = net.params()[i];
    net.params()[i] = keep + h;
    const double up = loss(net, x, r);
    net.params()[i] = keep - h;
    const double down = loss(net, x, r);
    net.params()[i] = keep;
    EXPECT_NEAR(grad[i], (up - down) / (2 * h), 1e-7) << "parameter " << i;
  }
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    const double keep = x(k);
    x(k) = keep + h;
    const double up = loss(net, x, r);
    x(k) = keep - h;
    const double down = loss(net, x, r);
    x(k) = keep;
    EXPECT_NEAR(d_input(k), (up - down) / (2 * h), 1e-7) << "input " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, MlpGradient,
    ::testing::Values(GradientCase{5, {7, 6}, 3, 9, Activation::kTanh},
                      GradientCase{4, {17, 12}, 1, 13, Activation::kTanh},
                      GradientCase{3, {16, 9}, 2, 7, Activation::kRelu},
                      GradientCase{22, {8, 20}, 8, 14, Activation::kRelu}));

TEST(Mlp, ReluForwardMatchesHandComputation) {
  MlpD net(2, {3}, 1, Activation::kRelu);
  Rng rng(5);
  net.initialise(rng);
  Eigen::MatrixXd x(2, 3);
  x << 0.3, -1.0, 2.5, 0.7, 2.0, -1.5;
  MlpD::Cache c;
  const Eigen::MatrixXd out = net.forward(x, c);
  const Eigen::MatrixXd expected = byHand(net, x, [](double v) { return std::max(0.0, v); });
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(out(0, j), expected(0, j), 1e-14);
  EXPECT_STREQ(activationName(net.activation()), "relu");
  EXPECT_THROW(activationFromName("sigmoid"), std::invalid_argument);
}

TEST(Mlp, BackwardAccumulatesIntoTheGradient) {
  MlpD net(3, {4}, 2);
  Rng rng(2);
  net.initialise(rng);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(3, 5);
  const Eigen::MatrixXd r = Eigen::MatrixXd::Random(2, 5);
  MlpD::Cache c;
  Eigen::VectorXd once = Eigen::VectorXd::Zero(net.numParams());
  net.forward(x, c);
  net.backward(c, r, &once, nullptr);
  Eigen::VectorXd twice = Eigen::VectorXd::Zero(net.numParams());
  net.forward(x, c);
  net.backward(c, r, &twice, nullptr);
  net.forward(x, c);
  net.backward(c, r, &twice, nullptr);
  EXPECT_TRUE(twice.isApprox(2.0 * once, 1e-14));
}

TEST(Mlp, FloatAgreesWithDouble) {
  MlpD d(6, {32, 32}, 4);
  Rng rng(5);
  d.initialise(rng);
  Mlp<float> f(6, {32, 32}, 4);
  f.params() = d.params().cast<float>();
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(6, 10);
  MlpD::Cache cd;
  Mlp<float>::Cache cf;
  const Eigen::MatrixXd od = d.forward(x, cd);
  const Eigen::MatrixXf of = f.forward(x.cast<float>(), cf);
  EXPECT_LT((od - of.cast<double>()).cwiseAbs().maxCoeff(), 1e-5);
}

// A critic's gradient to its action alone (input rows from obs_dim): the same bits as those rows of
// the whole input gradient, whether the rows are computed alone (all past the product's last full
// packet, as the fish's 18 + 4 inputs in float) or with the rest and copied (3 + 2 in double), and
// with the input activations not even copied into the cache (they only feed the parameter gradient).
template <typename S>
void checkInputRows(int obs, int act) {
  using M = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  Mlp<S> net(obs + act, {32, 32}, 1);
  Rng rng(3);
  net.initialise(rng);
  const M x = M::Random(obs + act, 37), d = M::Random(1, 37);
  typename Mlp<S>::Cache c;
  net.forward(x, c);
  M whole, part;
  typename Mlp<S>::Cache c2 = c;
  net.backward(c, d, nullptr, &whole);
  c2.a[0].setConstant(S(1e30));  // must not be read
  net.backward(c2, d, nullptr, &part, obs);
  ASSERT_EQ(part.rows(), act);
  EXPECT_TRUE(part == whole.bottomRows(act)) << obs << " + " << act;
  EXPECT_GT(part.norm(), 0.0);
  EXPECT_THROW(net.backward(c, d, nullptr, &part, obs + act), std::invalid_argument);
  EXPECT_THROW(net.backward(c, d, nullptr, &part, -1), std::invalid_argument);
}

TEST(Mlp, InputGradientOfTheLastRowsAloneIsTheSame) {
  checkInputRows<float>(18, 4);
  checkInputRows<double>(3, 2);
  checkInputRows<float>(3, 14);
}

TEST(Mlp, RefusesBadSizes) {
  EXPECT_THROW(MlpD(0, {32}, 1), std::invalid_argument);
  EXPECT_THROW(MlpD(3, {32, 0}, 1), std::invalid_argument);
  EXPECT_THROW(MlpD(3, {32}, 0), std::invalid_argument);
  MlpD net(3, {4}, 1);
  MlpD::Cache c;
  EXPECT_THROW(net.forward(Eigen::MatrixXd::Zero(4, 2), c), std::invalid_argument);
  net.forward(Eigen::MatrixXd::Zero(3, 2), c);
  EXPECT_THROW(net.backward(c, Eigen::MatrixXd::Zero(1, 3), nullptr, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace asc_fish
