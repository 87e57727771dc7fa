#pragma once
// Reading, writing and validating a component's Config through its Serialize visitor
// (robot/util/name_value.h). One list of fields per Config serves all three:
//
//   yaml::MapReader map(yaml::LoadFile(file), file.string(), "");
//   config::Read(map, tracker);            // absent keys keep their values; unknown keys, wrong
//                                          // types and Validate()'s FieldError name file:line
//   std::string text = config::Write(tracker);  // every field, reads back to an equal Config

#include <charconv>
#include <cmath>
#include <concepts>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

#include "config/yaml_reader.h"
#include "robot/util/name_value.h"

namespace vtrb::config {
namespace detail {

/// An archive that visits nothing: only to test for a Serialize member.
struct ProbeArchive {
  template <typename T>
  void Visit(const NameValue<T>&) {}
};

template <typename T>
struct IsOptional : std::false_type {};
template <typename T>
struct IsOptional<std::optional<T>> : std::true_type {};
/// The sequences the reader reads (yaml::detail's traits): std::array and std::vector.
template <typename T>
inline constexpr bool kIsSequence =
    yaml::detail::IsStdArray<T>::value || yaml::detail::IsStdVector<T>::value;

}  // namespace detail

/// A Config with a Serialize(Archive*) member.
template <typename T>
concept Serializable = requires(T& config, detail::ProbeArchive* a) {
  config.Serialize(a);
};

/// An enum the archives read and write by name. Argument-dependent lookup finds, beside the
/// enum, `std::string_view EnumName(E)`, `bool EnumFromName(std::string_view, E&)` and
/// `std::string_view EnumNames(E)` (what is allowed, for errors: "hdr or mujoco").
template <typename T>
concept NamedEnum = std::is_enum_v<T> && requires(T value, std::string_view text) {
  { EnumName(value) } -> std::convertible_to<std::string_view>;
  { EnumFromName(text, value) } -> std::same_as<bool>;
  { EnumNames(value) } -> std::convertible_to<std::string_view>;
};

/// A Config with a Validate() const member that throws FieldError.
template <typename T>
concept Validatable = requires(const T& config) {
  config.Validate();
};

template <Serializable Config>
void Read(yaml::MapReader& map, Config& config);

/// Reads the fields a Config visits from one YAML mapping.
class YamlReadArchive {
 public:
  explicit YamlReadArchive(yaml::MapReader& map) : map_(map) {}

  template <typename T>
  void Visit(const NameValue<T>& field) {
    if constexpr (Serializable<T>) {
      yaml::MapReader child = map_.Child(field.name);
      Read(child, *field.value);
    } else if constexpr (detail::IsOptional<T>::value) {
      typename T::value_type value{};
      if (map_.Optional(field.name, value)) *field.value = value;
    } else if constexpr (NamedEnum<T>) {
      std::string name;
      if (map_.Optional(field.name, name)) {
        map_.Check(EnumFromName(name, *field.value), field.name,
                   std::string(EnumNames(*field.value)));
      }
    } else {
      map_.Optional(field.name, *field.value);
    }
  }

 private:
  yaml::MapReader& map_;
};

/// Reads `config`'s fields from `map`: the keys given replace the values, absent ones keep them.
/// Then rejects the keys it does not know and runs the Config's Validate(), naming the field that
/// it rejects at its place in the file.
template <Serializable Config>
void Read(yaml::MapReader& map, Config& config) {
  YamlReadArchive archive(map);
  config.Serialize(&archive);
  map.Finish();
  if constexpr (Validatable<Config>) {
    try {
      config.Validate();
    } catch (const FieldError& e) {
      map.Check(false, e.field(), e.allowed());
    }
  }
}

/// Reads `config`'s fields from `map` and validates them as Read does, but leaves `map`'s other
/// keys to its owner (no Finish): for a Config whose fields sit in the mapping of the Config
/// that holds it (whose Serialize calls `config.Serialize(a)`).
template <Serializable Config>
void ReadFields(yaml::MapReader& map, Config& config) {
  YamlReadArchive archive(map);
  config.Serialize(&archive);
  if constexpr (Validatable<Config>) {
    try {
      config.Validate();
    } catch (const FieldError& e) {
      map.Check(false, e.field(), e.allowed());
    }
  }
}

/// Reads the mapping under `key` of `parent` into `config`, as Read does; where `parent` has no
/// `key`, `config` keeps its values (and is still validated).
template <Serializable Config>
void ReadChild(yaml::MapReader& parent, const std::string& key, Config& config) {
  yaml::MapReader child = parent.Child(key);
  Read(child, config);
}

/// Writes the fields a Config visits as a YAML block mapping, every field with its value: numbers
/// in their shortest form that reads back exactly, strings double-quoted, nested Configs as nested
/// mappings, empty optionals left out.
class YamlWriteArchive {
 public:
  explicit YamlWriteArchive(int indent = 0) : indent_(indent) {}

  template <typename T>
  void Visit(const NameValue<T>& field) {
    const T& value = *field.value;
    if constexpr (Serializable<T>) {
      YamlWriteArchive nested(indent_ + 2);
      const_cast<T&>(value).Serialize(&nested);
      Key(field.name);
      out_ += nested.out_.empty() ? " {}\n" : "\n" + nested.out_;
    } else if constexpr (detail::IsOptional<T>::value) {
      if (value) {
        Key(field.name);
        out_ += " " + Scalar(*value) + "\n";
      }
    } else {
      Key(field.name);
      out_ += " " + Scalar(value) + "\n";
    }
  }

  const std::string& text() const { return out_; }

  /// One value as YAML text.
  template <typename T>
  static std::string Scalar(const T& value) {
    using V = std::remove_cv_t<T>;
    if constexpr (std::is_same_v<V, bool>) {
      return value ? "true" : "false";
    } else if constexpr (std::is_integral_v<V>) {
      return std::to_string(value);
    } else if constexpr (std::is_floating_point_v<V>) {
      if (std::isnan(value)) return ".nan";
      if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
      char text[64];
      const auto end = std::to_chars(text, text + sizeof(text), value).ptr;
      return std::string(text, end);
    } else if constexpr (NamedEnum<V>) {
      return std::string(EnumName(value));
    } else if constexpr (std::is_same_v<V, std::string>) {
      return Quoted(value);
    } else if constexpr (detail::kIsSequence<V>) {
      std::string text = "[";
      for (std::size_t i = 0; i < value.size(); ++i) {
        text += (i == 0 ? "" : ", ") + Scalar(value[i]);
      }
      return text + "]";
    } else {
      static_assert(sizeof(V) == 0, "a field type the YAML archive does not write");
    }
  }

  /// `text` as a YAML double-quoted scalar: quotes, backslashes and control characters escaped.
  static std::string Quoted(const std::string& text);

 private:
  void Key(const char* name) {
    out_ += std::string(static_cast<std::size_t>(indent_), ' ') + name + ":";
  }

  int indent_;
  std::string out_;
};

/// `config` as YAML text (see YamlWriteArchive); config::Read of it gives an equal Config.
template <Serializable Config>
std::string Write(const Config& config) {
  YamlWriteArchive archive;
  const_cast<Config&>(config).Serialize(&archive);
  return archive.text();
}

}  // namespace vtrb::config
