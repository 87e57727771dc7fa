#include "localization/learned/dataset.h"

#include <Eigen/Geometry>
#include <climits>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "robot/util/atomic_file.h"
#include "robot/util/input_error.h"

namespace vtrb::localization::learned {
namespace {

/// Reads one pair list: header "source,target,x,y,z,qw,qx,qy,qz", then one pair a line.
std::vector<DatasetPair> ReadPairs(const std::filesystem::path& path, int frames) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot be read");
  std::string line;
  std::getline(in, line);
  if (line.rfind("source,target,x,y,z,qw,qx,qy,qz", 0) != 0) {
    throw InputError(path.string() + ":1: header is not source,target,x,y,z,qw,qx,qy,qz");
  }
  std::vector<DatasetPair> pairs;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    DatasetPair pair;
    double x, y, z, qw, qx, qy, qz;
    if (!(fields >> pair.source >> pair.target >> x >> y >> z >> qw >> qx >> qy >> qz)) {
      throw InputError(path.string() + ":" + std::to_string(number) + ": not nine numbers");
    }
    if (pair.source < 0 || pair.source >= frames || pair.target < 0 || pair.target >= frames) {
      throw InputError(path.string() + ":" + std::to_string(number) + ": frame outside [0, " +
                       std::to_string(frames) + ")");
    }
    const Eigen::Quaterniond q(qw, qx, qy, qz);
    if (std::abs(q.norm() - 1.0) > 1e-3) {
      throw InputError(path.string() + ":" + std::to_string(number) + ": quaternion not unit");
    }
    pair.T_target_source.linear() = q.normalized().toRotationMatrix();
    pair.T_target_source.translation() = Eigen::Vector3d(x, y, z);
    pairs.push_back(pair);
  }
  return pairs;
}

/// The integer `key` of `object`. Checked before the conversion: a JSON float such as 1e300
/// outside int's range would make it undefined.
int IntField(const nlohmann::json& object, const char* key, const std::filesystem::path& file) {
  const nlohmann::json& value = object.at(key);
  if (!value.is_number_integer() || value.get<double>() < INT_MIN ||
      value.get<double>() > INT_MAX) {
    throw InputError(file.string() + ": '" + key + "' is not an integer in int's range");
  }
  return value.get<int>();
}

}  // namespace

const char* LightingName(Lighting lighting) {
  switch (lighting) {
    case Lighting::kDay:
      return "day";
    case Lighting::kNight:
      return "night";
    case Lighting::kFog:
      return "fog";
    case Lighting::kLowSun:
      return "low_sun";
  }
  return "?";
}

Lighting LightingOf(double sun_elevation_deg, double fog_density_per_m) {
  // Fog as meteorology defines it: a visibility (Koschmieder's 3.912 / density) under 1 km. The
  // pre-dawn rule's thin tails on either side are haze.
  if (fog_density_per_m * 1000.0 > 3.912) return Lighting::kFog;
  if (sun_elevation_deg < -6.0) return Lighting::kNight;
  if (sun_elevation_deg < 15.0) return Lighting::kLowSun;
  return Lighting::kDay;
}

std::optional<Lighting> PairLighting(Lighting source, Lighting target) {
  if (source == Lighting::kDay) return target;
  if (target == Lighting::kDay) return source;
  return std::nullopt;
}

std::filesystem::path LeftImagePath(const std::filesystem::path& directory, int frame) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d_left.png", frame);
  return directory / "frames" / name;
}

std::filesystem::path DisparityImagePath(const std::filesystem::path& directory, int frame) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d_disparity.png", frame);
  return directory / "frames" / name;
}

