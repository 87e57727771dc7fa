#include "config/yaml_archive.h"

#include "robot/util/input_error.h"

namespace vtrb::config {

std::string YamlWriteArchive::Quoted(const std::string& text) {
  // Quotes and backslashes first; then the control characters, as one-line messages write them
  // (\n, \t, \xNN), which YAML's double-quoted style reads back.
  std::string escaped;
  escaped.reserve(text.size());
  for (const char c : text) {
    if (c == '"' || c == '\\') escaped += '\\';
    escaped += c;
  }
  return "\"" + InputError::OneLine(escaped) + "\"";
}

}  // namespace vtrb::config
