#pragma once

namespace vtrb::localization {

/// The options of the learned extractor that scenarios, comparisons and `bench` set, by the
/// names learned_input_divisor, learned_keypoint_window and learned_white_balance.
struct LearnedOptions {
  /// The network's input is the image divided by this, 1 or 2 (0: the model's own;
  /// LearnedExtractorConfig::input_divisor).
  int input_divisor = 0;
  /// The keypoint block's window in the network's pixels, 16, 8, 4 or 2
  /// (LearnedExtractorConfig::keypoint_window).
  int keypoint_window = 16;
  /// Grey-world white balance of the network's input (LearnedExtractorConfig::white_balance).
  bool white_balance = false;
  bool operator==(const LearnedOptions&) const = default;
};

}  // namespace vtrb::localization
