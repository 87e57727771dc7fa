#include "scenarios/dataset.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <random>
#include <stdexcept>

#include "config/yaml_archive.h"
#include "config/yaml_reader.h"
#include "localization/learned/dataset.h"
#include "localization/stereo/stereo_matcher.h"
#include "robot/util/atomic_file.h"
#include "robot/util/check.h"
#include "robot/util/input_error.h"
#include "scenarios/capture.h"
#include "scenarios/image_io.h"
#include "scenarios/render_job.h"
#include "scenarios/yaml_fields.h"
#include "scenes/world.h"
#include "sim/stereo_camera.h"
#include "sim/world.h"

namespace vtrb::scenarios {
namespace {

using Clock = std::chrono::steady_clock;
namespace learned = localization::learned;

/// One frame in memory: where it is and its ground truth.
struct Frame {
  int run = 0;
  int vertex = 0;
  double route_m = 0.0;  ///< along the world's whole route
  std::string datetime;  ///< local time of the frame, "YYYY-MM-DDTHH:MM:SS"
  Pose3 T_world_vehicle;
};

/// One run: a world at a condition.
struct Run {
  int world = 0;
  int condition = 0;
  int first_frame = 0;
  int frames = 0;
  nlohmann::json info;
};

/// A smooth seeded signal in [-amplitude, amplitude]: two sines of random phase and wavelength
/// (metres) in [short_m, 2 short_m] and [long_m, 2 long_m], weighted 0.4 and 0.6.
class SmoothSignal {
 public:
  SmoothSignal(std::mt19937_64& rng, double amplitude, double short_m, double long_m)
      : amplitude_(amplitude) {
    std::uniform_real_distribution<double> phase(0.0, 2.0 * std::numbers::pi);
    std::uniform_real_distribution<double> unit(1.0, 2.0);
    wavelength_[0] = short_m * unit(rng);
    wavelength_[1] = long_m * unit(rng);
    phase_[0] = phase(rng);
    phase_[1] = phase(rng);
  }
  double At(double s_m) const {
    return amplitude_ * (0.4 * std::sin(2.0 * std::numbers::pi * s_m / wavelength_[0] + phase_[0]) +
                         0.6 * std::sin(2.0 * std::numbers::pi * s_m / wavelength_[1] + phase_[1]));
  }

 private:
  double amplitude_;
  double wavelength_[2];
  double phase_[2];
};

/// A generator for one stream of one run, seeded from the dataset seed, the run and the stream.
std::mt19937_64 StreamRng(std::uint64_t seed, int run, int stream) {
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                         static_cast<std::uint32_t>(run), static_cast<std::uint32_t>(stream)};
  return std::mt19937_64(sequence);
}

/// "YYYY-MM-DDTHH:MM" or, with seconds, "YYYY-MM-DDTHH:MM:SS".
std::string FormatDateTime(const sim::LocalDateTime& t, bool seconds) {
  char text[32];
  if (seconds) {
    std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d", t.year, t.month, t.day,
                  t.hour, t.minute, static_cast<int>(std::floor(t.second)));
  } else {
    std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d", t.year, t.month, t.day, t.hour,
                  t.minute);
  }
  return text;
}

