#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <utility>

#include "localization/features/extractor_factory.h"
#include "localization/learned/learned_extractor.h"
#include "localization/learned/model_file.h"
#include "robot/util/input_error.h"

namespace vtrb::localization::learned {
namespace {

namespace fs = std::filesystem;

std::string ErrorOf(const fs::path& path) {
  try {
    LoadModel(path);
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

/// A network with non-trivial batch-norm statistics, as after training.
UNet TrainedLookingNetwork(int width) {
  torch::manual_seed(11);
  UNet network(width);
  network->train();
  torch::NoGradGuard no_grad;
  for (int i = 0; i < 3; ++i) network->forward(torch::rand({2, 3, 32, 32}));
  network->eval();
  return network;
}

/// A width-4 network that sees images at half size (input divisor 2), seeded.
UNet HalfSizeNetwork() {
  torch::manual_seed(4);
  UNet network(4, 2);
  network->eval();
  return network;
}

/// A 128x96 image of a fixed pattern.
robot::RgbImage PatternImage() {
  robot::RgbImage image(128, 96);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = (i * 53) % 241;
  return image;
}

/// Keypoint i lies in the i-th `window` x `window` window of the image (row-major, `columns` a
/// row), in the full image's pixel centres.
void ExpectEachKeypointInItsWindow(const Features& features, int window, int columns) {
  for (std::size_t i = 0; i < features.size(); ++i) {
    const float u = static_cast<float>(static_cast<int>(i) % columns * window);
    const float v = static_cast<float>(static_cast<int>(i) / columns * window);
    EXPECT_GE(features.keypoints[i].x(), u) << i;
    EXPECT_LE(features.keypoints[i].x(), u + window - 1.0f) << i;
    EXPECT_GE(features.keypoints[i].y(), v) << i;
    EXPECT_LE(features.keypoints[i].y(), v + window - 1.0f) << i;
  }
}

TEST(ModelFile, SaveThenLoadGivesTheSameOutputs) {
  const fs::path path = fs::temp_directory_path() / "vtrb_model_roundtrip.pt";
  UNet network = TrainedLookingNetwork(4);
  // Stored as float16: compare against the network rounded the same way.
  {
    torch::NoGradGuard no_grad;
    for (auto& p : network->parameters()) p.copy_(p.to(torch::kHalf).to(torch::kFloat32));
    for (auto& b : network->buffers()) {
      if (b.is_floating_point()) b.copy_(b.to(torch::kHalf).to(torch::kFloat32));
    }
  }
  SaveModel(network, path);
  UNet loaded = LoadModel(path);
  EXPECT_EQ(loaded->width(), 4);
  torch::NoGradGuard no_grad;
  const torch::Tensor image = torch::rand({1, 3, 64, 80});
  const NetworkOutput a = network->forward(image);
  const NetworkOutput b = loaded->forward(image);
  EXPECT_TRUE(torch::equal(a.keypoint_logits, b.keypoint_logits));
  EXPECT_TRUE(torch::equal(a.scores, b.scores));
  EXPECT_TRUE(torch::equal(a.encoder[2], b.encoder[2]));
}

TEST(ModelFile, CorruptTruncatedOrForeignFilesGiveAnErrorNamingThem) {
  const fs::path good = fs::temp_directory_path() / "vtrb_model_good.pt";
  UNet network(2);
  SaveModel(network, good);

  EXPECT_NE(ErrorOf("/nonexistent/model.pt").find("/nonexistent/model.pt"), std::string::npos);

  const fs::path text = fs::temp_directory_path() / "vtrb_model_text.pt";
  std::ofstream(text) << "not a model";
  EXPECT_NE(ErrorOf(text).find(text.string()), std::string::npos);

  // The first half of a good file.
  const fs::path truncated = fs::temp_directory_path() / "vtrb_model_truncated.pt";
  {
    std::ifstream in(good, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  EXPECT_NE(ErrorOf(truncated).find(truncated.string()), std::string::npos);

  // A LibTorch archive that is not a vtrbench model.
  const fs::path foreign = fs::temp_directory_path() / "vtrb_model_foreign.pt";
  {
    torch::serialize::OutputArchive archive;
    archive.write("weights", torch::ones({3}), true);
    archive.save_to(foreign.string());
  }
  const std::string foreign_error = ErrorOf(foreign);
  EXPECT_NE(foreign_error.find(foreign.string()), std::string::npos);
  EXPECT_NE(foreign_error.find("not a vtrbench model"), std::string::npos);
}

TEST(ModelFile, TheShippedModelSavesBackToItsOwnBytes) {
  const fs::path shipped = fs::path(VTRB_TEST_DATA_DIR) / ".." / ".." / "localization" / "learned" /
                           "model" / "unet_m8.pt";
  UNet network = LoadModel(shipped);
  EXPECT_EQ(network->width(), 8);
  const fs::path again = fs::temp_directory_path() / "vtrb_model_shipped_again.pt";
  SaveModel(network, again);
  auto bytes = [](const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  EXPECT_EQ(bytes(again), bytes(shipped));
}

TEST(ModelFile, ATagOfAnotherWidthThanTheTensorsIsRefusedBeforeBuildingIt) {
  // A width-2 network's tensors under a tag that says width 200 (a network of gigabytes).
  UNet network(2);
  NamedTensors tensors = {
      {"vtrbench_model",
       torch::tensor({int64_t{0x56545242'554e4554}, int64_t{2}, int64_t{200}, int64_t{1}})}};
  for (auto& item : NetworkTensors(network, /*half=*/true)) tensors.push_back(item);
  const fs::path path = fs::temp_directory_path() / "vtrb_model_wide_tag.pt";
  std::ofstream(path, std::ios::binary) << EncodeTensorFile(tensors);
  const std::string error = ErrorOf(path);
  EXPECT_NE(error.find("a network of width 200 has"), std::string::npos) << error;

  // The same tensors under their own width load.
  tensors[0].second[2] = 2;
  std::ofstream(path, std::ios::binary) << EncodeTensorFile(tensors);
  EXPECT_EQ(LoadModel(path)->width(), 2);
}

TEST(LearnedExtractor, OneKeypointPerWindowWithNormalisedDescriptors) {
  const fs::path path = fs::temp_directory_path() / "vtrb_model_extractor.pt";
  UNet network = TrainedLookingNetwork(4);
  SaveModel(network, path);
  const auto extractor = MakeFeatureExtractor({.kind = "learned", .model = path});
  EXPECT_EQ(extractor->name(), "learned");
  robot::RgbImage image(128, 96);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = (i * 37) % 251;
  const Features features = extractor->Extract(image);
  ASSERT_EQ(features.size(), 8u * 6u);
  EXPECT_EQ(features.descriptors.cols, 124);
  EXPECT_EQ(features.descriptors.type(), CV_32F);
  for (std::size_t i = 0; i < features.size(); ++i) {
    // Inside its own window.
    const int window_u = static_cast<int>(i % 8) * 16, window_v = static_cast<int>(i / 8) * 16;
    EXPECT_GE(features.keypoints[i].x(), window_u - 0.5f);
    EXPECT_LE(features.keypoints[i].x(), window_u + 15.5f);
    EXPECT_GE(features.keypoints[i].y(), window_v - 0.5f);
    EXPECT_LE(features.keypoints[i].y(), window_v + 15.5f);
    EXPECT_NEAR(cv::norm(features.descriptors.row(static_cast<int>(i))), 1.0, 1e-3);
  }
  // The descriptor field samples the same descriptors at the keypoints, and others elsewhere.
  ASSERT_TRUE(features.field);
  EXPECT_EQ(features.field->image_size(), cv::Size(128, 96));
  EXPECT_LT(cv::norm(features.field->At(features.keypoints, 0), features.descriptors, cv::NORM_INF),
            1e-5);
  const cv::Mat shifted =
      features.field->At({features.keypoints[9] + Eigen::Vector2f(3.0f, 0.0f)}, 0);
  EXPECT_NEAR(cv::norm(shifted), 1.0, 1e-3);
  EXPECT_GT(cv::norm(shifted, features.descriptors.row(9), cv::NORM_INF), 1e-3);
  // Fewer features asked for: the best-scored ones.
  const auto few = MakeFeatureExtractor({.kind = "learned", .max_features = 10, .model = path});
  const Features best = few->Extract(image);
  ASSERT_EQ(best.size(), 10u);
  float lowest_kept = 1.0f;
  for (float s : best.scores) lowest_kept = std::min(lowest_kept, s);
  int above = 0;
  for (float s : features.scores) above += s > lowest_kept;
  EXPECT_LE(above, 9);

  robot::RgbImage odd(100, 96);
  EXPECT_THROW(extractor->Extract(odd), InputError);
}

TEST(LearnedExtractor, WhiteBalanceTakesATintOutBeforeTheNetwork) {
  const fs::path path = fs::temp_directory_path() / "vtrb_model_white_balance.pt";
  UNet network = TrainedLookingNetwork(4);
  SaveModel(network, path);
  // One texture seen grey (each channel 0.93 t) and through a blue tint (0.6 t, 0.9 t, 1.3 t).
  robot::RgbImage grey(128, 96), tinted(128, 96);
  const double tint[3] = {0.6, 0.9, 1.3};
  for (int i = 0; i < 128 * 96; ++i) {
    const double t = 40.0 + (i * 37 % 251) * 120.0 / 250.0;  // 40 to 160
    for (int c = 0; c < 3; ++c) {
      grey.pixels[3 * i + c] = static_cast<unsigned char>(std::lround(t * (2.8 / 3.0)));
      tinted.pixels[3 * i + c] = static_cast<unsigned char>(std::lround(t * tint[c]));
    }
  }
  const auto plain = MakeFeatureExtractor({.kind = "learned", .model = path});
  const auto balanced =
      MakeFeatureExtractor({.kind = "learned", .model = path, .learned = {.white_balance = true}});
  const Features reference = plain->Extract(grey);
  // The largest keypoint shift and descriptor difference from the grey image's features.
  const auto distance = [&](const Features& f) {
    EXPECT_EQ(f.size(), reference.size());
    double shift = 0.0;
    for (std::size_t i = 0; i < std::min(f.size(), reference.size()); ++i) {
      shift = std::max<double>(shift, (f.keypoints[i] - reference.keypoints[i]).norm());
    }
    return std::pair{shift, cv::norm(f.descriptors, reference.descriptors, cv::NORM_INF)};
  };
  const auto [balanced_shift, balanced_difference] = distance(balanced->Extract(tinted));
  const double tinted_difference = distance(plain->Extract(tinted)).second;
  // Balanced, the tinted image gives the grey image's features up to its 8-bit rounding; without
  // the balance the tint moves them.
  EXPECT_LT(balanced_shift, 0.01);
  EXPECT_LT(balanced_difference, 0.01);
  EXPECT_GT(tinted_difference, 10.0 * balanced_difference);
  // A grey image is left as it is.
  const auto [grey_shift, grey_difference] = distance(balanced->Extract(grey));
  EXPECT_LT(grey_shift, 1e-4);
  EXPECT_LT(grey_difference, 1e-4);
}

TEST(LearnedExtractor, AHalfSizeModelPutsKeypointsInTheFullImagesPixels) {
  const fs::path path = fs::temp_directory_path() / "vtrb_model_half.pt";
  UNet network = HalfSizeNetwork();
  SaveModel(network, path);
  EXPECT_EQ(LoadModel(path)->input_divisor(), 2);
  const auto extractor = MakeFeatureExtractor({.kind = "learned", .model = path});
  const Features features = extractor->Extract(PatternImage());
  ASSERT_EQ(features.size(), 4u * 3u);  // one per 32x32 window of the full image
  ExpectEachKeypointInItsWindow(features, 32, 4);
  // The field takes the full image's pixels too.
  ASSERT_TRUE(features.field);
  EXPECT_EQ(features.field->image_size(), cv::Size(128, 96));
  EXPECT_LT(cv::norm(features.field->At(features.keypoints, 0), features.descriptors, cv::NORM_INF),
            1e-5);
  // The two finest levels only (4 + 8 channels at width 4): the ZNCC of those channels of the
  // full descriptors.
  const cv::Mat fine = features.field->At(features.keypoints, 2);
  ASSERT_EQ(fine.cols, 12);
  for (int i = 0; i < fine.rows; ++i) {
    cv::Mat head = features.descriptors.row(i).colRange(0, 12).clone();
    head -= cv::mean(head)[0];
    head /= cv::norm(head);
    EXPECT_NEAR(fine.row(i).dot(head), 1.0, 1e-4) << i;
  }
  // Sides must be multiples of 32 for this model.
  EXPECT_THROW(extractor->Extract(robot::RgbImage(112, 96)), InputError);
}

TEST(LearnedExtractor, AHalfSizeModelRunOnTheFullImageGivesOneKeypointPer16x16Window) {
  const fs::path path = fs::temp_directory_path() / "vtrb_model_half_on_full.pt";
  UNet network = HalfSizeNetwork();
  SaveModel(network, path);
  const auto extractor =
      MakeFeatureExtractor({.kind = "learned", .model = path, .learned = {.input_divisor = 1}});
  const robot::RgbImage image = PatternImage();
  const Features features = extractor->Extract(image);
  ASSERT_EQ(features.size(), 8u * 6u);
  ExpectEachKeypointInItsWindow(features, 16, 8);
  // The network's own output on the full image, unshrunk: the same descriptors.
  torch::NoGradGuard no_grad;
  const NetworkOutput out = network->forward(ImageTensor(image.pixels.data(), 128, 96));
  const torch::Tensor keypoints = WindowKeypoints(out.keypoint_logits);
  EXPECT_NEAR(keypoints[0][9][0].item<float>(), features.keypoints[9].x(), 1e-4);
  EXPECT_NEAR(keypoints[0][9][1].item<float>(), features.keypoints[9].y(), 1e-4);
  ASSERT_TRUE(features.field);
  EXPECT_EQ(features.field->image_size(), cv::Size(128, 96));
  EXPECT_LT(cv::norm(features.field->At(features.keypoints, 0), features.descriptors, cv::NORM_INF),
            1e-5);
  // Sides that are multiples of 16 now do; a divisor other than 0, 1 or 2 is refused.
  EXPECT_EQ(extractor->Extract(robot::RgbImage(112, 96)).size(), 7u * 6u);
  try {
    MakeFeatureExtractor({.kind = "learned", .model = path, .learned = {.input_divisor = 3}});
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("learned_input_divisor"), std::string::npos);
  }
}

TEST(LearnedExtractor, ASmallerKeypointWindowGivesMoreKeypointsAndKeepsTheBestScored) {
  const fs::path path = fs::temp_directory_path() / "vtrb_model_half_window.pt";
  UNet network = HalfSizeNetwork();
  SaveModel(network, path);
  const robot::RgbImage image = PatternImage();
  // On the full image, 8x8 windows: 16 x 12 keypoints, each in its window.
  const auto all =
      MakeFeatureExtractor(
          {.kind = "learned", .model = path, .learned = {.input_divisor = 1, .keypoint_window = 8}})
          ->Extract(image);
  ASSERT_EQ(all.size(), 16u * 12u);
  ExpectEachKeypointInItsWindow(all, 8, 16);
  EXPECT_LT(cv::norm(all.field->At(all.keypoints, 0), all.descriptors, cv::NORM_INF), 1e-5);
  // At the model's half size, 8x8 windows of the network are 16x16 of the image.
  const auto half =
      MakeFeatureExtractor({.kind = "learned", .model = path, .learned = {.keypoint_window = 8}})
          ->Extract(image);
  ASSERT_EQ(half.size(), 8u * 6u);
  ExpectEachKeypointInItsWindow(half, 16, 8);
  // With a budget of 50, the 50 best-scored of the 192, in window order.
  const auto best = MakeFeatureExtractor({.kind = "learned",
                                          .max_features = 50,
                                          .model = path,
                                          .learned = {.input_divisor = 1, .keypoint_window = 8}})
                        ->Extract(image);
  ASSERT_EQ(best.size(), 50u);
  std::vector<float> scores = all.scores;
  std::nth_element(scores.begin(), scores.begin() + 49, scores.end(), std::greater<>());
  const auto window_of = [](const Eigen::Vector2f& uv) {
    return static_cast<int>(uv.y()) / 8 * 16 + static_cast<int>(uv.x()) / 8;
  };
  for (std::size_t i = 0; i < best.size(); ++i) {
    EXPECT_GE(best.scores[i], scores[49]) << i;
    if (i > 0) {
      EXPECT_GT(window_of(best.keypoints[i]), window_of(best.keypoints[i - 1])) << i;
    }
  }
  try {
    MakeFeatureExtractor({.kind = "learned", .model = path, .learned = {.keypoint_window = 12}});
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("learned_keypoint_window"), std::string::npos);
  }
}

TEST(LearnedExtractor, AMaskKeepsTheBestScoredKeypointsInsideIt) {
  const fs::path path = fs::temp_directory_path() / "vtrb_model_half_mask.pt";
  UNet network = HalfSizeNetwork();
  SaveModel(network, path);
  const robot::RgbImage image = PatternImage();
  const FeatureExtractorConfig config{.kind = "learned",
                                      .max_features = 50,
                                      .model = path,
                                      .learned = {.input_divisor = 1, .keypoint_window = 8}};
  const auto extractor = MakeFeatureExtractor(config);
  auto unlimited = config;
  unlimited.max_features = 1000;
  const Features all = MakeFeatureExtractor(unlimited)->Extract(image);
  ASSERT_EQ(all.size(), 16u * 12u);

  // The right half only: the 50 best-scored of the 96 keypoints there.
  cv::Mat mask(96, 128, CV_8UC1, cv::Scalar(0));
  mask.colRange(64, 128).setTo(255);
  const Features masked = extractor->Extract(image, mask);
  ASSERT_EQ(masked.size(), 50u);
  ASSERT_EQ(masked.descriptors.rows, 50);
  std::vector<float> right;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all.keypoints[i].x() >= 64) right.push_back(all.scores[i]);
  }
  ASSERT_EQ(right.size(), 96u);
  std::nth_element(right.begin(), right.begin() + 49, right.end(), std::greater<>());
  for (std::size_t i = 0; i < masked.size(); ++i) {
    EXPECT_GE(masked.keypoints[i].x(), 64.0f) << i;
    EXPECT_GE(masked.scores[i], right[49]) << i;
  }
  EXPECT_LT(cv::norm(masked.field->At(masked.keypoints, 0), masked.descriptors, cv::NORM_INF),
            1e-5);

  // Nothing allowed: no keypoints, descriptors of the model's width, the field still there.
  const Features none = extractor->Extract(image, cv::Mat(96, 128, CV_8UC1, cv::Scalar(0)));
  EXPECT_EQ(none.size(), 0u);
  EXPECT_EQ(none.descriptors.rows, 0);
  EXPECT_EQ(none.descriptors.cols, all.descriptors.cols);
  EXPECT_TRUE(none.field);
  EXPECT_THROW(extractor->Extract(image, cv::Mat(96, 64, CV_8UC1, cv::Scalar(255))), InputError);
}

}  // namespace
}  // namespace vtrb::localization::learned
