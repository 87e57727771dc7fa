#pragma once

#include <stdexcept>
#include <string>

namespace vtrb {

/// Thrown at the boundaries (config files, world descriptions, model and map files, CLI values)
/// when the input is bad. The message is one line that names the file, the line and the field where
/// there is one: control characters that came with the input (a key or value quoted from a file)
/// are written as escapes (\n, \t, \xNN). The CLI maps it to exit code 2; anything else that
/// escapes is an internal error (exit code 1).
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(OneLine(message)) {}

  /// `text` with its control characters (and DEL) escaped.
  static std::string OneLine(const std::string& text) {
    static constexpr char kHex[] = "0123456789abcdef";
    std::string out;
    out.reserve(text.size());
    for (const char c : text) {
      const auto byte = static_cast<unsigned char>(c);
      if (c == '\n') {
        out += "\\n";
      } else if (c == '\t') {
        out += "\\t";
      } else if (byte < 0x20 || byte == 0x7f) {
        out += {'\\', 'x', kHex[byte >> 4], kHex[byte & 15]};
      } else {
        out += c;
      }
    }
    return out;
  }
};

}  // namespace vtrb