/// "x,y,z,qw,qx,qy,qz" of a pose, fixed precision, quaternion with qw >= 0.
std::string PoseFields(const Pose3& T) {
  Eigen::Quaterniond q(T.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d& p = T.translation();
  char text[160];
  std::snprintf(text, sizeof text, "%.6f,%.6f,%.6f,%.9f,%.9f,%.9f,%.9f", p.x(), p.y(), p.z(), q.w(),
                q.x(), q.y(), q.z());
  return text;
}

/// The split of a position along a run's route part: 0 train, 1 validation, -1 in the guard band
/// at a border between train and validation blocks.
int SplitAt(const DatasetConfig& d, double s_m) {
  const auto block_of = [&](double s) {
    return static_cast<long>(std::floor(s / d.validation_block_m));
  };
  const auto split_of = [&](long block) {
    return block % d.validation_every == d.validation_every - 1 ? 1 : 0;
  };
  const long block = block_of(s_m);
  const int split = split_of(block);
  const double into = s_m - block * d.validation_block_m;
  if (block > 0 && split_of(block - 1) != split && into < d.validation_guard_m) return -1;
  if (split_of(block + 1) != split && d.validation_block_m - into < d.validation_guard_m) {
    return -1;
  }
  return split;
}

/// Samples `count` pairs of `split` (0 train, 1 validation): a source frame of the split, a
/// target in another run of the same world within max_vertex_offset vertices, in the same split.
std::vector<std::pair<int, int>> SamplePairs(const DatasetConfig& d,
                                             const std::vector<Frame>& frames,
                                             const std::vector<Run>& runs,
                                             const std::vector<int>& frame_split, int split,
                                             int count, std::mt19937_64& rng) {
  std::vector<std::pair<int, int>> pairs;
  if (count == 0) return pairs;
  std::vector<int> sources;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (frame_split[f] == split) sources.push_back(static_cast<int>(f));
  }
  const std::string which = split == 0 ? "train" : "validation";
  if (sources.empty()) {
    throw InputError(d.name + ": no " + which +
                     " frames (the routes are too short for validation.block_m and "
                     "validation.every, or the guard band covers them)");
  }
  std::vector<std::vector<int>> other_runs(runs.size());
  for (std::size_t a = 0; a < runs.size(); ++a) {
    for (std::size_t b = 0; b < runs.size(); ++b) {
      if (a != b && runs[a].world == runs[b].world) other_runs[a].push_back(static_cast<int>(b));
    }
  }
  std::uniform_int_distribution<std::size_t> pick_source(0, sources.size() - 1);
  std::uniform_int_distribution<int> pick_offset(-d.max_vertex_offset, d.max_vertex_offset);
  const long max_attempts = 1000L * count + 100000L;
  for (long attempt = 0; attempt < max_attempts && static_cast<int>(pairs.size()) < count;
       ++attempt) {
    const int source = sources[pick_source(rng)];
    const Frame& s = frames[source];
    const std::vector<int>& candidates = other_runs[s.run];
    VTRB_CHECK(!candidates.empty());
    std::uniform_int_distribution<std::size_t> pick_run(0, candidates.size() - 1);
    const Run& run = runs[candidates[pick_run(rng)]];
    const int vertex = s.vertex + pick_offset(rng);
    if (vertex < 0 || vertex >= run.frames) continue;
    const int target = run.first_frame + vertex;
    if (frame_split[target] != split) continue;
    pairs.emplace_back(source, target);
  }
  if (static_cast<int>(pairs.size()) < count) {
    throw InputError(d.name + ": could not sample " + std::to_string(count) + " " + which +
                     " pairs");
  }
  return pairs;
}

/// The pairs file: header, then source,target,T_target_source.
std::string PairsCsv(const std::vector<std::pair<int, int>>& pairs,
                     const std::vector<Frame>& frames) {
  std::string csv = "source,target,x,y,z,qw,qx,qy,qz\n";
  for (const auto& [source, target] : pairs) {
    const Pose3 T_target_source =
        frames[target].T_world_vehicle.inverse() * frames[source].T_world_vehicle;
    csv += std::to_string(source) + "," + std::to_string(target) + "," +
           PoseFields(T_target_source) + "\n";
  }
  return csv;
}

std::uintmax_t DirectoryBytes(const std::filesystem::path& dir) {
  std::uintmax_t bytes = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) bytes += entry.file_size();
  }
  return bytes;
}

}  // namespace

cv::Mat DisparityOfDepth(const robot::DepthImage& depth, const robot::StereoRig& rig) {
  cv::Mat disparity(depth.height, depth.width, CV_32F);
  const double focal_baseline = rig.fu() * rig.baseline();
  const localization::StereoMatcher::Config range;  // the depths SGBM's points may have
  for (int v = 0; v < depth.height; ++v) {
    float* row = disparity.ptr<float>(v);
    for (int u = 0; u < depth.width; ++u) {
      const double z = depth.metres[static_cast<std::size_t>(v) * depth.width + u];
      const bool seen = std::isfinite(z) && z >= range.min_depth_m && z <= range.max_depth_m;
      row[u] = seen ? static_cast<float>(focal_baseline / z) : 0.0f;
    }
  }
  return disparity;
}

