#include "config/yaml_reader.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace vtrb::yaml {
namespace {

/// The message of the InputError that reading every key of `text`'s root mapping (and of its
/// `inner` mapping, when there is one) raises; "" when there is none.
std::string ErrorOf(const std::string& text) {
  try {
    MapReader root(YAML::Load(text), "f.yaml", "");
    int value = 0;
    root.Optional("a", value);
    root.Optional("b", value);
    MapReader inner = root.Child("inner");
    inner.Optional("c", value);
    inner.Finish();
    root.Finish();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MapReader, ReadsKeysGivenOnce) { EXPECT_EQ(ErrorOf("a: 1\nb: 2\ninner: {c: 3}\n"), ""); }

TEST(MapReader, AKeyGivenTwiceIsAnErrorNamingBothLines) {
  EXPECT_EQ(ErrorOf("a: 1\nb: 2\na: 3\n"),
            "f.yaml:3:1: field 'a' is given twice (first at line 1)");
  EXPECT_EQ(ErrorOf("a: 1\ninner:\n  c: 1\n  c: 2\n"),
            "f.yaml:4:3: field 'inner.c' is given twice (first at line 3)");
  // Even a key the reader would never read.
  EXPECT_EQ(ErrorOf("a: 1\nzz: 1\nzz: 2\n"),
            "f.yaml:3:1: field 'zz' is given twice (first at line 2)");
}

TEST(MapReader, AKeyThatIsNoStringIsAnInputError) {
  EXPECT_EQ(ErrorOf("a: 1\n[1, 2]: 3\n"),
            "f.yaml:2:1: the document has a key that is not a string");
  EXPECT_EQ(ErrorOf("inner:\n  {x: 1}: 2\n"),
            "f.yaml:2:3: field 'inner' has a key that is not a string");
}

TEST(LoadFile, ASyntaxErrorQuotingAControlCharacterIsStillOneLine) {
  // yaml-cpp quotes the bad escape's character in its message: here a control character.
  const auto file = std::filesystem::temp_directory_path() / "vtrb_yaml_escape.yaml";
  std::ofstream(file) << "name: \"a\\\x01\"\n";
  try {
    LoadFile(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const char c : what) EXPECT_GE(static_cast<unsigned char>(c), 0x20) << what;
    EXPECT_NE(what.find(file.string() + ":1:"), std::string::npos) << what;
    EXPECT_NE(what.find("\\x01"), std::string::npos) << what;  // the character, escaped
  }
}

TEST(MapReader, AKeyWithALineBreakIsNamedOnOneLine) {
  EXPECT_EQ(ErrorOf("a: 1\n\"z\\nz\": 2\n"), "f.yaml:2:1: unknown field 'z\\nz'");
}

TEST(MapReader, SeedsAreWholeUnsigned64BitIntegers) {
  const auto read = [](const std::string& text) {
    MapReader root(YAML::Load(text), "f.yaml", "");
    std::uint64_t seed = 1;
    root.Optional("seed", seed);
    return seed;
  };
  EXPECT_EQ(read("seed: 0"), 0u);
  EXPECT_EQ(read("seed: 4294967296"), 4294967296u);  // beyond 31 and 32 bits
  EXPECT_EQ(read("seed: 18446744073709551615"), 18446744073709551615u);
  for (const char* bad : {"seed: -1", "seed: 18446744073709551616", "seed: 1.5"}) {
    try {
      read(bad);
      ADD_FAILURE() << bad << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(
          std::string(e.what()).find("f.yaml:1:7: field 'seed' must be a non-negative integer"),
          std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace vtrb::yaml
