// Time per control period of the trackers (Google Benchmark): one Update on a local path of the
// curvy test path, warm (the previous plan shifted, as in closed loop) and cold (after Reset),
// on the path and 1 m / 30 deg off it, with every QP running to its iteration limit (the bound on
// a call), and over a whole closed-loop run (mean and worst call in thread CPU time, which a busy
// machine's preemption does not inflate).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>

#include "controller/tracker_factory.h"
#include "tests/controller/closed_loop.h"

namespace vtrb::controller {
namespace {

/// The local path seen from a pose offset from the curvy path's first corner.
LocalPath CornerPath(double lateral_m, double heading_rad) {
  static const TaughtPath path(testing::CurvyPath(), {});
  LocalPathBuilder builder(path, {});
  const PathPoint at = path.At(2.5);
  return builder.Build(PlanarPose(at.x_m - std::sin(at.heading_rad) * lateral_m,
                                  at.y_m + std::cos(at.heading_rad) * lateral_m,
                                  at.heading_rad + heading_rad));
}

void Update(benchmark::State& state, const char* type, bool warm, double lateral_m,
            double heading_rad, bool every_iteration = false) {
  const LocalPath path = CornerPath(lateral_m, heading_rad);
  TrackerConfig config;
  if (every_iteration) config.mpc.qp.tolerance = 1e-300;  // never converges: the iteration limit
  auto tracker = MakeTracker(type, config);
  for (int i = 0; i < 20; ++i) tracker->Update(path);  // up to speed, a plan in place
  for (auto _ : state) {
    if (!warm) tracker->Reset();
    benchmark::DoNotOptimize(tracker->Update(path));
  }
}
BENCHMARK_CAPTURE(Update, mpc_warm_on_path, "mpc", true, 0.0, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Update, mpc_cold_on_path, "mpc", false, 0.0, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Update, mpc_warm_1m_30deg, "mpc", true, 1.0, 0.52)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Update, mpc_cold_1m_30deg, "mpc", false, 1.0, 0.52)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Update, mpc_iteration_limit, "mpc", false, 1.0, 0.52, true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Update, geometric_on_path, "geometric", true, 0.0, 0.0)
    ->Unit(benchmark::kMicrosecond);

/// CPU time of this thread, microseconds.
double ThreadCpuUs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e6 * t.tv_sec + 1e-3 * t.tv_nsec;
}

/// Every Update of a closed-loop run of the curvy path from 1 m / 30 deg off, with actuator lag:
/// counters give the mean and the worst call (thread CPU microseconds).
void ClosedLoopCalls(benchmark::State& state) {
  double worst_us = 0.0, total_us = 0.0;
  long calls = 0;
  for (auto _ : state) {
    /// Wraps the MPC to time each call.
    class Timed final : public PathTracker {
     public:
      explicit Timed(double* worst, double* total, long* calls)
          : inner_(MpcTracker::Config{}), worst_(worst), total_(total), calls_(calls) {}
      robot::TwistCommand Update(const LocalPath& path) override {
        const double start = ThreadCpuUs();
        const robot::TwistCommand u = inner_.Update(path);
        const double us = ThreadCpuUs() - start;
        *worst_ = std::max(*worst_, us);
        *total_ += us;
        ++*calls_;
        return u;
      }
      void Reset() override { inner_.Reset(); }
      double rate_hz() const override { return inner_.rate_hz(); }

     private:
      MpcTracker inner_;
      double *worst_, *total_;
      long* calls_;
    } tracker(&worst_us, &total_us, &calls);
    benchmark::DoNotOptimize(
        testing::RunClosedLoop(tracker, testing::CurvyPath(), 1.0, 0.52, {.lag_s = 0.1}));
  }
  state.counters["mean_call_us"] = total_us / std::max(calls, 1L);
  state.counters["worst_call_us"] = worst_us;
  state.counters["calls"] = static_cast<double>(calls);
}
BENCHMARK(ClosedLoopCalls)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace vtrb::controller

BENCHMARK_MAIN();
