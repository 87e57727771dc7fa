#include "localization/learned/trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "localization/learned/dataset.h"
#include "localization/learned/losses.h"
#include "localization/learned/model_file.h"
#include "localization/learned/network.h"
#include "robot/util/atomic_file.h"
#include "robot/util/input_error.h"
#include "robot/util/statistics.h"

namespace vtrb::localization::learned {

void LossConfig::Validate() const {
  CheckField(temperature > 0.0, "temperature", "> 0");
  CheckField(keypoint_weight >= 0.0, "keypoint_weight", ">= 0");
  CheckField(pose_weight_x >= 0.0, "pose_weight_x", ">= 0");
  CheckField(pose_weight_y >= 0.0, "pose_weight_y", ">= 0");
  CheckField(pose_weight_yaw >= 0.0, "pose_weight_yaw", ">= 0");
  CheckField(outlier_tolerance_m > 0.0, "outlier_tolerance_m", "> 0");
  CheckField(min_pose_inliers >= 3, "min_pose_inliers", ">= 3");
  CheckField(correspondence_weight >= 0.0, "correspondence_weight", ">= 0");
  CheckField(correspondence_points >= 0 && correspondence_points <= 4096, "correspondence_points",
             "in [0, 4096]");
}

void TrainerConfig::Validate() const {
  CheckField(width >= 1 && width <= 64, "width", "in [1, 64]");
  CheckField(input_divisor == 1 || input_divisor == 2, "input_divisor", "1 or 2");
  CheckField(crop_width >= 32 && crop_width % kWindow == 0, "crop_width",
             "a multiple of 16, >= 32");
  CheckField(crop_height >= 32 && crop_height % kWindow == 0, "crop_height",
             "a multiple of 16, >= 32");
  CheckField(batch_size >= 1, "batch_size", ">= 1");
  CheckField(learning_rate > 0.0 && learning_rate < 1.0, "learning_rate", "in (0, 1)");
  CheckField(gradient_clip_norm > 0.0, "gradient_clip_norm", "> 0");
  CheckField(max_epochs >= 1, "max_epochs", ">= 1");
  CheckField(pairs_per_epoch >= 0, "pairs_per_epoch", ">= 0");
  CheckField(validation_pairs >= 0, "validation_pairs", ">= 0");
  CheckField(patience_epochs >= 1, "patience_epochs", ">= 1");
  CheckField(pose_loss_from_epoch >= 1, "pose_loss_from_epoch", ">= 1");
  CheckField(time_limit_min >= 0.0, "time_limit_min", ">= 0");
  CheckField(device == "auto" || device == "cpu" || device == "cuda", "device",
             "auto, cpu or cuda");
  CheckField(threads >= 0, "threads", ">= 0");
  ValidateNested(loss, "loss");
}

namespace {

using Clock = std::chrono::steady_clock;

/// Where a crop sits in the full image, pixels.
struct Crop {
  int x = 0;
  int y = 0;
};

/// Loads pairs from the dataset into batches of crops on a device.
class PairLoader {
 public:
  PairLoader(const Dataset& dataset, const TrainerConfig& config, torch::Device device)
      : dataset_(dataset),
        config_(config),
        device_(device),
        intrinsics_{.fu = dataset.fu,
                    .fv = dataset.fv,
                    .cu = dataset.cu,
                    .cv = dataset.cv,
                    .baseline_m = dataset.baseline_m} {
    if (dataset.width % config.input_divisor != 0 || dataset.height % config.input_divisor != 0) {
      throw InputError("train: the dataset's " + std::to_string(dataset.width) + "x" +
                       std::to_string(dataset.height) + " images do not divide by input_divisor " +
                       std::to_string(config.input_divisor));
    }
    if (config.crop_width > input_width() || config.crop_height > input_height()) {
      throw InputError("train: crop " + std::to_string(config.crop_width) + "x" +
                       std::to_string(config.crop_height) + " is larger than the network's " +
                       std::to_string(input_width()) + "x" + std::to_string(input_height()) +
                       " input (the dataset's images divided by input_divisor)");
    }
    const Eigen::Matrix4f T = dataset.T_vehicle_left.matrix().cast<float>();
    T_vehicle_camera_ = torch::from_blob(const_cast<float*>(T.data()), {4, 4}, torch::kFloat32)
                            .t()  // Eigen is column-major
                            .contiguous()
                            .to(device);
  }

  /// The network's input size: the dataset's images divided by the input divisor.
  int input_width() const { return dataset_.width / config_.input_divisor; }
  int input_height() const { return dataset_.height / config_.input_divisor; }

