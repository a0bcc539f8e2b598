#include "asc_fish/core/learning/adam.h"

#include <gtest/gtest.h>

#include <cmath>

namespace asc_fish {
namespace {

TEST(Adam, FirstStepsMatchTheBiasCorrectedFormula) {
  AdamOptions o;
  o.lr = 0.1;
  Adam<double> adam(2, o);
  Eigen::VectorXd p(2), g1(2), g2(2);
  p << 1.0, -2.0;
  g1 << 0.5, -3.0;
  g2 << -1.0, 2.0;
  adam.step(p, g1);
  // After one step m_hat = g, v_hat = g^2: each parameter moves by lr against its gradient's sign.
  EXPECT_NEAR(p[0], 1.0 - 0.1 * 0.5 / (0.5 + 1e-8), 1e-12);
  EXPECT_NEAR(p[1], -2.0 + 0.1 * 3.0 / (3.0 + 1e-8), 1e-12);
  const Eigen::VectorXd before = p;
  adam.step(p, g2);
  for (int i = 0; i < 2; ++i) {
    const double m = 0.9 * 0.1 * g1[i] + 0.1 * g2[i];
    const double v = 0.999 * 0.001 * g1[i] * g1[i] + 0.001 * g2[i] * g2[i];
    const double m_hat = m / (1 - 0.81), v_hat = v / (1 - 0.998001);
    EXPECT_NEAR(p[i], before[i] - 0.1 * m_hat / (std::sqrt(v_hat) + 1e-8), 1e-9) << i;
  }
  EXPECT_EQ(adam.steps(), 2);
}

TEST(Adam, MinimisesAQuadratic) {
  AdamOptions o;
  o.lr = 0.05;
  Adam<float> adam(3, o);
  Eigen::VectorXf p = Eigen::VectorXf::Constant(3, 5.0f);
  const Eigen::Vector3f centre(1.0f, -2.0f, 0.5f);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::VectorXf g = 2.0f * (p - centre);
    adam.step(p, g);
  }
  EXPECT_LT((p - centre).norm(), 1e-2f);
}

TEST(Adam, RefusesBadOptionsAndSizes) {
  AdamOptions o;
  EXPECT_THROW(Adam<double>(0, o), std::invalid_argument);
  o.lr = 0.0;
  EXPECT_THROW(Adam<double>(2, o), std::invalid_argument);
  o.lr = 1e-3;
  o.beta1 = 1.0;
  EXPECT_THROW(Adam<double>(2, o), std::invalid_argument);
  Adam<double> adam(2, AdamOptions{});
  Eigen::VectorXd p = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(adam.step(p, Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace asc_fish
