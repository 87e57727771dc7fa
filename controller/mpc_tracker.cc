#include "controller/mpc_tracker.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "robot/util/angle.h"
#include "robot/util/check.h"
#include "robot/util/input_error.h"
#include "robot/util/name_value.h"

namespace vtrb::controller {
namespace {

void Require(bool ok, const char* field, const char* allowed) { CheckField(ok, field, allowed); }

/// Unicycle with constant (v, omega) over dt, midpoint heading: the model and its Jacobians.
Eigen::Vector3d Step(const Eigen::Vector3d& x, double v, double omega, double dt) {
  const double mid = x.z() + 0.5 * omega * dt;
  return {x.x() + v * dt * std::cos(mid), x.y() + v * dt * std::sin(mid), x.z() + omega * dt};
}

}  // namespace

UnicycleRollout RollOut(const Eigen::MatrixX2d& commands, const std::vector<double>& dt_s) {
  const int n = static_cast<int>(commands.rows());
  VTRB_CHECK(static_cast<int>(dt_s.size()) == n);
  UnicycleRollout out;
  out.states.assign(n + 1, Eigen::Vector3d::Zero());
  out.sensitivities.assign(n + 1, Eigen::MatrixXd::Zero(3, 2 * n));
  for (int k = 0; k < n; ++k) {
    // The state, then G_{k+1} = A_k G_k + B_k (B_k in column block k), midpoint model.
    const double v = commands(k, 0), w = commands(k, 1), dt = dt_s[k];
    out.states[k + 1] = Step(out.states[k], v, w, dt);
    const double mid = out.states[k].z() + 0.5 * w * dt;
    const double c = std::cos(mid), s = std::sin(mid);
    Eigen::MatrixXd& G = out.sensitivities[k + 1];
    G = out.sensitivities[k];
    G.row(0) += -v * dt * s * out.sensitivities[k].row(2);
    G.row(1) += v * dt * c * out.sensitivities[k].row(2);
    G(0, 2 * k) = dt * c;
    G(1, 2 * k) = dt * s;
    G(0, 2 * k + 1) = -0.5 * v * dt * dt * s;
    G(1, 2 * k + 1) = 0.5 * v * dt * dt * c;
    G(2, 2 * k + 1) = dt;
  }
  return out;
}

void MpcTracker::Config::Validate() const {
  // Ranges of every field.
  Require(rate_hz >= 1 && rate_hz <= 100, "rate_hz", "in [1, 100] Hz");
  Require(horizon_steps >= 2 && horizon_steps <= 50, "horizon_steps", "in [2, 50]");
  Require(step_s >= 0.01 && step_s <= 1.0, "step_s", "in [0.01, 1] s");
  speed.Validate("mpc tracker");
  qp.Validate();
  Require(min_speed_mps >= -speed.max_speed_mps && min_speed_mps <= 0, "min_speed_mps",
          "in [-speed.max_speed_mps, 0] m/s");
  Require(max_angular_radps > 0 && max_angular_radps <= 5, "max_angular_radps", "in (0, 5] rad/s");
  Require(max_linear_accel_mps2 > 0 && max_linear_accel_mps2 <= 10, "max_linear_accel_mps2",
          "in (0, 10] m/s^2");
  Require(speed.planned_decel_mps2 <= max_linear_accel_mps2, "speed.planned_decel_mps2",
          "at most max_linear_accel_mps2");
  Require(max_angular_accel_radps2 > 0 && max_angular_accel_radps2 <= 50,
          "max_angular_accel_radps2", "in (0, 50] rad/s^2");
  const auto weight = [](double w, const char* field) {
    Require(w >= 0 && w <= 1e6, field, "in [0, 1e6]");
  };
  weight(lateral_weight, "lateral_weight");
  weight(heading_weight, "heading_weight");
  weight(terminal_weight_s, "terminal_weight_s");
  weight(speed_weight, "speed_weight");
  weight(yaw_rate_weight, "yaw_rate_weight");
  weight(accel_weight, "accel_weight");
  weight(angular_accel_weight, "angular_accel_weight");
  Require(speed_weight > 0, "speed_weight", "positive (it sets the speed)");
  Require(sqp_iterations >= 1 && sqp_iterations <= 20, "sqp_iterations", "in [1, 20]");
}

MpcTracker::MpcTracker(const Config& config) : config_(config), solver_(config.qp) {
  try {
    config.Validate();
  } catch (const FieldError& e) {
    throw InputError(std::string("mpc tracker: ") + e.what());
  }
  // Horizon steps: one control period, then step_s.
  dt_.assign(config.horizon_steps, config.step_s);
  dt_[0] = 1.0 / config.rate_hz;
  commands_ = Eigen::MatrixX2d::Zero(config.horizon_steps, 2);
}

void MpcTracker::Reset() {
  last_ = {};
  have_plan_ = false;
  commands_.setZero();
  multipliers_.resize(0);
  plan_ = {};
}

robot::TwistCommand MpcTracker::Limit(double v, double omega) const {
  const double period = 1.0 / config_.rate_hz;
  const double dv = config_.max_linear_accel_mps2 * period;
  const double dw = config_.max_angular_accel_radps2 * period;
  v = std::clamp(v, config_.min_speed_mps, config_.speed.max_speed_mps);
  omega = std::clamp(omega, -config_.max_angular_radps, config_.max_angular_radps);
  return {.linear_mps = std::clamp(v, last_.linear_mps - dv, last_.linear_mps + dv),
          .angular_radps = std::clamp(omega, last_.angular_radps - dw, last_.angular_radps + dw)};
}

robot::TwistCommand MpcTracker::Stop() {
  have_plan_ = false;
  multipliers_.resize(0);
  plan_ = {};
  plan_.stopping = true;
  last_ = Limit(0.0, 0.0);
  return last_;
}

robot::TwistCommand MpcTracker::Update(const LocalPath& path) {
  // No path, or at the end: ramp down without solving.
  if (path.points.empty()) return Stop();
  const LocalPathGeometry geometry(path);
  const SpeedProfile profile(geometry, config_.speed);
  const PathProjection vehicle = geometry.Project(Eigen::Vector2d::Zero(), 0, 3.0);
  const double v_allowed = profile.At(vehicle.s_m);
  if (v_allowed <= 0.0) return Stop();

  // Initial plan: the last one shifted by a period, or a ramp to the scheduled speed.
  const int n = config_.horizon_steps;
  if (have_plan_) {
    commands_.topRows(n - 1) = commands_.bottomRows(n - 1).eval();
    // Multipliers shift with the commands, in both blocks (limits, rates) of 2N rows.
    for (int block = 0; block < 2; ++block) {
      auto rows = multipliers_.segment(block * 2 * n, 2 * n);
      rows.head(2 * n - 2) = rows.tail(2 * n - 2).eval();
    }
  } else {
    multipliers_.resize(0);
    double t = 0.0;
    for (int k = 0; k < n; ++k) {
      t += dt_[k];
      const double v = std::min(v_allowed, last_.linear_mps + config_.max_linear_accel_mps2 * t);
      commands_(k, 0) = v;
      commands_(k, 1) = v * vehicle.curvature_per_m;
    }
  }

  // Linearise and solve, a few rounds.
  plan_ = {};
  plan_.converged = true;
  for (int round = 0; round < config_.sqp_iterations; ++round) {
    Iterate(geometry, profile, vehicle.s_m, vehicle.segment);
  }
  have_plan_ = true;

  // The first command, within the speed allowed here and the limits, exactly.
  last_ = Limit(std::min(commands_(0, 0), v_allowed), commands_(0, 1));
  plan_.commands = commands_;
  plan_.states = RollOut(commands_, dt_).states;
  return last_;
}

void MpcTracker::Iterate(const LocalPathGeometry& geometry, const SpeedProfile& profile,
                         double vehicle_s_m, int vehicle_segment) {
  const int n = config_.horizon_steps;
  const int nu = 2 * n;

  // Roll the plan out from the vehicle (the origin) and find each state's closest path point.
  const UnicycleRollout rollout = RollOut(commands_, dt_);
  const std::vector<Eigen::Vector3d>& x = rollout.states;
  std::vector<PathProjection> foot(n + 1);
  foot[0] = geometry.Project(Eigen::Vector2d::Zero(), 0, 3.0);
  foot[0].s_m = vehicle_s_m;
  foot[0].segment = vehicle_segment;
  for (int k = 0; k < n; ++k) {
    const double reach = foot[k].s_m + std::abs(commands_(k, 0)) * dt_[k] + 1.0;
    foot[k + 1] = geometry.Project(x[k + 1].head<2>(), foot[k].segment, reach);
  }

  // The errors linearised about the rollout, through the states' sensitivities to the commands.
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nu, nu);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(nu);
  const double terminal = config_.terminal_weight_s;
  for (int k = 0; k < n; ++k) {
    const Eigen::MatrixXd& G = rollout.sensitivities[k + 1];
    const double dt = dt_[k];

    // Costs on the lateral and heading errors of state k + 1 (running, plus terminal at the end).
    const PathProjection& f = foot[k + 1];
    const double scale = dt + (k == n - 1 ? terminal : 0.0);
    const Eigen::RowVectorXd lateral_row =
        -std::sin(f.heading_rad) * G.row(0) + std::cos(f.heading_rad) * G.row(1);
    const double q_lat = config_.lateral_weight * scale;
    H.noalias() += q_lat * lateral_row.transpose() * lateral_row;
    g.noalias() += q_lat * f.lateral_m * lateral_row.transpose();
    const double q_head = config_.heading_weight * scale;
    const double heading_error = WrapAngle(x[k + 1].z() - f.heading_rad);
    H.noalias() += q_head * G.row(2).transpose() * G.row(2);
    g.noalias() += q_head * heading_error * G.row(2).transpose();
  }

