#include "scenarios/compare.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "config/yaml_archive.h"
#include "config/yaml_reader.h"
#include "localization/features/extractor_factory.h"
#include "localization/map/pose_graph.h"
#include "localization/matching/descriptor_matcher.h"
#include "localization/navigator/localizer.h"
#include "localization/stereo/stereo_features.h"
#include "localization/stereo/stereo_front_end.h"
#include "robot/util/atomic_file.h"
#include "robot/util/check.h"
#include "robot/util/input_error.h"
#include "robot/util/statistics.h"
#include "scenarios/pose_error.h"
#include "scenarios/render_job.h"
#include "scenarios/teach_driver.h"
#include "scenarios/version.h"
#include "scenarios/yaml_fields.h"
#include "sim/scene_lighting.h"
#include "sim/stereo_camera.h"

namespace vtrb::scenarios {
namespace {

/// A keyframe of one drive: its ground-truth pose and its stereo features per feature type.
struct Keyframe {
  Pose3 T_world_vehicle;
  std::map<std::string, localization::StereoFeatures> features;
};

}  // namespace

void Comparison::Validate() const {
  ValidateNested(place, "place");
  for (const auto& [key, times] : {std::pair{"teach", &teach}, std::pair{"repeat", &repeat}}) {
    CheckField(!times->empty(), key, "a non-empty list of \"HH:MM\"");
    for (const std::string& t : *times) {
      CheckField(t.size() == 5, key, "a list of local times \"HH:MM\"");
      CheckLocalDateTimeField(date + " " + t, key);
    }
  }
  CheckField(!features.empty() && std::ranges::all_of(features, localization::IsFeatureKind),
             "features", std::string("a non-empty list of ") + localization::kFeatureKinds);
  ValidateNested(route, "route");
  CheckField(keyframe_spacing_m >= 0.1 && keyframe_spacing_m <= 10, "keyframe_spacing_m",
             "in [0.1, 10] m");
  CheckField(speed_mps > 0.05 && speed_mps <= 3, "speed_mps", "in (0.05, 3] m/s");
  localizer.Validate();
  learned.Validate();
  CheckField(localization::IsFeatureBudget(max_features), "max_features", "1 to 10000");
}

Comparison LoadComparison(const std::filesystem::path& file) {
  yaml::MapReader root(yaml::LoadFile(file), file.string(), "");
  Comparison c;
  root.Required("name", c.name);
  root.Required("world", c.world);
  root.Required("teach", c.teach);
  root.Required("repeat", c.repeat);
  config::Read(root, c);
  ReadFeatureModel(root, c.features, c.model);
  return c;
}

nlohmann::json RunComparison(const Comparison& c, const std::filesystem::path& out,
                             const std::function<void(double, const std::string&)>& progress) {
  // The world, the part of its route, the simulator, the renderer and the front ends.
  std::filesystem::create_directories(out);
  const scenes::GeneratedWorld generated = LoadAndGenerateWorld(c.world, out / "world");
  const scenes::Route route = RoutePart(generated.route, c.route);
  sim::World world(generated, {});
  sim::StereoCamera camera(world, {.renderer = c.renderer});
  const robot::StereoRig& rig = world.rig();
  // The front end runs the first kind's extractor; the others run on its disparity and mask.
  const auto extractor_config = [&](const std::string& kind) {
    return localization::FeatureExtractorConfig{
        .kind = kind, .max_features = c.max_features, .model = c.model, .learned = c.learned};
  };
  localization::StereoFrontEnd front_end(rig, {.vo = extractor_config(c.features.front()),
                                               .keypoints_with_depth = c.keypoints_with_depth});
  std::map<std::string, std::unique_ptr<localization::FeatureExtractor>> others;
  for (const std::string& f : c.features) {
    if (f != c.features.front())
      others[f] = localization::MakeFeatureExtractor(extractor_config(f));
  }
  sim::SceneLighting::Config lighting_config;
  lighting_config.where = c.place;
  const sim::SceneLighting lighting(lighting_config);

  // One drive on ground truth at a condition: keyframes every keyframe_spacing_m, each passed to
  // `use` as it is made, then kept without its per-pixel lookups (megabytes a frame).
  const std::size_t drives = c.teach.size() + c.repeat.size();
  std::size_t drive_index = 0;
  auto drive = [&](const std::string& time, const std::function<void(const Keyframe&)>& use) {
    const sim::LocalDateTime start = sim::ParseLocalDateTime(c.date + " " + time);
    camera.Restart(c.seed + 1000 + drive_index);
    const Eigen::Vector2d p0 = route.PointAt(0.0);
    world.PlaceVehicle(p0.x(), p0.y(), route.HeadingAt(0.0));
    TeachDriver driver(route, {.speed_mps = c.speed_mps, .seed = c.seed + drive_index});
    std::vector<Keyframe> keyframes;
    Eigen::Vector2d last(1e18, 1e18);
    const double limit_s = 3.0 * route.Length() / c.speed_mps + 30.0;
    while (!driver.finished() && world.t_ns() * 1e-9 < limit_s) {
      const Pose3 T = world.T_world_vehicle();
      if ((T.translation().head<2>() - last).norm() >= c.keyframe_spacing_m) {
        // A keyframe: render, camera effects (exposure settles over the frames it sees), features.
        const sim::Lighting light = lighting.At(start, world.t_ns());
        const robot::StereoFrame frame = camera.Capture(world, light);
        Keyframe keyframe{.T_world_vehicle = T};
        keyframe.features[c.features.front()] = front_end.Process(frame);
        for (const auto& [name, extractor] : others) {
          keyframe.features[name] = front_end.FeaturesOf(*extractor, frame);
        }
        if (use) use(keyframe);
        for (auto& [name, features] : keyframe.features) features.DropDenseLookups();
        keyframes.push_back(std::move(keyframe));
        last = T.translation().head<2>();
      }
      world.SetTwist(driver.Update(T, 0.1));
      world.StepFor(100'000'000);
      if (progress) {
        progress((drive_index + driver.progress_m() / route.Length()) / drives, "drive at " + time);
      }
    }
    ++drive_index;
    return keyframes;
  };

  // Teach drives become maps, one per condition and feature type.
  std::vector<std::map<std::string, localization::PoseGraph>> maps(c.teach.size());
  std::vector<Pose3> T_world_map(c.teach.size());
  std::vector<std::vector<Pose3>> T_world_vertex(c.teach.size());  // ground truth of the maps
  for (std::size_t t = 0; t < c.teach.size(); ++t) {
    const std::vector<Keyframe> keyframes = drive(c.teach[t], nullptr);
    VTRB_CHECK(keyframes.size() >= 2);
    T_world_map[t] = keyframes.front().T_world_vehicle;
    for (const Keyframe& keyframe : keyframes)
      T_world_vertex[t].push_back(keyframe.T_world_vehicle);
    for (const std::string& f : c.features) {
      for (std::size_t k = 0; k < keyframes.size(); ++k) {
        const Pose3 T_previous_new =
            k == 0 ? Pose3::Identity()
                   : keyframes[k - 1].T_world_vehicle.inverse() * keyframes[k].T_world_vehicle;
        maps[t][f].AddKeyframe(localization::PoseGraph::kTeachRun, static_cast<std::int64_t>(k),
                               keyframes[k].features.at(f), T_previous_new);
      }
    }
  }

  // Repeat drives: every keyframe localized against every teach map, unguided.
  std::map<std::string, std::vector<std::vector<std::vector<int>>>> inliers;  // [f][t][r]
  // Descriptor matches of a keyframe (the pooled window's, or the chosen vertex's), [f][t][r], and
  // its live keypoints with a depth, [f][r].
  std::map<std::string, std::vector<std::vector<std::vector<int>>>> matches;
  std::map<std::string, std::vector<std::vector<int>>> live_features;
  std::map<std::string, std::vector<std::vector<int>>> wrong;  // localized, pose off; [f][t][r]
  // Planar position errors of the localized keyframes, metres; [f][t][r][keyframe].
  std::map<std::string, std::vector<std::vector<std::vector<double>>>> errors;
  // Distance of each repeat keyframe to its nearest taught vertex: the error of a localizer that
  // returned "no motion from the nearest vertex". [t][r][keyframe].
  std::vector<std::vector<std::vector<double>>> offsets(
      c.teach.size(), std::vector<std::vector<double>>(c.repeat.size()));
  for (const std::string& f : c.features) {
    inliers[f].assign(c.teach.size(), std::vector<std::vector<int>>(c.repeat.size()));
    matches[f].assign(c.teach.size(), std::vector<std::vector<int>>(c.repeat.size()));
    live_features[f].assign(c.repeat.size(), {});
    wrong[f].assign(c.teach.size(), std::vector<int>(c.repeat.size(), 0));
    errors[f].assign(c.teach.size(), std::vector<std::vector<double>>(c.repeat.size()));
  }
  // One localizer per teach map and feature type.
  std::vector<std::map<std::string, std::unique_ptr<localization::Localizer>>> localizers(
      c.teach.size());
  for (std::size_t t = 0; t < c.teach.size(); ++t) {
    for (const std::string& f : c.features) {
      localizers[t][f] = std::make_unique<localization::Localizer>(
          maps[t].at(f), rig, localization::LocalizerConfigFor(c.localizer, f));
    }
  }
  // keyframes.csv: one row per repeat keyframe, teach condition and feature type.
  std::ostringstream keyframe_rows;
  keyframe_rows << "features,teach,repeat,keyframe,matches,inliers,success,error_m,error_deg\n";
  for (std::size_t r = 0; r < c.repeat.size(); ++r) {
    // Each keyframe localized as it is made, while it has its per-pixel lookups.
    auto localize = [&](const Keyframe& keyframe) {
      for (const std::string& f : c.features) {
        live_features[f][r].push_back(static_cast<int>(keyframe.features.at(f).features.size()));
      }
      for (std::size_t t = 0; t < c.teach.size(); ++t) {
        double nearest = std::numeric_limits<double>::infinity();
        for (const Pose3& T_world_vertex_k : T_world_vertex[t]) {
          nearest = std::min(
              nearest, (T_world_vertex_k.translation() - keyframe.T_world_vehicle.translation())
                           .head<2>()
                           .norm());
        }
        offsets[t][r].push_back(nearest);
        for (const std::string& f : c.features) {
          const Pose3 prior = T_world_map[t].inverse() * keyframe.T_world_vehicle;
          const localization::LocalizationResult result =
              localizers[t].at(f)->Localize(keyframe.features.at(f), prior, std::nullopt, false);
          inliers[f][t][r].push_back(result.inliers);
          matches[f][t][r].push_back(result.matches);
          keyframe_rows << f << "," << c.teach[t] << "," << c.repeat[r] << ","
                        << live_features[f][r].size() - 1 << "," << result.matches << ","
                        << result.inliers << "," << (result.success ? 1 : 0) << ",";
          if (result.success) {
            const Pose3 truth =
                T_world_vertex[t].at(result.vertex.index).inverse() * keyframe.T_world_vehicle;
            const PlanarError error = PlanarErrorOf(truth, result.T_vertex_live);
            errors[f][t][r].push_back(error.m);
            if (IsWrongPose(error)) ++wrong[f][t][r];
            keyframe_rows << error.m << "," << error.deg << "\n";
          } else {
            keyframe_rows << ",\n";
          }
        }
      }
    };
    drive(c.repeat[r], localize);
  }

  // compare.json; a keyframe localizes with the localizer's minimum of RANSAC inliers.
  const int min_inliers = localization::Localizer::Config{}.ransac.min_inliers;
  nlohmann::json features = nlohmann::json::object();
  for (const std::string& f : c.features) {
    nlohmann::json median = nlohmann::json::array();
    nlohmann::json success = nlohmann::json::array();
    nlohmann::json keyframe_counts = nlohmann::json::array();
    nlohmann::json wrong_rates = nlohmann::json::array();
    nlohmann::json median_errors = nlohmann::json::array();
    nlohmann::json median_matches = nlohmann::json::array();
    nlohmann::json median_live = nlohmann::json::array();
    for (std::size_t r = 0; r < c.repeat.size(); ++r)
      median_live.push_back(Median(live_features[f][r]));
    for (std::size_t t = 0; t < c.teach.size(); ++t) {
      nlohmann::json median_row = nlohmann::json::array();
      nlohmann::json success_row = nlohmann::json::array();
      nlohmann::json count_row = nlohmann::json::array();
      nlohmann::json wrong_row = nlohmann::json::array();
      nlohmann::json error_row = nlohmann::json::array();
      nlohmann::json matches_row = nlohmann::json::array();
      for (std::size_t r = 0; r < c.repeat.size(); ++r) {
        const std::vector<double>& cell_errors = errors[f][t][r];
        error_row.push_back(cell_errors.empty() ? nlohmann::json(nullptr)
                                                : nlohmann::json(Median(cell_errors)));
        const std::vector<int>& values = inliers[f][t][r];
        median_row.push_back(Median(values));
        const auto good = std::ranges::count_if(values, [](int n) { return n >= min_inliers; });
        success_row.push_back(values.empty() ? 0.0 : double(good) / values.size());
        wrong_row.push_back(values.empty() ? 0.0 : double(wrong[f][t][r]) / values.size());
        count_row.push_back(values.size());
        matches_row.push_back(Median(matches[f][t][r]));
      }
      median.push_back(median_row);
      success.push_back(success_row);
      keyframe_counts.push_back(count_row);
      wrong_rates.push_back(wrong_row);
      median_errors.push_back(error_row);
      median_matches.push_back(matches_row);
    }
    features[f] = {
        {"teach", c.teach},
        {"repeat", c.repeat},
        {"median_inliers", median},
        {"success_rate", success},
        {"keyframes", keyframe_counts},
        {"wrong_pose_rate", wrong_rates},
        {"median_error_m", median_errors},
        {"median_matches", median_matches},
        {"median_live_features", median_live},
        {"matcher",
         {{"ratio", c.localizer.matcher_ratio.value_or(localization::MatcherConfigFor(f).ratio)},
          {"mutual", c.localizer.matcher_mutual}}},
        {"joint_window", c.localizer.joint_window},
        {"refine_matches", c.localizer.refine_matches},
        {"rematch_radius_px", c.localizer.rematch_radius_px},
        {"model", c.model},
        {"learned_input_divisor", c.learned.input_divisor},
        {"learned_keypoint_window", c.learned.keypoint_window},
        {"learned_white_balance", c.learned.white_balance},
        {"keypoints_with_depth", c.keypoints_with_depth},
        {"renderer", sim::RendererName(c.renderer)},
        {"max_features", c.max_features}};
  }
  nlohmann::json median_offsets = nlohmann::json::array();
  for (std::size_t t = 0; t < c.teach.size(); ++t) {
    nlohmann::json row = nlohmann::json::array();
    for (std::size_t r = 0; r < c.repeat.size(); ++r) row.push_back(Median(offsets[t][r]));
    median_offsets.push_back(row);
  }
  const nlohmann::json result = {{"format_version", kCompareFormatVersion},
                                 {"vtrbench_version", kVtrbenchVersion},
                                 {"scene", generated.name},
                                 {"comparison", c.name},
                                 {"date", c.date},
                                 {"route_length_m", route.Length()},
                                 {"median_nearest_vertex_m", median_offsets},
                                 {"features", features}};
  WriteFileAtomically(out / "keyframes.csv", keyframe_rows.str());
  WriteFileAtomically(out / "compare.json", result.dump(2) + "\n");
  if (progress) progress(1.0, "done");
  return result;
}

}  // namespace vtrb::scenarios
