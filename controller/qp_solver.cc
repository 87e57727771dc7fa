#include "controller/qp_solver.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <string>

#include "robot/util/check.h"
#include "robot/util/input_error.h"

namespace vtrb::controller {
namespace {

void Require(bool ok, const char* field, const char* allowed) {
  if (!ok) throw InputError(std::string("qp solver: field '") + field + "' must be " + allowed);
}

double InfNorm(const Eigen::VectorXd& v) { return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0; }

}  // namespace

void DenseQpSolver::Config::Validate() const {
  Require(max_iterations >= 1 && max_iterations <= 100000, "max_iterations", "in [1, 100000]");
  Require(tolerance > 0 && tolerance <= 1, "tolerance", "in (0, 1]");
  Require(rho > 0 && rho <= 1e6, "rho", "in (0, 1e6]");
  Require(sigma > 0 && sigma <= 1, "sigma", "in (0, 1]");
  Require(alpha > 0 && alpha < 2, "alpha", "in (0, 2)");
  Require(adapt_every >= 0, "adapt_every", ">= 0");
}

DenseQpSolver::DenseQpSolver(const Config& config) : config_(config) { config.Validate(); }

DenseQpSolver::Result DenseQpSolver::Solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                                           const Eigen::MatrixXd& A, const Eigen::VectorXd& l,
                                           const Eigen::VectorXd& u,
                                           const Eigen::VectorXd& y_start) const {
  const Eigen::Index n = H.rows();
  const Eigen::Index m = A.rows();
  VTRB_CHECK(H.cols() == n && g.size() == n && A.cols() == n && l.size() == m && u.size() == m);
  VTRB_CHECK(y_start.size() == 0 || y_start.size() == m);

  // The KKT system of the x-update, factored once per step size.
  double rho = config_.rho;
  const Eigen::MatrixXd AtA = A.transpose() * A;
  const auto factor = [&](double r) {
    Eigen::MatrixXd K = H + r * AtA;
    K.diagonal().array() += config_.sigma;
    return Eigen::LLT<Eigen::MatrixXd>(K);
  };
  Eigen::LLT<Eigen::MatrixXd> llt = factor(rho);

  Result result;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(m).cwiseMax(l).cwiseMin(u);
  Eigen::VectorXd y = y_start.size() ? y_start : Eigen::VectorXd::Zero(m);
  Eigen::VectorXd Ax(m), Hx(n), Aty(n);
  const double g_norm = InfNorm(g);
  for (int k = 1; k <= config_.max_iterations; ++k) {
    // ADMM step: x-update by the factored system, relaxed z-update by projection, dual ascent.
    const Eigen::VectorXd x_tilde =
        llt.solve(config_.sigma * x - g + A.transpose() * (rho * z - y));
    const Eigen::VectorXd z_tilde = A * x_tilde;
    x = config_.alpha * x_tilde + (1.0 - config_.alpha) * x;
    const Eigen::VectorXd z_relaxed = config_.alpha * z_tilde + (1.0 - config_.alpha) * z;
    const Eigen::VectorXd z_next = (z_relaxed + y / rho).cwiseMax(l).cwiseMin(u);
    y += rho * (z_relaxed - z_next);
    z = z_next;

    // Residuals: stop when both are small.
    Ax.noalias() = A * x;
    Hx.noalias() = H * x;
    Aty.noalias() = A.transpose() * y;
    result.primal_residual = InfNorm(Ax - z);
    result.dual_residual = InfNorm(Hx + g + Aty);
    result.iterations = k;
    if (result.primal_residual <= config_.tolerance && result.dual_residual <= config_.tolerance) {
      result.converged = true;
      break;
    }

    // Step size from the ratio of the scaled residuals (OSQP's rule), refactoring on a change.
    if (config_.adapt_every > 0 && k % config_.adapt_every == 0) {
      const double primal = result.primal_residual / std::max({InfNorm(Ax), InfNorm(z), 1e-12});
      const double dual =
          result.dual_residual / std::max({InfNorm(Hx), InfNorm(Aty), g_norm, 1e-12});
      const double next = std::clamp(rho * std::sqrt(primal / std::max(dual, 1e-12)), 1e-6, 1e6);
      if (next > 5.0 * rho || next < 0.2 * rho) {
        rho = next;
        llt = factor(rho);
      }
    }
  }
  result.z = x;
  result.y = y;
  return result;
}

}  // namespace vtrb::controller
