#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "robot/util/input_error.h"

namespace vtrb::yaml {

/// Where a YAML node came from, for error messages: "file:line:col".
std::string Where(const std::string& file, const YAML::Node& node);

/// Loads a YAML file. Throws vtrb::InputError ("file: cannot open" or "file:line:col: syntax
/// error").
YAML::Node LoadFile(const std::filesystem::path& file);

/// Reads one YAML mapping into typed fields. Every key must be read exactly once through this
/// object; `Finish()` rejects the keys that were not (unknown keys are errors). Wrong types and
/// values that `Check` rejects raise vtrb::InputError with "file:line:col: field 'path.key': what
/// is allowed".
class MapReader {
 public:
  /// `path` is the dotted name of this mapping inside the document ("" for the root).
  MapReader(YAML::Node node, std::string file, std::string path);

  /// Reads `key` into `out` if present; leaves `out` unchanged otherwise.
  template <typename T>
  bool Optional(const std::string& key, T& out);
  /// Reads `key` into `out`; an error if it is missing.
  template <typename T>
  void Required(const std::string& key, T& out);
  /// A nested mapping (empty when missing, if `required` is false).
  MapReader Child(const std::string& key, bool required = false);
  /// The elements of a sequence, each a mapping (empty when missing).
  std::vector<MapReader> ChildList(const std::string& key);

  /// Fails with the field's location unless `ok`; `allowed` says what is allowed. `key` may be
  /// dotted, for a field of a nested mapping.
  void Check(bool ok, const std::string& key, const std::string& allowed) const;
  /// Fails with this mapping's location.
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  /// Rejects keys that were never read.
  void Finish() const;

  const std::string& file() const { return file_; }
  bool Has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined(); }

 private:
  std::string FieldName(const std::string& key) const;
  YAML::Node Lookup(const std::string& key);
  template <typename T>
  T Convert(const YAML::Node& value, const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::set<std::string> read_keys_;
};

// ---------------------------------------------------------------------------------------------------
// Template definitions.

namespace detail {
template <typename T>
struct IsStdArray : std::false_type {};
template <typename T, std::size_t N>
struct IsStdArray<std::array<T, N>> : std::true_type {};
template <typename T>
struct IsStdVector : std::false_type {};
template <typename T>
struct IsStdVector<std::vector<T>> : std::true_type {};
template <typename T>
const char* TypeName() {
  if constexpr (std::is_same_v<T, bool>) return "true or false";
  if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>) return "a non-negative integer";
  if constexpr (std::is_integral_v<T>) return "an integer";
  if constexpr (std::is_floating_point_v<T>) return "a number";
  if constexpr (std::is_same_v<T, std::string>) return "a string";
  return "a value";
}
}  // namespace detail

template <typename T>
T MapReader::Convert(const YAML::Node& value, const std::string& key) const {
  if constexpr (detail::IsStdArray<T>::value) {
    T out{};
    if (!value.IsSequence() || value.size() != out.size()) {
      throw InputError(Where(file_, value) + ": field '" + FieldName(key) + "' must be a list of " +
                       std::to_string(out.size()) + " values");
    }
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i] = Convert<typename T::value_type>(value[i], key + "[" + std::to_string(i) + "]");
    }
    return out;
  } else if constexpr (detail::IsStdVector<T>::value) {
    if (!value.IsSequence()) {
      throw InputError(Where(file_, value) + ": field '" + FieldName(key) + "' must be a list");
    }
    T out;
    for (std::size_t i = 0; i < value.size(); ++i) {
      out.push_back(Convert<typename T::value_type>(value[i], key + "[" + std::to_string(i) + "]"));
    }
    return out;
  } else {
    if (!value.IsScalar()) {
      throw InputError(Where(file_, value) + ": field '" + FieldName(key) + "' must be " +
                       detail::TypeName<T>());
    }
    try {
      return value.as<T>();
    } catch (const YAML::Exception&) {
      throw InputError(Where(file_, value) + ": field '" + FieldName(key) + "' must be " +
                       detail::TypeName<T>() + ", got '" + value.Scalar() + "'");
    }
  }
}

template <typename T>
bool MapReader::Optional(const std::string& key, T& out) {
  const YAML::Node value = Lookup(key);
  if (!value.IsDefined() || value.IsNull()) return false;
  out = Convert<T>(value, key);
  return true;
}

template <typename T>
void MapReader::Required(const std::string& key, T& out) {
  if (!Optional(key, out)) Fail(key, "is required");
}

}  // namespace vtrb::yaml
