#pragma once
// The vocabulary of a component's Config, without any file format: a Config lists its fields
// once, in a member
//
//   template <typename Archive>
//   void Serialize(Archive* a) {
//     a->Visit(VTRB_NVP(lateral_weight));
//     a->Visit(VTRB_NVP(speed));  // a nested Config
//   }
//
// and checks its ranges in `void Validate() const`, throwing FieldError. The archives of
// config/yaml_archive.h read, write and validate any such Config; components need no YAML.

#include <string>
#include <utility>

#include "robot/util/input_error.h"

namespace vtrb {

/// A field's name (its key in a config file) and where its value lives.
template <typename T>
struct NameValue {
  const char* name;
  T* value;
};

template <typename T>
NameValue<T> MakeNameValue(const char* name, T* value) {
  return {name, value};
}

/// A field of a Config whose value is out of range. `field` is its key, dotted for a nested
/// Config's ("speed.max_speed_mps"); `allowed` says what is allowed. The archive that read the
/// Config adds the file and line.
class FieldError : public InputError {
 public:
  FieldError(std::string field, std::string allowed)
      : InputError("field '" + field + "' must be " + allowed),
        field_(std::move(field)),
        allowed_(std::move(allowed)) {}

  const std::string& field() const { return field_; }
  const std::string& allowed() const { return allowed_; }

 private:
  std::string field_;
  std::string allowed_;
};

/// Throws FieldError(field, allowed) unless `ok`.
inline void CheckField(bool ok, const char* field, const char* allowed) {
  if (!ok) throw FieldError(field, allowed);
}
inline void CheckField(bool ok, const std::string& field, const std::string& allowed) {
  if (!ok) throw FieldError(field, allowed);
}

/// Runs a nested Config's Validate() and names its fields under `prefix` ("speed").
template <typename Config>
void ValidateNested(const Config& nested, const std::string& prefix) {
  try {
    nested.Validate();
  } catch (const FieldError& e) {
    throw FieldError(prefix + "." + e.field(), e.allowed());
  }
}

}  // namespace vtrb

/// The name-value pair of a Config's field, named as written: `a->Visit(VTRB_NVP(width))`.
#define VTRB_NVP(field) ::vtrb::MakeNameValue(#field, &(field))