  // Costs on the commands: speed to the schedule, omega to v x curvature, and their rates.
  Eigen::VectorXd reference(nu);
  for (int k = 0; k < n; ++k) {
    const double v_ref = profile.At(foot[k].s_m);
    reference(2 * k) = v_ref;
    reference(2 * k + 1) = v_ref * foot[k].curvature_per_m;
  }
  const Eigen::VectorXd u = commands_.transpose().reshaped();
  const Eigen::Vector2d u_last(last_.linear_mps, last_.angular_radps);
  const double rate_weight[2] = {config_.accel_weight, config_.angular_accel_weight};
  const double track_weight[2] = {config_.speed_weight, config_.yaw_rate_weight};
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < 2; ++j) {
      const int i = 2 * k + j;
      H(i, i) += track_weight[j] * dt_[k];
      g(i) += track_weight[j] * dt_[k] * (u(i) - reference(i));
      // Rate: ((u_k - u_{k-1}) / dt)^2 dt.
      const double r = rate_weight[j] / dt_[k];
      const double change = u(i) - (k == 0 ? u_last(j) : u(i - 2));
      H(i, i) += r;
      g(i) += r * change;
      if (k > 0) {
        H(i - 2, i - 2) += r;
        H(i, i - 2) -= r;
        H(i - 2, i) -= r;
        g(i - 2) -= r * change;
      }
    }
  }

  // Constraints on the step du: limits on u + du, and on the changes of u + du.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * nu, nu);
  Eigen::VectorXd lower(2 * nu), upper(2 * nu);
  const double max_rate[2] = {config_.max_linear_accel_mps2, config_.max_angular_accel_radps2};
  const double u_min[2] = {config_.min_speed_mps, -config_.max_angular_radps};
  const double u_max[2] = {config_.speed.max_speed_mps, config_.max_angular_radps};
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < 2; ++j) {
      const int i = 2 * k + j;
      A(i, i) = 1.0;
      lower(i) = u_min[j] - u(i);
      upper(i) = u_max[j] - u(i);
      const int r = nu + i;
      A(r, i) = 1.0;
      if (k > 0) A(r, i - 2) = -1.0;
      const double change = u(i) - (k == 0 ? u_last(j) : u(i - 2));
      lower(r) = -max_rate[j] * dt_[k] - change;
      upper(r) = max_rate[j] * dt_[k] - change;
    }
  }

  // Solve and take the step.
  const DenseQpSolver::Result result = solver_.Solve(H, g, A, lower, upper, multipliers_);
  multipliers_ = result.y;
  plan_.qp_iterations += result.iterations;
  plan_.converged = plan_.converged && result.converged;
  const Eigen::VectorXd next = u + result.z;
  for (int k = 0; k < n; ++k) {
    commands_(k, 0) = next(2 * k);
    commands_(k, 1) = next(2 * k + 1);
  }
}

}  // namespace vtrb::controller
