#include "controller/qp_solver.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "robot/util/input_error.h"

namespace vtrb::controller {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(DenseQpSolver, UnconstrainedMatchesTheLinearSolve) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  const Eigen::MatrixXd M = Eigen::MatrixXd::NullaryExpr(6, 6, [&] { return normal(rng); });
  const Eigen::MatrixXd H = M * M.transpose() + Eigen::MatrixXd::Identity(6, 6);
  const Eigen::VectorXd g = Eigen::VectorXd::NullaryExpr(6, [&] { return normal(rng); });
  const Eigen::VectorXd expected = H.llt().solve(-g);
  // Loose bounds only.
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(6, 6);
  const Eigen::VectorXd l = Eigen::VectorXd::Constant(6, -kInf), u = -l;
  const DenseQpSolver::Result result = DenseQpSolver({}).Solve(H, g, A, l, u);
  EXPECT_TRUE(result.converged);
  EXPECT_LT((result.z - expected).lpNorm<Eigen::Infinity>(), 1e-4);
}

TEST(DenseQpSolver, BoxAndGeneralConstraints) {
  // min (x - 2)^2 + (y + 1)^2  s.t.  0 <= x <= 1, -0.5 <= y <= 0.5: the corner (1, -0.5).
  const Eigen::MatrixXd H = 2.0 * Eigen::MatrixXd::Identity(2, 2);
  const Eigen::VectorXd g = Eigen::Vector2d(-4.0, 2.0);
  const DenseQpSolver solver({});
  const DenseQpSolver::Result box = solver.Solve(H, g, Eigen::MatrixXd::Identity(2, 2),
                                                 Eigen::Vector2d(0, -0.5), Eigen::Vector2d(1, 0.5));
  EXPECT_TRUE(box.converged);
  EXPECT_NEAR(box.z.x(), 1.0, 1e-4);
  EXPECT_NEAR(box.z.y(), -0.5, 1e-4);

  // min (x - 1)^2 + (y - 1)^2  s.t.  x + y <= 1: (0.5, 0.5), multiplier 1.
  const Eigen::MatrixXd A = Eigen::RowVector2d(1.0, 1.0);
  const DenseQpSolver::Result half =
      solver.Solve(H, Eigen::Vector2d(-2.0, -2.0), A, Eigen::VectorXd::Constant(1, -kInf),
                   Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_TRUE(half.converged);
  EXPECT_NEAR(half.z.x(), 0.5, 1e-4);
  EXPECT_NEAR(half.z.y(), 0.5, 1e-4);
  EXPECT_NEAR(half.y(0), 1.0, 1e-3);
}

TEST(DenseQpSolver, DeterministicAndWarmStartable) {
  const Eigen::MatrixXd H = Eigen::Vector3d(1.0, 2.0, 3.0).asDiagonal();
  const Eigen::VectorXd g = Eigen::Vector3d(-5.0, 1.0, -1.0);
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(3, 3);
  const Eigen::VectorXd l = Eigen::Vector3d::Constant(-1.0), u = -l;
  const DenseQpSolver solver({});
  const DenseQpSolver::Result a = solver.Solve(H, g, A, l, u);
  const DenseQpSolver::Result b = solver.Solve(H, g, A, l, u);
  EXPECT_EQ(a.z, b.z);  // bit for bit
  EXPECT_EQ(a.iterations, b.iterations);
  const DenseQpSolver::Result warm = solver.Solve(H, g, A, l, u, a.y);
  EXPECT_LE(warm.iterations, a.iterations);
  EXPECT_LT((warm.z - Eigen::Vector3d(1.0, -0.5, 0.3333333)).lpNorm<Eigen::Infinity>(), 1e-4);
}

TEST(DenseQpSolver, RejectsBadConfigNamingTheField) {
  try {
    DenseQpSolver({.alpha = 2.0});
    FAIL() << "accepted alpha 2";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("alpha"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DenseQpSolver({.max_iterations = 0}), InputError);
}

}  // namespace
}  // namespace vtrb::controller
