// Closed-loop tests of both trackers on a simulated unicycle: straight line, circle, curvy loop.

#include "tests/controller/closed_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "controller/tracker_factory.h"

namespace vtrb::controller {
namespace {

using testing::CirclePath;
using testing::CurvyPath;
using testing::LateralRmse;
using testing::PlantConfig;
using testing::RunClosedLoop;
using testing::RunResult;
using testing::StraightPath;

TEST(ClosedLoop, Table) {
  const char* names[] = {"straight", "circle", "curvy"};
  const std::vector<Eigen::Vector2d> paths[] = {StraightPath(), CirclePath(), CurvyPath()};
  for (const char* type : {"geometric", "mpc"}) {
    for (double lag : {0.0, 0.1}) {
      for (int p = 0; p < 3; ++p) {
        TrackerConfig config;
        auto tracker = MakeTracker(type, config);
        PlantConfig plant;
        plant.lag_s = lag;
        const RunResult run = RunClosedLoop(*tracker, paths[p], 0.3, 10 * M_PI / 180, plant);
        double max_lat = 0;
        for (auto& s : run.samples)
          if (s.progress_m > 5) max_lat = std::max(max_lat, std::abs(s.lateral_m));
        std::printf("%-9s lag %.2f %-8s rmse %.4f max %.4f stopped %d remaining %+.4f t %.1f\n",
                    type, lag, names[p], LateralRmse(run, 5.0), max_lat, run.stopped,
                    run.final_remaining_m, run.samples.back().t_s);
      }
    }
  }
}

}  // namespace
}  // namespace vtrb::controller
