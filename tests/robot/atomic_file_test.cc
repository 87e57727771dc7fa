#include "robot/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tests/fresh_dir.h"
#include "tests/scenarios/shell.h"

namespace vtrb {

using vtrb::testing::ReadFile;
namespace {

std::filesystem::path TempDir(const std::string& name) {
  return vtrb::testing::FreshDir("atomic_" + name);
}

// The names in a folder, to see that no temporary file is left behind.
std::size_t FileCount(const std::filesystem::path& dir) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir), {}));
}

TEST(WriteFileAtomically, ReplacesTheFileAndLeavesNoTemporary) {
  const auto dir = TempDir("write");
  WriteFileAtomically(dir / "a.txt", "first");
  WriteFileAtomically(dir / "a.txt", "second, longer");
  EXPECT_EQ(ReadFile(dir / "a.txt"), "second, longer");
  EXPECT_EQ(FileCount(dir), 1u);
}

TEST(WriteFileAtomically, AMissingFolderIsAnErrorNamingThePath) {
  const auto path = TempDir("missing") / "no_such_folder" / "a.txt";
  try {
    WriteFileAtomically(path, "x");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

TEST(StreamedFile, FlushedBytesAreInThePartialFileAndCommitRenamesIt) {
  const auto dir = TempDir("streamed");
  StreamedFile file(dir / "frames.csv");
  EXPECT_EQ(file.partial_path(), dir / "frames.csv.partial");

  file << "t_s,x\n" << 0.5 << "," << 3 << "\n";
  file.Flush();
  EXPECT_EQ(ReadFile(dir / "frames.csv.partial"), "t_s,x\n0.5,3\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "frames.csv"));

  file << 1.0 / 3.0 << ",-2\n";
  file.Commit();
  // Formatted as a default std::ostream formats.
  std::ostringstream expected;
  expected << "t_s,x\n" << 0.5 << "," << 3 << "\n" << 1.0 / 3.0 << ",-2\n";
  EXPECT_EQ(ReadFile(dir / "frames.csv"), expected.str());
  EXPECT_FALSE(std::filesystem::exists(dir / "frames.csv.partial"));
  EXPECT_THROW(file.Flush(), std::logic_error);
}

TEST(StreamedFile, WithoutCommitThePartialFileStaysAndTheFinalNameIsNotTaken) {
  const auto dir = TempDir("abandoned");
  WriteFileAtomically(dir / "frames.csv", "an older run\n");
  {
    StreamedFile file(dir / "frames.csv");
    file << "row 1\n";
    file.Flush();
    file << "row 2, never flushed by hand\n";
  }
  EXPECT_EQ(ReadFile(dir / "frames.csv"), "an older run\n");
  const std::string partial = ReadFile(dir / "frames.csv.partial");
  EXPECT_EQ(partial.substr(0, 6), "row 1\n");
}

TEST(StreamedFile, OpeningInAMissingFolderIsAnErrorNamingThePartialFile) {
  const auto path = TempDir("streamed_missing") / "no_such_folder" / "frames.csv";
  try {
    StreamedFile file(path);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ".partial"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vtrb
