#pragma once

#include <Eigen/Core>
#include <vector>

#include "controller/local_path.h"
#include "controller/qp_solver.h"
#include "controller/speed_profile.h"
#include "controller/tracker.h"
#include "robot/twist.h"

namespace vtrb::controller {

/// The MPC's model rolled out from the origin: a unicycle holding (v, omega) over each step with
/// the midpoint heading, and the sensitivity of every state to every command.
struct UnicycleRollout {
  std::vector<Eigen::Vector3d> states;         ///< N + 1 of (x m, y m, yaw rad)
  std::vector<Eigen::MatrixXd> sensitivities;  ///< N + 1 of 3 x 2N: d state_k / d (v_0, w_0, ..)
};

/// Rolls commands (N x (v m/s, omega rad/s)) out over steps of dt_s (N, seconds).
UnicycleRollout RollOut(const Eigen::MatrixX2d& commands, const std::vector<double>& dt_s);

/// Model-predictive path tracker on a unicycle model, after VT&R3's: at each control period it
/// plans N commands (v, omega) over a short horizon that keep the predicted vehicle on the local
/// path (lateral and heading errors at the predicted positions' closest points) at the speed the
/// curvature schedule allows, with limits on v, omega and their rates of change.
///
/// Method: sequential quadratic programming in real-time-iteration style. The previous plan,
/// shifted one period, is rolled out through the nonlinear model (midpoint integration); the
/// errors are linearised about that rollout (closest point, path normal, heading), giving a dense
/// QP in the 2N commands with box limits and rate limits, solved by ADMM (DenseQpSolver); the plan
/// is updated and the loop repeats sqp_iterations times. The first command is then clamped to the
/// limits exactly, so the command stream never exceeds them whatever the solver's accuracy.
///
/// The horizon's first step lasts one control period (what is applied before the next solve), the
/// others step_s: with the defaults, 0.1 s + 8 x 0.15 s = 1.3 s (VT&R3's 2021 config used 9 steps
/// of 0.15 s). Costs are integrals over the horizon (weights per second), with a terminal weight.
class MpcTracker final : public PathTracker {
 public:
  struct Config {
    double rate_hz = 10.0;       ///< control rate, Hz
    int horizon_steps = 9;       ///< N
    double step_s = 0.15;        ///< length of horizon steps 2..N, seconds
    SpeedScheduleConfig speed;   ///< speed by curvature and the stop at the end
    double min_speed_mps = 0.0;  ///< no reversing by default
    double max_angular_radps = 2.0;
    double max_linear_accel_mps2 = 1.0;     ///< on the command, both ways
    double max_angular_accel_radps2 = 2.0;  ///< on the command, both ways
    double lateral_weight = 20.0;           ///< per m^2 s of lateral error
    double heading_weight = 4.0;            ///< per rad^2 s of heading error
    double terminal_weight_s = 0.5;         ///< terminal cost = this x the running weights
    double speed_weight = 2.0;              ///< per (m/s)^2 s of speed below/above the schedule
    double yaw_rate_weight = 1.0;           ///< per (rad/s)^2 s of omega off v x curvature
    double accel_weight = 0.05;             ///< per (m/s^2)^2 s
    double angular_accel_weight = 0.1;      ///< per (rad/s^2)^2 s
    int sqp_iterations = 2;                 ///< linearise-and-solve rounds per control period
    DenseQpSolver::Config qp;

    bool operator==(const Config&) const = default;

    /// Throws vtrb::FieldError (an InputError) naming the field when a value is out of range;
    /// the speed schedule and QP solver throw InputError naming theirs.
    void Validate() const;
  };

  /// What the last Update planned (for plots and tests).
  struct Plan {
    std::vector<Eigen::Vector3d> states;  ///< predicted x, y, yaw, vehicle frame; N + 1
    Eigen::MatrixX2d commands;            ///< N x (v, omega)
    int qp_iterations = 0;                ///< summed over the SQP rounds
    bool converged = false;               ///< every QP met its tolerance
    bool stopping = false;                ///< at the end (or no path): ramping down, no solve
  };

  /// Throws vtrb::InputError naming the field when a value is out of range.
  explicit MpcTracker(const Config& config);

  robot::TwistCommand Update(const LocalPath& path) override;
  void Reset() override;
  double rate_hz() const override { return config_.rate_hz; }

  const Config& config() const { return config_; }
  const Plan& plan() const { return plan_; }

 private:
  /// One linearise-and-solve round on the plan in commands_.
  void Iterate(const LocalPathGeometry& geometry, const SpeedProfile& profile, double vehicle_s_m,
               int vehicle_segment);
  /// Ramps the command down to zero within the limits.
  robot::TwistCommand Stop();
  /// Clamps a command to the limits and to the change allowed since the last command.
  robot::TwistCommand Limit(double v, double omega) const;

  Config config_;
  DenseQpSolver solver_;
  std::vector<double> dt_;       ///< horizon step lengths, seconds
  Eigen::MatrixX2d commands_;    ///< the current plan, N x (v, omega)
  Eigen::VectorXd multipliers_;  ///< the QP's last multipliers (warm start), 4N or empty
  bool have_plan_ = false;
  robot::TwistCommand last_;  ///< command of the previous period
  Plan plan_;
};

}  // namespace vtrb::controller