namespace {

/// The worlds and the parts of their routes; only training worlds unless allowed.
void ReadWorlds(yaml::MapReader& root, DatasetConfig& d) {
  std::vector<yaml::MapReader> worlds = root.ChildList("worlds");
  root.Check(!worlds.empty(), "worlds", "a non-empty list of {world, route}");
  for (yaml::MapReader& w : worlds) {
    DatasetWorld world;
    w.Required("world", world.world);
    std::filesystem::path world_file;
    try {
      world_file = scenes::ResolveWorldFile(world.world);
    } catch (const InputError&) {
      w.Check(false, "world",
              "a shipped training world (train_meadow, train_yard) or a world YAML file");
    }
    // Only worlds whose own file marks them for training; every other is held out for tests.
    const bool training = scenes::LoadWorldDescription(world_file).training;
    w.Check(d.allow_test_worlds || training, "world",
            "a world whose file sets 'training: true' (a test world only with allow_test_worlds: "
            "true)");
    config::ReadChild(w, "route", world.route);
    w.Finish();
    d.worlds.push_back(world);
  }
}

/// The conditions each world is driven in: at least two.
void ReadConditions(yaml::MapReader& root, DatasetConfig& d) {
  std::vector<yaml::MapReader> conditions = root.ChildList("conditions");
  root.Check(!conditions.empty(), "conditions",
             "a non-empty list of {datetime, headlights, fog_density_per_m}");
  for (yaml::MapReader& c : conditions) {
    DatasetCondition condition;
    c.Required("datetime", condition.datetime);
    CheckLocalDateTime(c, "datetime", condition.datetime);
    c.Optional("headlights", condition.headlights);
    c.Check(condition.headlights == "auto" || condition.headlights == "on" ||
                condition.headlights == "off",
            "headlights", "auto, on or off");
    double fog = -1.0;
    if (c.Optional("fog_density_per_m", fog)) {
      c.Check(fog >= 0 && fog <= 1, "fog_density_per_m", "in [0, 1] per metre");
      condition.fog_density_per_m = fog;
    }
    c.Finish();
    d.conditions.push_back(condition);
  }
  root.Check(d.conditions.size() >= 2, "conditions",
             "at least two conditions (pairs join different runs of a world)");
}

/// Sampling along the route, and how the frames are made.
void ReadSampling(yaml::MapReader& root, DatasetConfig& d) {
  root.Optional("vertex_spacing_m", d.vertex_spacing_m);
  root.Check(d.vertex_spacing_m >= 0.1 && d.vertex_spacing_m <= 10, "vertex_spacing_m",
             "in [0.1, 10] m");
  root.Optional("speed_mps", d.speed_mps);
  root.Check(d.speed_mps > 0.05 && d.speed_mps <= 5, "speed_mps", "in (0.05, 5] m/s");
  root.Optional("max_lateral_offset_m", d.max_lateral_offset_m);
  root.Check(d.max_lateral_offset_m >= 0 && d.max_lateral_offset_m <= 1.5, "max_lateral_offset_m",
             "in [0, 1.5] m");
  root.Optional("max_heading_jitter_deg", d.max_heading_jitter_deg);
  root.Check(d.max_heading_jitter_deg >= 0 && d.max_heading_jitter_deg <= 20,
             "max_heading_jitter_deg", "in [0, 20] degrees");
  root.Optional("settle_s", d.settle_s);
  root.Check(d.settle_s >= 0.05 && d.settle_s <= 5, "settle_s", "in [0.05, 5] s");
  root.Optional("camera_effects", d.camera_effects);
  ReadRenderer(root, "renderer", d.renderer);
}

/// The pairs and the validation split.
void ReadPairs(yaml::MapReader& root, DatasetConfig& d) {
  yaml::MapReader pairs = root.Child("pairs");
  pairs.Optional("train", d.train_pairs);
  pairs.Check(d.train_pairs >= 0 && d.train_pairs <= 10'000'000, "train", "in [0, 10000000]");
  pairs.Optional("validation", d.validation_pairs);
  pairs.Check(d.validation_pairs >= 0 && d.validation_pairs <= 10'000'000, "validation",
              "in [0, 10000000]");
  pairs.Optional("max_vertex_offset", d.max_vertex_offset);
  pairs.Check(d.max_vertex_offset >= 0 && d.max_vertex_offset <= 100, "max_vertex_offset",
              "in [0, 100] vertices");
  pairs.Finish();
  yaml::MapReader validation = root.Child("validation");
  validation.Optional("block_m", d.validation_block_m);
  validation.Check(d.validation_block_m >= 1 && d.validation_block_m <= 1000, "block_m",
                   "in [1, 1000] m");
  validation.Optional("every", d.validation_every);
  validation.Check(d.validation_every >= 2 && d.validation_every <= 100, "every",
                   "in [2, 100] blocks");
  validation.Optional("guard_m", d.validation_guard_m);
  validation.Check(d.validation_guard_m >= 0 && 2 * d.validation_guard_m < d.validation_block_m,
                   "guard_m", ">= 0 m and less than half of block_m");
  validation.Finish();
}

}  // namespace

