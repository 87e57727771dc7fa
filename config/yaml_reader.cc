#include "config/yaml_reader.h"

#include <algorithm>
#include <fstream>
#include <map>

namespace vtrb::yaml {

std::string Where(const std::string& file, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return file;
  return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

YAML::Node LoadFile(const std::filesystem::path& file) {
  // Open explicitly so that a missing file and a syntax error read differently.
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open file");
  try {
    return YAML::Load(in);
  } catch (const YAML::ParserException& e) {
    throw InputError(file.string() + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
}

MapReader::MapReader(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    throw InputError(Where(file_, node_) + ": " +
                     (path_.empty() ? std::string("the document") : "field '" + path_ + "'") +
                     " must be a mapping of keys to values");
  }
  // Keys are plain strings, each given once (YAML forbids repeats; yaml-cpp keeps them all).
  if (!node_.IsMap()) return;
  std::map<std::string, YAML::Mark> seen;
  for (const auto& entry : node_) {
    if (!entry.first.IsScalar()) {
      throw InputError(Where(file_, entry.first) + ": " +
                       (path_.empty() ? std::string("the document") : "field '" + path_ + "'") +
                       " has a key that is not a string");
    }
    const std::string& key = entry.first.Scalar();
    const auto [first, inserted] = seen.emplace(key, entry.first.Mark());
    if (!inserted) {
      throw InputError(Where(file_, entry.first) + ": field '" + FieldName(key) +
                       "' is given twice (first at line " + std::to_string(first->second.line + 1) +
                       ")");
    }
  }
}

std::string MapReader::FieldName(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

YAML::Node MapReader::Lookup(const std::string& key) {
  read_keys_.insert(key);
  if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  return node_[key];
}

MapReader MapReader::Child(const std::string& key, bool required) {
  YAML::Node value = Lookup(key);
  if (!value.IsDefined() && required) Fail(key, "is required");
  return MapReader(value, file_, FieldName(key));
}

std::vector<MapReader> MapReader::ChildList(const std::string& key) {
  const YAML::Node value = Lookup(key);
  std::vector<MapReader> children;
  if (!value.IsDefined() || value.IsNull()) return children;
  if (!value.IsSequence()) {
    throw InputError(Where(file_, value) + ": field '" + FieldName(key) + "' must be a list");
  }
  for (std::size_t i = 0; i < value.size(); ++i) {
    children.emplace_back(value[i], file_, FieldName(key) + "[" + std::to_string(i) + "]");
  }
  return children;
}

void MapReader::Check(bool ok, const std::string& key, const std::string& allowed) const {
  if (ok) return;
  // The value's place, down the parts of a dotted key ("speed.max_speed_mps"); else the deepest
  // mapping on the way that is given.
  YAML::Node at;
  at.reset(node_);
  std::string where = Where(file_, node_);
  for (std::size_t begin = 0; begin <= key.size();) {
    const std::size_t end = std::min(key.find('.', begin), key.size());
    if (!at.IsMap()) break;
    // A const lookup inserts nothing; reset() rebinds the handle (assignment would write the
    // value into the document).
    const YAML::Node parent = at;
    at.reset(parent[key.substr(begin, end - begin)]);
    if (!at.IsDefined()) break;
    where = Where(file_, at);
    begin = end + 1;
  }
  throw InputError(where + ": field '" + FieldName(key) + "' must be " + allowed);
}

void MapReader::Fail(const std::string& key, const std::string& message) const {
  throw InputError(Where(file_, node_) + ": field '" + FieldName(key) + "' " + message);
}

void MapReader::Finish() const {
  if (!node_.IsMap()) return;
  for (const auto& entry : node_) {
    const std::string& key = entry.first.Scalar();
    if (!read_keys_.contains(key)) {
      throw InputError(Where(file_, entry.first) + ": unknown field '" + FieldName(key) + "'");
    }
  }
}

}  // namespace vtrb::yaml