  /// A batch of `pairs`, the source images cropped at `source_crops`, the targets at
  /// `target_crops`.
  PairBatch Load(const std::vector<DatasetPair>& pairs, const std::vector<Crop>& source_crops,
                 const std::vector<Crop>& target_crops) const {
    std::vector<torch::Tensor> source_images, target_images, source_points, target_points,
        source_valid, target_valid, poses;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      LoadFrame(pairs[i].source, source_crops[i], source_images, source_points, source_valid);
      LoadFrame(pairs[i].target, target_crops[i], target_images, target_points, target_valid);
      const Eigen::Matrix4f T = pairs[i].T_target_source.matrix().cast<float>();
      poses.push_back(
          torch::from_blob(const_cast<float*>(T.data()), {4, 4}, torch::kFloat32).t().clone());
    }
    PairBatch batch;
    batch.source_images = torch::stack(source_images).to(device_);
    batch.target_images = torch::stack(target_images).to(device_);
    batch.source_points = torch::stack(source_points).to(device_);
    batch.target_points = torch::stack(target_points).to(device_);
    batch.source_valid = torch::stack(source_valid).to(device_);
    batch.target_valid = torch::stack(target_valid).to(device_);
    batch.T_target_source = torch::stack(poses).to(device_);
    batch.T_vehicle_camera = T_vehicle_camera_;
    batch.intrinsics = ShrunkIntrinsics(intrinsics_, config_.input_divisor);
    std::vector<float> origins;
    for (const Crop& crop : target_crops) {
      origins.push_back(static_cast<float>(crop.x));
      origins.push_back(static_cast<float>(crop.y));
    }
    batch.crop_origin = torch::tensor(origins).view({-1, 2}).to(device_);
    return batch;
  }

 private:
  /// The image, 3D points and validity of one frame, cropped.
  void LoadFrame(int frame, const Crop& crop, std::vector<torch::Tensor>& images,
                 std::vector<torch::Tensor>& points, std::vector<torch::Tensor>& valid) const {
    const std::filesystem::path left_path = dataset_.LeftImage(frame);
    const std::filesystem::path disparity_path = dataset_.DisparityImage(frame);
    cv::Mat bgr = cv::imread(left_path.string(), cv::IMREAD_COLOR);
    cv::Mat disparity = cv::imread(disparity_path.string(), cv::IMREAD_UNCHANGED);
    if (bgr.empty() || bgr.cols != dataset_.width || bgr.rows != dataset_.height) {
      throw InputError(left_path.string() + ": missing, unreadable or not " +
                       std::to_string(dataset_.width) + "x" + std::to_string(dataset_.height));
    }
    if (disparity.empty() || disparity.type() != CV_16UC1 || disparity.size() != bgr.size()) {
      throw InputError(disparity_path.string() + ": missing or not a 16-bit one-channel image " +
                       "of the left image's size");
    }
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    if (config_.input_divisor > 1) {
      cv::resize(rgb, rgb, {input_width(), input_height()}, 0, 0, cv::INTER_AREA);
    }
    const cv::Rect window(crop.x, crop.y, config_.crop_width, config_.crop_height);
    const cv::Mat rgb_crop = rgb(window).clone();
    images.push_back(ImageTensor(rgb_crop.data, rgb_crop.cols, rgb_crop.rows)[0].clone());

    // Disparity in pixels, then the 3D points of the whole image, then the crop.
    cv::Mat disparity_px;
    disparity.convertTo(disparity_px, CV_32F, 1.0 / dataset_.disparity_scale);
    const torch::Tensor d = torch::from_blob(
        disparity_px.data, {1, 1, disparity_px.rows, disparity_px.cols}, torch::kFloat32);
    auto [xyz, ok] = PointsFromDisparity(d, intrinsics_);
    if (config_.input_divisor > 1) {
      // Block means of the points; a shrunk pixel is valid when its whole block is.
      namespace F = torch::nn::functional;
      const auto pool = F::AvgPool2dFuncOptions(config_.input_divisor);
      xyz = F::avg_pool2d(xyz, pool);
      ok = (F::avg_pool2d(ok, pool) > 0.999).to(torch::kFloat32);
      xyz = xyz * ok;
    }
    points.push_back(xyz[0]
                         .narrow(1, crop.y, config_.crop_height)
                         .narrow(2, crop.x, config_.crop_width)
                         .clone());
    valid.push_back(
        ok[0].narrow(1, crop.y, config_.crop_height).narrow(2, crop.x, config_.crop_width).clone());
  }

