#include "config/yaml_archive.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "config/yaml_reader.h"

namespace vtrb::config {
namespace {

struct Inner {
  double gain = 0.5;
  int steps = 10;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(VTRB_NVP(gain));
    a->Visit(VTRB_NVP(steps));
  }
  void Validate() const { CheckField(steps >= 1, "steps", ">= 1"); }
  bool operator==(const Inner&) const = default;
};

struct Outer {
  std::string name = "default";
  bool flag = false;
  std::uint64_t seed = 7;
  double scale = 0.1;
  std::array<double, 3> offset{0.0, 0.5, -1.0};
  std::vector<int> ids;
  std::optional<double> fog;
  Inner inner;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(VTRB_NVP(name));
    a->Visit(VTRB_NVP(flag));
    a->Visit(VTRB_NVP(seed));
    a->Visit(VTRB_NVP(scale));
    a->Visit(VTRB_NVP(offset));
    a->Visit(VTRB_NVP(ids));
    a->Visit(VTRB_NVP(fog));
    a->Visit(VTRB_NVP(inner));
  }
  void Validate() const {
    CheckField(scale > 0.0, "scale", "> 0");
    // A check across fields names the nested one.
    CheckField(inner.gain <= scale * 100.0, "inner.gain", "at most 100 times scale");
  }
  bool operator==(const Outer&) const = default;
};

Outer ReadText(const std::string& text, Outer start = {}) {
  yaml::MapReader map(YAML::Load(text), "f.yaml", "");
  Read(map, start);
  return start;
}

std::string ErrorOf(const std::string& text) {
  try {
    ReadText(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlArchive, AnEmptyDocumentKeepsTheDefaults) {
  EXPECT_EQ(ReadText(""), Outer{});
  EXPECT_EQ(ReadText("{}"), Outer{});
  EXPECT_EQ(ReadText("inner: {}"), Outer{});
}

TEST(YamlArchive, GivenKeysReplaceTheirFieldsOnly) {
  const Outer read = ReadText("scale: 2.5\ninner: {steps: 3}\nfog: 0.02\nids: [4, 5]\n");
  Outer expected;
  expected.scale = 2.5;
  expected.inner.steps = 3;
  expected.fog = 0.02;
  expected.ids = {4, 5};
  EXPECT_EQ(read, expected);
}

TEST(YamlArchive, WriteThenReadGivesTheSameConfig) {
  Outer odd;
  odd.name = "a: \"b\"\\ c\nd\te\x01";
  odd.flag = true;
  odd.seed = std::numeric_limits<std::uint64_t>::max();
  odd.scale = 0.1 + 0.2;  // not the shortest decimal of 0.3
  odd.offset = {1e-300, -0.0, 123456789.123456789};
  odd.ids = {-1, 0, 2147483647};
  odd.fog = 1.0 / 3.0;
  odd.inner = {.gain = 6.02214076e23 / 1e23, .steps = 1};
  const std::string text = Write(odd);
  EXPECT_EQ(ReadText(text), odd) << text;
  // Written from the defaults, every field is there; an empty optional is left out.
  const std::string defaults = Write(Outer{});
  EXPECT_EQ(defaults,
            "name: \"default\"\nflag: false\nseed: 7\nscale: 0.1\noffset: [0, 0.5, -1]\nids: []\n"
            "inner:\n  gain: 0.5\n  steps: 10\n");
  EXPECT_EQ(ReadText(defaults), Outer{});
  // Read over another Config, the fields written replace its values; the optional left out
  // keeps its value.
  Outer over = ReadText(defaults, odd);
  EXPECT_EQ(over.fog, odd.fog);
  over.fog.reset();
  EXPECT_EQ(over, Outer{});
}

TEST(YamlArchive, InfinitiesAndNanReadBack) {
  Outer odd;
  odd.offset = {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                0.0};
  odd.fog = std::numeric_limits<double>::quiet_NaN();
  const Outer read = ReadText(Write(odd));
  EXPECT_EQ(read.offset, odd.offset);
  ASSERT_TRUE(read.fog.has_value());
  EXPECT_TRUE(std::isnan(*read.fog));
}

TEST(YamlArchive, ErrorsNameTheFileLineAndField) {
  EXPECT_EQ(ErrorOf("scale: 1\nsclae: 2\n"), "f.yaml:2:1: unknown field 'sclae'");
  EXPECT_EQ(ErrorOf("inner:\n  steps: 2\n  gian: 1\n"), "f.yaml:3:3: unknown field 'inner.gian'");
  EXPECT_EQ(ErrorOf("flag: 3\n"), "f.yaml:1:7: field 'flag' must be true or false, got '3'");
  EXPECT_EQ(ErrorOf("offset: [1, 2]\n"), "f.yaml:1:9: field 'offset' must be a list of 3 values");
  // Validate()'s errors, at the value: of the nested Config, and across fields.
  EXPECT_EQ(ErrorOf("inner:\n  steps: 0\n"), "f.yaml:2:10: field 'inner.steps' must be >= 1");
  EXPECT_EQ(ErrorOf("scale: -1\n"), "f.yaml:1:8: field 'scale' must be > 0");
  EXPECT_EQ(ErrorOf("scale: 0.01\ninner: {gain: 2}\n"),
            "f.yaml:2:15: field 'inner.gain' must be at most 100 times scale");
  // A cross-field error on a field that is not given points at the deepest mapping given.
  EXPECT_EQ(ErrorOf("scale: 0.001\ninner: {steps: 2}\n"),
            "f.yaml:2:8: field 'inner.gain' must be at most 100 times scale");
}

TEST(YamlArchive, ReadChildReadsTheMappingUnderItsKeyOrKeepsTheValues) {
  const auto read_child = [](const std::string& text) {
    yaml::MapReader root(YAML::Load(text), "f.yaml", "");
    Inner inner{.gain = 2.0, .steps = 3};
    ReadChild(root, "inner", inner);
    return inner;
  };
  EXPECT_EQ(read_child("other: 1\n"), (Inner{.gain = 2.0, .steps = 3}));
  EXPECT_EQ(read_child("inner: {steps: 4}\n"), (Inner{.gain = 2.0, .steps = 4}));
  try {
    read_child("inner:\n  steps: 0\n");
    FAIL() << "steps 0 read";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "f.yaml:2:10: field 'inner.steps' must be >= 1");
  }
}

TEST(YamlArchive, QuotedEscapesWhatYamlNeeds) {
  EXPECT_EQ(YamlWriteArchive::Quoted("plain"), "\"plain\"");
  EXPECT_EQ(YamlWriteArchive::Quoted("q\"b\\"), "\"q\\\"b\\\\\"");
  EXPECT_EQ(YamlWriteArchive::Quoted("a\nb\x7f"), "\"a\\nb\\x7f\"");
}

}  // namespace
}  // namespace vtrb::config