void WriteDisparityPng(const std::filesystem::path& path, const cv::Mat& disparity) {
  cv::Mat scaled(disparity.size(), CV_16UC1);
  for (int v = 0; v < disparity.rows; ++v) {
    const float* in = disparity.ptr<float>(v);
    std::uint16_t* row = scaled.ptr<std::uint16_t>(v);
    for (int u = 0; u < disparity.cols; ++u) {
      const double d = in[u] > 0.0f ? std::round(in[u] * double(kDisparityScale)) : 0.0;
      row[u] = static_cast<std::uint16_t>(std::clamp(d, 0.0, 65535.0));
    }
  }
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", scaled, png)) {
    throw std::runtime_error(path.string() + ": PNG encoding failed");
  }
  WriteFileAtomically(path,
                      std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

cv::Mat ReadDisparityPng(const std::filesystem::path& path) {
  const cv::Mat scaled = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (scaled.empty() || scaled.type() != CV_16UC1) {
    throw std::runtime_error(path.string() + ": not a 16-bit one-channel PNG");
  }
  cv::Mat disparity;
  scaled.convertTo(disparity, CV_32F, 1.0 / kDisparityScale);
  return disparity;
}

std::filesystem::path Dataset::LeftImage(int frame) const {
  return LeftImagePath(directory, frame);
}

std::filesystem::path Dataset::DisparityImage(int frame) const {
  return DisparityImagePath(directory, frame);
}

Dataset LoadDataset(const std::filesystem::path& directory) {
  const std::filesystem::path meta_path = directory / "dataset.json";
  std::ifstream meta_file(meta_path);
  if (!meta_file) {
    throw InputError(meta_path.string() +
                     ": missing (not a dataset, or its generation did not finish)");
  }
  Dataset dataset;
  dataset.directory = directory;
  try {
    const nlohmann::json meta = nlohmann::json::parse(meta_file);
    if (meta.value("format", "") != kDatasetFormat ||
        meta.value("version", nlohmann::json()) != kDatasetVersion) {
      throw InputError(meta_path.string() +
                       ": not a vtrbench-dataset of version 2 (version 1 held SGBM disparity: "
                       "generate it again)");
    }
    dataset.width = IntField(meta, "width", meta_path);
    dataset.height = IntField(meta, "height", meta_path);
    const nlohmann::json& rig = meta.at("rig");
    dataset.fu = rig.at("fu").get<double>();
    dataset.fv = rig.at("fv").get<double>();
    dataset.cu = rig.at("cu").get<double>();
    dataset.cv = rig.at("cv").get<double>();
    dataset.baseline_m = rig.at("baseline_m").get<double>();
    const std::vector<double> T = rig.at("T_vehicle_left").get<std::vector<double>>();
    if (T.size() != 16)
      throw InputError(meta_path.string() + ": rig.T_vehicle_left is not 16 numbers");
    Eigen::Matrix4d matrix;
    for (int i = 0; i < 16; ++i) matrix(i / 4, i % 4) = T[i];
    dataset.T_vehicle_left.matrix() = matrix;
    dataset.disparity_scale = meta.at("disparity_scale").get<double>();
    dataset.frames = IntField(meta, "frames", meta_path);
    // Each run's lighting, for its frames.
    dataset.lighting.assign(dataset.frames, Lighting::kDay);
    for (const nlohmann::json& run : meta.at("runs")) {
      const int first = IntField(run, "first_frame", meta_path);
      const int count = IntField(run, "frames", meta_path);
      if (first < 0 || count < 0 || first + static_cast<long>(count) > dataset.frames) {
        throw InputError(meta_path.string() + ": a run's frames lie outside [0, frames)");
      }
      const Lighting lighting = LightingOf(run.at("sun_elevation_deg").get<double>(),
                                           run.at("fog_density_per_m").get<double>());
      std::fill_n(dataset.lighting.begin() + first, count, lighting);
    }
  } catch (const nlohmann::json::exception& error) {
    throw InputError(meta_path.string() + ": " + error.what());
  }
  dataset.train = ReadPairs(directory / "pairs_train.csv", dataset.frames);
  dataset.validation = ReadPairs(directory / "pairs_validation.csv", dataset.frames);
  if (dataset.train.empty())
    throw InputError((directory / "pairs_train.csv").string() + ": no pairs");
  if (dataset.validation.empty()) {
    throw InputError((directory / "pairs_validation.csv").string() + ": no pairs");
  }
  return dataset;
}

}  // namespace vtrb::localization::learned
