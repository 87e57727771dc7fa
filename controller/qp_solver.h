#pragma once

#include <Eigen/Core>

namespace vtrb::controller {

/// Dense convex QP, small (tens of variables):  minimise 1/2 z' H z + g' z  s.t.  l <= A z <= u.
/// Solved by ADMM in the form OSQP uses (Stellato et al. 2020) with dense Cholesky factors and
/// a step size adapted from the residuals. Deterministic: a fixed sequence of operations for a
/// given input. Not exact at the constraints (within `tolerance`); callers that need a hard
/// guarantee project what they use.
class DenseQpSolver {
 public:
  struct Config {
    int max_iterations = 200;
    double tolerance = 1e-5;  ///< absolute primal and dual residual, infinity norm
    double rho = 0.1;         ///< initial ADMM step size
    double sigma = 1e-6;      ///< proximal regularisation
    double alpha = 1.6;       ///< over-relaxation in (0, 2)
    int adapt_every = 25;     ///< iterations between step size updates (0: never)

    bool operator==(const Config&) const = default;

    /// Throws vtrb::InputError naming the field when a value is out of range.
    void Validate() const;
  };

  struct Result {
    Eigen::VectorXd z;  ///< the minimiser
    Eigen::VectorXd y;  ///< multipliers of the constraints (for a warm start)
    int iterations = 0;
    bool converged = false;
    double primal_residual = 0.0;  ///< max |A z - projection onto [l, u]|
    double dual_residual = 0.0;    ///< max |H z + g + A' y|
  };

  /// Throws vtrb::InputError naming the field when a value is out of range.
  explicit DenseQpSolver(const Config& config);

  /// H positive semi-definite n x n, A m x n, l <= u (entries may be +-infinity). Starts from
  /// z = 0 and the multipliers y_start (size m; empty: zero).
  Result Solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A,
               const Eigen::VectorXd& l, const Eigen::VectorXd& u,
               const Eigen::VectorXd& y_start = {}) const;

  const Config& config() const { return config_; }

 private:
  Config config_;
};

}  // namespace vtrb::controller
