#pragma once

#include "robot/util/name_value.h"

namespace vtrb::localization {

/// Whether `divisor` is a learned input divisor: 0 (the model's own), 1 or 2 (the one range configs
/// check).
inline bool IsLearnedInputDivisor(int divisor) { return divisor >= 0 && divisor <= 2; }

/// Whether `window` is a learned keypoint window: 16 (the network's), 8, 4 or 2.
inline bool IsLearnedKeypointWindow(int window) {
  return window == 16 || window == 8 || window == 4 || window == 2;
}

/// The options of the learned extractor that scenarios, comparisons and `bench` set, by the
/// names learned_input_divisor, learned_keypoint_window and learned_white_balance (keys of the
/// file's top level: the Serialize visits them into the mapping of the Config that holds these).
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

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(MakeNameValue("learned_input_divisor", &input_divisor));
    a->Visit(MakeNameValue("learned_keypoint_window", &keypoint_window));
    a->Visit(MakeNameValue("learned_white_balance", &white_balance));
  }
  /// Throws vtrb::FieldError naming the field (by its key) when a value is out of range.
  void Validate() const {
    CheckField(IsLearnedInputDivisor(input_divisor), "learned_input_divisor",
               "0 (the model's), 1 or 2");
    CheckField(IsLearnedKeypointWindow(keypoint_window), "learned_keypoint_window",
               "16, 8, 4 or 2");
  }
};

}  // namespace vtrb::localization
