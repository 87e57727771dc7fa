#pragma once

#include <stdexcept>
#include <string>

namespace vtrb {

/// Thrown at the boundaries (config files, world descriptions, model and map files, CLI values)
/// when the input is bad. The message is one line that names the file, the line and the field where
/// there is one. The CLI maps it to exit code 2; anything else that escapes is an internal error
/// (exit code 1).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace vtrb