  const Dataset& dataset_;
  const TrainerConfig& config_;
  torch::Device device_;
  StereoIntrinsics intrinsics_;
  torch::Tensor T_vehicle_camera_;
};

/// history.csv: one line per epoch.
std::string HistoryCsv(const std::vector<EpochRecord>& history) {
  std::ostringstream csv;
  csv << "epoch,train_loss,validation_loss,validation_translation_m,validation_yaw_deg,"
         "validation_inliers,seconds,validation_keypoint,validation_correspondence,"
         "validation_pose,validation_matches,validation_verified_matches\n";
  for (const EpochRecord& r : history) {
    csv << r.epoch << "," << r.train_loss << "," << r.validation_loss << ","
        << r.validation_translation_m << "," << r.validation_yaw_deg << "," << r.validation_inliers
        << "," << r.seconds << "," << r.validation_keypoint << "," << r.validation_correspondence
        << "," << r.validation_pose << "," << r.validation_matches << ","
        << r.validation_verified_matches << "\n";
  }
  return csv.str();
}

/// validation_by_lighting.csv: one line per epoch and lighting against day.
std::string LightingCsv(const std::vector<EpochRecord>& history) {
  std::ostringstream csv;
  csv << "epoch,lighting,pairs,translation_m,yaw_deg,verified_matches\n";
  for (const EpochRecord& r : history) {
    for (int l = 0; l < kLightings; ++l) {
      const LightingRecord& f = r.by_lighting[l];
      csv << r.epoch << "," << LightingName(static_cast<Lighting>(l)) << "," << f.pairs << ","
          << f.translation_m << "," << f.yaw_deg << "," << f.verified_matches << "\n";
    }
  }
  return csv.str();
}

/// The loss curves (training and validation loss per epoch, log scale) as a PNG.
std::vector<unsigned char> LossCurvePng(const std::vector<EpochRecord>& history) {
  const int width = 720, height = 420, left = 70, right = 20, top = 30, bottom = 50;
  cv::Mat plot(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  double low = INFINITY, high = -INFINITY;
  for (const EpochRecord& r : history) {
    for (double value : {r.train_loss, r.validation_loss}) {
      if (value > 0.0 && std::isfinite(value)) {
        low = std::min(low, value);
        high = std::max(high, value);
      }
    }
  }
  if (!(low < high)) {
    low = low > 0.0 && std::isfinite(low) ? low / 2.0 : 0.1;
    high = low * 4.0;
  }
  const double log_low = std::floor(std::log10(low)), log_high = std::ceil(std::log10(high));
  const int epochs = std::max(2, static_cast<int>(history.size()));
  auto to_pixel = [&](double epoch, double value) {
    const double x = left + (epoch - 1) / (epochs - 1) * (width - left - right);
    const double fraction = (std::log10(value) - log_low) / std::max(1e-9, log_high - log_low);
    return cv::Point(static_cast<int>(x),
                     static_cast<int>(height - bottom - fraction * (height - top - bottom)));
  };

  // Axes, decades and labels.
  const cv::Scalar grey(200, 200, 200), black(0, 0, 0);
  for (double decade = log_low; decade <= log_high; decade += 1.0) {
    const cv::Point y = to_pixel(1, std::pow(10.0, decade));
    cv::line(plot, {left, y.y}, {width - right, y.y}, grey, 1);
    std::ostringstream label;
    label << "1e" << static_cast<int>(decade);
    cv::putText(plot, label.str(), {5, y.y + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1);
  }
  cv::rectangle(plot, {left, top}, {width - right, height - bottom}, black, 1);
  cv::putText(plot, "epoch (1 to " + std::to_string(history.size()) + ")",
              {width / 2 - 50, height - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1);

  // The two curves and the legend.
  const cv::Scalar train_colour(200, 90, 30), validation_colour(30, 60, 220);
  for (int curve = 0; curve < 2; ++curve) {
    std::vector<cv::Point> points;
    for (const EpochRecord& r : history) {
      const double value = curve == 0 ? r.train_loss : r.validation_loss;
      if (value > 0.0 && std::isfinite(value)) points.push_back(to_pixel(r.epoch, value));
    }
    const cv::Scalar colour = curve == 0 ? train_colour : validation_colour;
    cv::polylines(plot, points, false, colour, 2, cv::LINE_AA);
    for (const cv::Point& point : points)
      cv::circle(plot, point, 4, colour, cv::FILLED, cv::LINE_AA);
    cv::putText(plot, curve == 0 ? "training loss" : "validation loss",
                {width - 190, top + 20 + 20 * curve}, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1);
  }
  std::vector<unsigned char> png;
  cv::imencode(".png", plot, png);
  return png;
}

/// Adam's state of each parameter, by the parameter's index in `parameters`: its step count and
/// moment estimates, for the checkpoint. Parameters the optimiser has no state for yet are left
/// out.
NamedTensors OptimiserTensors(torch::optim::Adam& optimiser,
                              const std::vector<torch::Tensor>& parameters) {
  NamedTensors tensors;
  for (size_t i = 0; i < parameters.size(); ++i) {
    const auto found =
        optimiser.state().find(c10::guts::to_string(parameters[i].unsafeGetTensorImpl()));
    if (found == optimiser.state().end()) continue;
    const auto& state = static_cast<const torch::optim::AdamParamState&>(*found->second);
    const std::string prefix = "optimiser/" + std::to_string(i) + "/";
    tensors.emplace_back(prefix + "step", torch::tensor({state.step()}));
    tensors.emplace_back(prefix + "exp_avg", state.exp_avg());
    tensors.emplace_back(prefix + "exp_avg_sq", state.exp_avg_sq());
    if (state.max_exp_avg_sq().defined()) {
      tensors.emplace_back(prefix + "max_exp_avg_sq", state.max_exp_avg_sq());
    }
  }
  return tensors;
}

/// Restores what OptimiserTensors wrote, each moment checked against its parameter's shape and
/// dtype and moved to its device. `name` names the file in errors.
void LoadOptimiserTensors(torch::optim::Adam& optimiser,
                          const std::vector<torch::Tensor>& parameters,
                          const std::map<std::string, torch::Tensor>& tensors,
                          const std::string& name) {
  for (size_t i = 0; i < parameters.size(); ++i) {
    const std::string prefix = "optimiser/" + std::to_string(i) + "/";
    const auto step = tensors.find(prefix + "step");
    if (step == tensors.end()) continue;
    auto moment = [&](const char* what, bool required) -> torch::Tensor {
      const auto found = tensors.find(prefix + what);
      if (found == tensors.end()) {
        if (!required) return {};
        throw InputError(name + ": tensor '" + prefix + what + "' is missing");
      }
      if (found->second.sizes() != parameters[i].sizes() ||
          found->second.scalar_type() != parameters[i].scalar_type()) {
        throw InputError(name + ": tensor '" + prefix + what +
                         "' has another shape or dtype than its parameter");
      }
      return found->second.to(parameters[i].device());
    };
    if (step->second.numel() != 1 || step->second.scalar_type() != torch::kInt64 ||
        step->second.item<int64_t>() < 0) {
      throw InputError(name + ": tensor '" + prefix + "step' is not one count");
    }
    auto state = std::make_unique<torch::optim::AdamParamState>();
    state->step(step->second.item<int64_t>());
    state->exp_avg(moment("exp_avg", true));
    state->exp_avg_sq(moment("exp_avg_sq", true));
    if (torch::Tensor max = moment("max_exp_avg_sq", false); max.defined()) {
      state->max_exp_avg_sq(max);
    }
    optimiser.state()[c10::guts::to_string(parameters[i].unsafeGetTensorImpl())] = std::move(state);
  }
}

/// The settings a checkpoint must share with the run that resumes it.
torch::Tensor CheckpointTag(const TrainerConfig& config) {
  return torch::tensor({int64_t{config.width}, int64_t{config.input_divisor},
                        int64_t{config.crop_width}, int64_t{config.crop_height},
                        static_cast<int64_t>(config.seed)});
}

/// The loss settings, stored with a checkpoint: a resumed run with others judges its best anew.
torch::Tensor LossTag(const LossConfig& loss) {
  return torch::tensor(
      {loss.temperature, loss.keypoint_weight, loss.pose_weight_x, loss.pose_weight_y,
       loss.pose_weight_yaw, loss.outlier_tolerance_m, double(loss.min_pose_inliers),
       loss.correspondence_weight, double(loss.correspondence_points)},
      torch::kFloat64);
}

/// The epochs' records in the checkpoint: one row each, in EpochRecord's order.
constexpr int kHistoryColumns = 12 + 4 * kLightings;

torch::Tensor HistoryTensor(const std::vector<EpochRecord>& history) {
  torch::Tensor t =
      torch::zeros({static_cast<int64_t>(history.size()), kHistoryColumns}, torch::kFloat64);
  for (std::size_t i = 0; i < history.size(); ++i) {
    const EpochRecord& r = history[i];
    const double row[kHistoryColumns] = {double(r.epoch),
                                         r.train_loss,
                                         r.validation_loss,
                                         r.validation_translation_m,
                                         r.validation_yaw_deg,
                                         r.validation_inliers,
                                         r.seconds,
                                         r.validation_keypoint,
                                         r.validation_correspondence,
                                         r.validation_pose,
                                         r.validation_matches,
                                         r.validation_verified_matches};
    for (int j = 0; j < 12; ++j) t[i][j] = row[j];
    for (int l = 0; l < kLightings; ++l) {
      const LightingRecord& f = r.by_lighting[l];
      const double figures[4] = {double(f.pairs), f.translation_m, f.yaw_deg, f.verified_matches};
      for (int j = 0; j < 4; ++j) t[i][12 + 4 * l + j] = figures[j];
    }
  }
  return t;
}

/// An epoch number stored as a double, checked to be a whole number in [0, 1e6] (a damaged one
/// would overflow the int it becomes).
int EpochNumber(double value, const std::string& name) {
  if (!(value >= 0 && value <= 1e6) || value != std::floor(value)) {
    throw InputError(name + ": an epoch number " + std::to_string(value) +
                     " is not a whole number in [0, 1e6]");
  }
  return static_cast<int>(value);
}

std::vector<EpochRecord> HistoryFromTensor(const torch::Tensor& t, const std::string& name) {
  std::vector<EpochRecord> history;
  for (int64_t i = 0; i < t.size(0); ++i) {
    EpochRecord r;
    r.epoch = EpochNumber(t[i][0].item<double>(), name);
    r.train_loss = t[i][1].item<double>();
    r.validation_loss = t[i][2].item<double>();
    r.validation_translation_m = t[i][3].item<double>();
    r.validation_yaw_deg = t[i][4].item<double>();
    r.validation_inliers = t[i][5].item<double>();
    r.seconds = t[i][6].item<double>();
    r.validation_keypoint = t[i][7].item<double>();
    r.validation_correspondence = t[i][8].item<double>();
    r.validation_pose = t[i][9].item<double>();
    r.validation_matches = t[i][10].item<double>();
    r.validation_verified_matches = t[i][11].item<double>();
    for (int l = 0; l < kLightings; ++l) {
      LightingRecord& f = r.by_lighting[l];
      f.pairs = EpochNumber(t[i][12 + 4 * l].item<double>(), name);  // a count, checked alike
      f.translation_m = t[i][13 + 4 * l].item<double>();
      f.yaw_deg = t[i][14 + 4 * l].item<double>();
      f.verified_matches = t[i][15 + 4 * l].item<double>();
    }
    history.push_back(r);
  }
  return history;
}

/// Copies every parameter and buffer of `from` into `to` (networks of one architecture).
void CopyWeights(UNetImpl& from, UNetImpl& to) {
  torch::NoGradGuard no_grad;
  const auto source = from.named_parameters();
  for (auto& item : to.named_parameters()) item.value().copy_(source[item.key()]);
  const auto source_buffers = from.named_buffers();
  for (auto& item : to.named_buffers()) item.value().copy_(source_buffers[item.key()]);
}

/// The validation pairs: a subset of the dataset's, fixed by the seed.
std::vector<DatasetPair> ValidationPairs(const Dataset& dataset, const TrainerConfig& config) {
  std::vector<DatasetPair> validation = dataset.validation;
  std::shuffle(validation.begin(), validation.end(), std::mt19937_64(config.seed));
  if (config.validation_pairs > 0 &&
      static_cast<int>(validation.size()) > config.validation_pairs) {
    validation.resize(config.validation_pairs);
  }
  return validation;
}

/// The validation crop: the middle of the network's input.
Crop CentreCrop(const PairLoader& loader, const TrainerConfig& config) {
  return {(loader.input_width() - config.crop_width) / 2,
          (loader.input_height() - config.crop_height) / 2};
}

/// The validation figures of `network` on `pairs`, centre-cropped (EpochRecord, less its epoch,
/// training loss and time).
EpochRecord Validate(UNet& network, const PairLoader& loader, const Dataset& dataset,
                     const std::vector<DatasetPair>& pairs, const Crop& centre,
                     const TrainerConfig& config) {
  torch::NoGradGuard no_grad;
  double validation_sum = 0.0, keypoint_sum = 0.0, correspondence_sum = 0.0, pose_sum = 0.0;
  int validation_batches = 0;
  std::vector<double> translation, yaw, inliers, matches, verified;
  std::vector<std::optional<Lighting>> lighting;
  for (std::size_t i = 0; i < pairs.size(); i += config.batch_size) {
    const std::vector<DatasetPair> batch_pairs(
        pairs.begin() + i, pairs.begin() + std::min(pairs.size(), i + config.batch_size));
    const PairBatch batch = loader.Load(batch_pairs, std::vector<Crop>(batch_pairs.size(), centre),
                                        std::vector<Crop>(batch_pairs.size(), centre));
    const LossTerms terms = PairLoss(network, batch, config.loss, /*pose_loss=*/true);
    const double loss = terms.total.item<double>();
    if (std::isfinite(loss)) {
      validation_sum += loss;
      keypoint_sum += terms.keypoint.item<double>();
      correspondence_sum += terms.correspondence.item<double>();
      pose_sum += terms.pose.item<double>();
      ++validation_batches;
    }
    const torch::Tensor correct = CorrectKeypointMatches(terms.output, batch, 0.15).cpu();
    // 2 px of the full image, in pixels of the network's input.
    const VerifiedMatches checked =
        VerifyMatches(terms.output, batch, config.loss.temperature, 2.0 / config.input_divisor);
    const torch::Tensor error =
        torch::matmul(terms.T_estimate, batch.T_target_source.inverse()).cpu();
    for (int64_t k = 0; k < error.size(0); ++k) {
      translation.push_back(error[k].narrow(0, 0, 3).select(1, 3).norm().item<double>());
      yaw.push_back(
          std::abs(std::atan2(error[k][1][0].item<double>(), error[k][0][0].item<double>())) *
          180.0 / M_PI);
      inliers.push_back(terms.inliers[k].item<double>());
      matches.push_back(correct[k].item<double>());
      verified.push_back(checked.counts[k]);
      const DatasetPair& pair = batch_pairs[k];
      lighting.push_back(
          PairLighting(dataset.lighting.at(pair.source), dataset.lighting.at(pair.target)));
    }
  }
  EpochRecord record;
  const double batches_seen = validation_batches > 0 ? validation_batches : NAN;
  record.validation_loss = validation_sum / batches_seen;
  record.validation_keypoint = keypoint_sum / batches_seen;
  record.validation_correspondence = correspondence_sum / batches_seen;
  record.validation_pose = pose_sum / batches_seen;
  record.validation_translation_m = Median(translation);
  record.validation_yaw_deg = Median(yaw);
  record.validation_inliers = Median(inliers);
  record.validation_matches =
      matches.empty() ? NAN : std::accumulate(matches.begin(), matches.end(), 0.0) / matches.size();
  record.validation_verified_matches = Median(verified);
  for (int l = 0; l < kLightings; ++l) {
    std::vector<double> t, y, v;
    for (std::size_t k = 0; k < lighting.size(); ++k) {
      if (lighting[k] != static_cast<Lighting>(l)) continue;
      t.push_back(translation[k]);
      y.push_back(yaw[k]);
      v.push_back(verified[k]);
    }
    record.by_lighting[l] = {.pairs = static_cast<int>(t.size()),
                             .translation_m = t.empty() ? NAN : Median(t),
                             .yaw_deg = y.empty() ? NAN : Median(y),
                             .verified_matches = v.empty() ? NAN : Median(v)};
  }
  return record;
}

}  // namespace

TrainResult Train(const TrainerConfig& config, const std::filesystem::path& data,
                  const std::filesystem::path& out,
                  const std::function<void(double, const std::string&)>& progress) {
  config.Validate();
  const Dataset dataset = LoadDataset(data);
  std::filesystem::create_directories(out);
  RemoveStrayTemporaries(out);  // of a run killed while saving
  const auto start = Clock::now();

  // Device, threads, the network and the optimiser.
  const bool cuda =
      config.device == "cuda" || (config.device == "auto" && torch::cuda::is_available());
  if (config.device == "cuda" && !torch::cuda::is_available()) {
    throw InputError("train: field 'device' is cuda, but LibTorch sees no CUDA device");
  }
  const torch::Device device(cuda ? torch::kCUDA : torch::kCPU);
  if (config.threads > 0) torch::set_num_threads(config.threads);
  torch::manual_seed(config.seed);
  UNet network(config.width, config.input_divisor);
  network->to(device);
  torch::optim::Adam optimiser(network->parameters(),
                               torch::optim::AdamOptions(config.learning_rate));

  // Resume from the checkpoint when there is one.
  TrainResult result;
  result.device = cuda ? "cuda" : "cpu";
  result.model = out / "model.pt";
  std::vector<EpochRecord> history;
  double best = INFINITY;
  int best_epoch = 0;
  const std::filesystem::path checkpoint_path = out / "checkpoint.pt";
  if (std::filesystem::exists(checkpoint_path)) {
    const std::string name = "training checkpoint '" + checkpoint_path.string() + "'";
    const std::string bytes = ReadFileBytes(checkpoint_path, name);
    if (!IsTensorFile(bytes)) {
      throw InputError(name +
                       ": not a vtrbench tensor file (a LibTorch archive of an older "
                       "vtrbench, or another file); use a new --out");
    }
    const std::map<std::string, torch::Tensor> tensors = DecodeTensorFile(bytes, name);
    auto tensor = [&](const std::string& key, int64_t numel,
                      c10::ScalarType dtype) -> const torch::Tensor& {
      const auto found = tensors.find(key);
      if (found == tensors.end() || found->second.scalar_type() != dtype ||
          (numel >= 0 && found->second.numel() != numel)) {
        throw InputError(name + ": not a vtrbench training checkpoint (tensor '" + key +
                         "' missing or of another dtype or size)");
      }
      return found->second;
    };
    const torch::Tensor tag = CheckpointTag(config);
    if (!torch::equal(tensor("tag", tag.numel(), torch::kInt64), tag)) {
      throw InputError(
          name + ": written with another width, input divisor, crop or seed; use a new --out");
    }
    const torch::Tensor& history_tensor = tensor("history", -1, torch::kFloat64);
    if (history_tensor.dim() != 2 || history_tensor.size(1) != kHistoryColumns) {
      throw InputError(name + ": tensor 'history' is not " + std::to_string(kHistoryColumns) +
                       " columns wide");
    }
    const torch::Tensor& best_tensor = tensor("best", 2, torch::kFloat64);
    LoadNetworkTensors(network, tensors, name, "model/");
    LoadOptimiserTensors(optimiser, network->parameters(), tensors, name);
    history = HistoryFromTensor(history_tensor, name);
    best = best_tensor[0].item<double>();
    best_epoch = EpochNumber(best_tensor[1].item<double>(), name);
    const torch::Tensor loss_tag = LossTag(config.loss);
    const auto stored_loss = tensors.find("loss");
    if (stored_loss == tensors.end() || !stored_loss->second.sizes().equals(loss_tag.sizes()) ||
        stored_loss->second.scalar_type() != loss_tag.scalar_type() ||
        !torch::equal(stored_loss->second, loss_tag)) {
      result.loss_changed = true;
      best = INFINITY;
      best_epoch = static_cast<int>(history.size());
    }
    result.resumed = true;
  } else if (!config.initial_model.empty()) {
    UNet initial = LoadModel(config.initial_model);
    // The weights do not depend on the input scale: a model trained on shrunk images may be
    // tuned on full-size ones (and the result records the run's divisor).
    if (initial->width() != config.width) {
      throw InputError("train: initial_model '" + config.initial_model + "' has width " +
                       std::to_string(initial->width()) + ", the run " +
                       std::to_string(config.width));
    }
    CopyWeights(*initial, *network);
    result.initialised_from = config.initial_model;
  }

  // The validation pairs and their crops are fixed: a seeded subset, centred crops.
  PairLoader loader(dataset, config, device);
  const std::vector<DatasetPair> validation = ValidationPairs(dataset, config);
  const Crop centre = CentreCrop(loader, config);

  const int first_epoch = static_cast<int>(history.size()) + 1;
  if (result.resumed && static_cast<int>(history.size()) - best_epoch >= config.patience_epochs) {
    result.stopped_early = true;  // the resumed run had already run out of patience
  }
  for (int epoch = first_epoch; epoch <= config.max_epochs && !result.stopped_early; ++epoch) {
    const auto epoch_start = Clock::now();
    const bool pose_loss = epoch >= config.pose_loss_from_epoch;

    // This epoch's pairs and crops, from a generator seeded by the seed and the epoch, so that a
    // resumed run draws what an uninterrupted one would.
    std::mt19937_64 rng(config.seed * 1000003ULL + static_cast<std::uint64_t>(epoch));
    std::vector<DatasetPair> pairs = dataset.train;
    std::shuffle(pairs.begin(), pairs.end(), rng);
    if (config.pairs_per_epoch > 0 && static_cast<int>(pairs.size()) > config.pairs_per_epoch) {
      pairs.resize(config.pairs_per_epoch);
    }
    std::uniform_int_distribution<int> crop_x(0, loader.input_width() - config.crop_width);
    std::uniform_int_distribution<int> crop_y(0, loader.input_height() - config.crop_height);

    // Training steps.
    network->train();
    double loss_sum = 0.0;
    int steps = 0;
    const int batches =
        (static_cast<int>(pairs.size()) + config.batch_size - 1) / config.batch_size;
    for (int b = 0; b < batches; ++b) {
      std::vector<DatasetPair> batch_pairs;
      std::vector<Crop> source_crops;
      std::vector<Crop> target_crops;
      for (int i = b * config.batch_size;
           i < std::min<int>(pairs.size(), (b + 1) * config.batch_size); ++i) {
        batch_pairs.push_back(pairs[i]);
        source_crops.push_back({crop_x(rng), crop_y(rng)});
        // Independent crops: the target's window is drawn on its own (after the source's, so
        // that runs without them draw as before).
        target_crops.push_back(config.independent_crops ? Crop{crop_x(rng), crop_y(rng)}
                                                        : source_crops.back());
      }
      const LossTerms terms = PairLoss(
          network, loader.Load(batch_pairs, source_crops, target_crops), config.loss, pose_loss);
      const double loss = terms.total.item<double>();
      optimiser.zero_grad();
      if (std::isfinite(loss)) {
        terms.total.backward();
        const double norm =
            torch::nn::utils::clip_grad_norm_(network->parameters(), config.gradient_clip_norm);
        if (std::isfinite(norm)) {
          optimiser.step();
          loss_sum += loss;
          ++steps;
        }
      }
      if (progress) {
        std::ostringstream status;
        status.precision(4);
        status << "epoch " << epoch << "/" << config.max_epochs << " loss " << loss << " (keypoint "
               << terms.keypoint.item<double>() << ", correspondence "
               << terms.correspondence.item<double>() << ", pose " << terms.pose.item<double>()
               << ")";
        progress((epoch - 1 + (b + 1.0) / batches) / config.max_epochs, status.str());
      }
    }

    // Validation: the same losses with the pose term on, in evaluation mode.
    network->eval();
    EpochRecord record = Validate(network, loader, dataset, validation, centre, config);
    record.epoch = epoch;
    record.train_loss = steps > 0 ? loss_sum / steps : NAN;
    record.seconds = std::chrono::duration<double>(Clock::now() - epoch_start).count();
    history.push_back(record);

    // The best model, the history, the plot, then the checkpoint (last: it marks the epoch done).
    if (record.validation_loss < best || !std::filesystem::exists(out / "model.pt")) {
      if (record.validation_loss < best) {
        best = record.validation_loss;
        best_epoch = epoch;
      }
      SaveModel(network, out / "model.pt");  // the first epoch's model even when its loss is NaN
    }
    WriteFileAtomically(out / "history.csv", HistoryCsv(history));
    WriteFileAtomically(out / "validation_by_lighting.csv", LightingCsv(history));
    const std::vector<unsigned char> png = LossCurvePng(history);
    WriteFileAtomically(out / "loss_curve.png",
                        std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
    NamedTensors checkpoint = {
        {"tag", CheckpointTag(config)},
        {"loss", LossTag(config.loss)},
        {"history", HistoryTensor(history)},
        {"best", torch::tensor({best, double(best_epoch)}, torch::kFloat64)}};
    for (auto& item : NetworkTensors(network, /*half=*/false, "model/"))
      checkpoint.push_back(std::move(item));
    for (auto& item : OptimiserTensors(optimiser, network->parameters()))
      checkpoint.push_back(std::move(item));
    WriteFileAtomically(checkpoint_path, EncodeTensorFile(checkpoint));

    // Early stopping and the time limit.
    if (epoch - best_epoch >= config.patience_epochs) {
      result.stopped_early = true;
      break;
    }
    const double minutes = std::chrono::duration<double>(Clock::now() - start).count() / 60.0;
    if (config.time_limit_min > 0.0 && minutes >= config.time_limit_min) break;
  }

  result.epochs_run = static_cast<int>(history.size());
  result.best_epoch = best_epoch;
  result.best_validation_loss = best;
  return result;
}

EpochRecord EvaluateModel(const TrainerConfig& given, const std::filesystem::path& data,
                          const std::filesystem::path& model) {
  UNet network = LoadModel(model);
  TrainerConfig config = given;
  config.width = network->width();
  config.input_divisor = network->input_divisor();
  config.Validate();
  const Dataset dataset = LoadDataset(data);
  if (config.threads > 0) torch::set_num_threads(config.threads);
  network->eval();
  const PairLoader loader(dataset, config, torch::kCPU);
  const std::vector<DatasetPair> validation = ValidationPairs(dataset, config);
  return Validate(network, loader, dataset, validation, CentreCrop(loader, config), config);
}

}  // namespace vtrb::localization::learned