DatasetConfig LoadDatasetConfig(const std::filesystem::path& file) {
  DatasetConfig d;
  yaml::MapReader root(yaml::LoadFile(file), file.string(), "");
  d.yaml_text = ReadFileBytes(file);
  root.Required("name", d.name);
  config::ReadChild(root, "place", d.place);
  root.Optional("allow_test_worlds", d.allow_test_worlds);

  ReadWorlds(root, d);
  ReadConditions(root, d);
  ReadSampling(root, d);
  ReadPairs(root, d);
  root.Optional("seed", d.seed);
  root.Finish();
  return d;
}

DatasetResult GenerateDataset(const DatasetConfig& d, const std::filesystem::path& out,
                              const std::function<void(double, const std::string&)>& progress) {
  const auto started = Clock::now();
  // The old completion marker goes first: from here on DIR is incomplete until the end.
  std::filesystem::create_directories(out / "frames");
  RemoveStrayTemporaries(out);  // of a run killed part-way
  std::filesystem::remove(out / "dataset.json");
  const std::filesystem::path work = out / "worlds.tmp";

  // The worlds and their route parts, generated up front (bad routes fail before any frame).
  std::vector<scenes::GeneratedWorld> generated;
  std::vector<scenes::Route> routes;
  std::vector<int> vertices;
  for (std::size_t w = 0; w < d.worlds.size(); ++w) {
    const DatasetWorld& world = d.worlds[w];
    generated.push_back(LoadAndGenerateWorld(world.world, work / std::to_string(w)));
    try {
      routes.push_back(RoutePart(generated.back().route, world.route));
    } catch (const InputError& e) {
      throw InputError(d.name + ": worlds[" + std::to_string(w) + "]: " + e.what());
    }
    vertices.push_back(static_cast<int>(std::floor(routes.back().Length() / d.vertex_spacing_m)) +
                       1);
  }
  long total_frames = 0;
  for (int v : vertices) total_frames += v * static_cast<long>(d.conditions.size());

  // Runs: every world at every condition, in that order; frames numbered in generation order.
  std::vector<Frame> frames;
  std::vector<Run> runs;
  std::vector<int> frame_split;
  std::string frames_csv = "frame,run,world,datetime,vertex,route_m,x,y,z,qw,qx,qy,qz\n";
  double frame_ms = 0.0;
  std::optional<robot::StereoRig> rig;
  for (std::size_t w = 0; w < d.worlds.size(); ++w) {
    sim::World world(generated[w], {});
    rig = world.rig();
    sim::StereoCamera camera(world,
                             {.renderer = d.renderer, .depth = true, .effects = d.camera_effects});
    const scenes::Route& route = routes[w];
    const std::int64_t vertex_ns = std::llround(d.vertex_spacing_m / d.speed_mps * 1e9);
    for (std::size_t c = 0; c < d.conditions.size(); ++c) {
      const DatasetCondition& condition = d.conditions[c];
      const int run_id = static_cast<int>(runs.size());
      const sim::SceneLighting lighting =
          MakeSceneLighting(d.place, condition.headlights, condition.fog_density_per_m,
                            "conditions[" + std::to_string(c) + "].headlights");
      camera.Restart(d.seed * 1000 + static_cast<std::uint64_t>(run_id));
      std::mt19937_64 path_rng = StreamRng(d.seed, run_id, 1);
      const SmoothSignal lateral(path_rng, d.max_lateral_offset_m, 8.0, 25.0);
      const SmoothSignal jitter(path_rng, d.max_heading_jitter_deg * std::numbers::pi / 180.0, 4.0,
                                12.0);
      const sim::LocalDateTime start = sim::ParseLocalDateTime(condition.datetime);
      const sim::Lighting first_light = lighting.At(start, 0);
      Run run{.world = static_cast<int>(w),
              .condition = static_cast<int>(c),
              .first_frame = static_cast<int>(frames.size()),
              .frames = vertices[w]};
      run.info = {{"run", run_id},
                  {"world", generated[w].name},
                  {"datetime", FormatDateTime(start, false)},
                  {"fog_density_per_m", first_light.fog_density_per_m},
                  {"headlights", first_light.headlights_on},
                  {"sun_elevation_deg", lighting.SunAt(start).elevation_deg},
                  {"frames", run.frames},
                  {"first_frame", run.first_frame}};
      const std::string status = generated[w].name + " at " + condition.datetime;

      for (int vertex = 0; vertex < vertices[w]; ++vertex) {
        const auto frame_started = Clock::now();
        // Place the vehicle beside the vertex, offset and turned a little, and let it settle.
        const double s = vertex * d.vertex_spacing_m;
        const double heading = route.HeadingAt(s);
        const Eigen::Vector2d left(-std::sin(heading), std::cos(heading));
        const Eigen::Vector2d p = route.PointAt(s) + lateral.At(s) * left;
        world.PlaceVehicle(p.x(), p.y(), heading + jitter.At(s), d.settle_s);

        // Render at the run's clock, camera effects; write the left image and the disparity of
        // the left eye's ground-truth depth.
        const std::int64_t t_ns = vertex * vertex_ns;
        const robot::StereoFrame image = Capture(world, camera, lighting, start, t_ns);
        const int id = static_cast<int>(frames.size());
        WritePng(learned::LeftImagePath(out, id), image.left);
        learned::WriteDisparityPng(learned::DisparityImagePath(out, id),
                                   DisparityOfDepth(*image.left_depth, world.rig()));

        // Its ground truth.
        Frame frame{.run = run_id,
                    .vertex = vertex,
                    .route_m = d.worlds[w].route.from_m + s,
                    .datetime = FormatDateTime(sim::AddSeconds(start, t_ns * 1e-9), true),
                    .T_world_vehicle = world.T_world_vehicle()};
        char fields[96];
        std::snprintf(fields, sizeof fields, "%d,%d,%s,%s,%d,%.3f,", id, run_id,
                      generated[w].name.c_str(), frame.datetime.c_str(), vertex, frame.route_m);
        frames_csv += fields + PoseFields(frame.T_world_vehicle) + "\n";
        frames.push_back(std::move(frame));
        frame_split.push_back(SplitAt(d, s));
        frame_ms += std::chrono::duration<double, std::milli>(Clock::now() - frame_started).count();
        if (progress) progress(static_cast<double>(frames.size()) / (total_frames + 1), status);
      }
      runs.push_back(std::move(run));
    }
  }

  // Pairs, each split from its own seeded stream.
  std::mt19937_64 train_rng = StreamRng(d.seed, -1, 2);
  std::mt19937_64 validation_rng = StreamRng(d.seed, -1, 3);
  const auto train = SamplePairs(d, frames, runs, frame_split, 0, d.train_pairs, train_rng);
  const auto validation =
      SamplePairs(d, frames, runs, frame_split, 1, d.validation_pairs, validation_rng);

  // Frames of an earlier, larger dataset in the same folder are not part of this one.
  for (const auto& entry : std::filesystem::directory_iterator(out / "frames")) {
    const std::string name = entry.path().filename().string();
    const int id = std::atoi(name.c_str());
    if (name.size() < 7 || id >= static_cast<int>(frames.size())) {
      std::filesystem::remove(entry.path());
    }
  }
  std::filesystem::remove_all(work);

  // The tables, then dataset.json last.
  WriteFileAtomically(out / "frames.csv", frames_csv);
  WriteFileAtomically(out / "pairs_train.csv", PairsCsv(train, frames));
  WriteFileAtomically(out / "pairs_validation.csv", PairsCsv(validation, frames));
  nlohmann::json T_vehicle_left = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) T_vehicle_left.push_back(rig->T_vehicle_left().matrix()(r, c));
  }
  nlohmann::json run_list = nlohmann::json::array();
  for (const Run& run : runs) run_list.push_back(run.info);
  const nlohmann::json manifest = {{"format", learned::kDatasetFormat},
                                   {"version", learned::kDatasetVersion},
                                   {"name", d.name},
                                   {"width", rig->width()},
                                   {"height", rig->height()},
                                   {"rig",
                                    {{"fu", rig->fu()},
                                     {"fv", rig->fv()},
                                     {"cu", rig->cu()},
                                     {"cv", rig->cv()},
                                     {"baseline_m", rig->baseline()},
                                     {"T_vehicle_left", T_vehicle_left}}},
                                   {"disparity_scale", learned::kDisparityScale},
                                   {"vertex_spacing_m", d.vertex_spacing_m},
                                   {"max_vertex_offset", d.max_vertex_offset},
                                   {"frames", frames.size()},
                                   {"train_pairs", train.size()},
                                   {"validation_pairs", validation.size()},
                                   {"runs", run_list},
                                   {"config", d.yaml_text}};
  WriteFileAtomically(out / "dataset.json", manifest.dump(2) + "\n");
  if (progress) progress(1.0, "done");

  DatasetResult result;
  result.frames = static_cast<int>(frames.size());
  result.train_pairs = static_cast<int>(train.size());
  result.validation_pairs = static_cast<int>(validation.size());
  result.wall_s = std::chrono::duration<double>(Clock::now() - started).count();
  result.mean_frame_ms = frames.empty() ? 0.0 : frame_ms / frames.size();
  result.bytes = DirectoryBytes(out);
  return result;
}

}  // namespace vtrb::scenarios
