#include "robot/util/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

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

TEST(WriteFileAtomically, AFullDiskKeepsTheOldFileAndLeavesNoTemporary) {
  // A child process limited to files of 64 bytes: the 1000-byte write fails part-way (EFBIG, as
  // a full disk fails with ENOSPC), the error names the file, the old file stays as it was and no
  // temporary is left.
  const auto dir = TempDir("full");
  WriteFileAtomically(dir / "a.txt", "the old, whole file");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{64, 64};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      WriteFileAtomically(dir / "a.txt", std::string(1000, 'x'));
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      ::_exit(what.find((dir / "a.txt").string()) != std::string::npos &&
                      what.find("write failed") != std::string::npos
                  ? 0
                  : 2);
    }
    ::_exit(1);  // no error: the limit was not hit
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: no error raised, 2: the error did not name the file";
  EXPECT_EQ(ReadFile(dir / "a.txt"), "the old, whole file");
  EXPECT_EQ(FileCount(dir), 1u);
}

/// This machine's name as temporary file names carry it.
std::string HostTag() {
  char name[256] = {};
  ::gethostname(name, sizeof(name) - 1);
  std::string tag = name;
  for (char& c : tag) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-') c = '_';
  }
  return tag;
}

TEST(WriteFileAtomically, ItsTemporaryNameCarriesTheHostAndProcess) {
  // Seen through a folder the file cannot be written into: the error names the temporary file.
  const auto dir = TempDir("names");
  WriteFileAtomically(dir / "a.txt", "x");
  const std::string expected = "a.txt.tmp." + HostTag() + "." + std::to_string(::getpid()) + ".";
  // The next write's temporary, made a folder, makes the open fail; its name is the expected one.
  for (int n = 0; n < 64; ++n) {
    std::filesystem::create_directories(dir / (expected + std::to_string(n)));
  }
  EXPECT_THROW(WriteFileAtomically(dir / "a.txt", "y"), std::runtime_error);
  EXPECT_EQ(ReadFile(dir / "a.txt"), "x");
}

TEST(RemoveStrayTemporaries, RemovesTheFilesOfDeadWritersOnThisMachineOnly) {
  const auto dir = TempDir("stray");
  std::filesystem::create_directories(dir / "repeat_0");
  // A writer that is gone: a process number above the system's largest.
  std::ifstream pid_max_file("/proc/sys/kernel/pid_max");
  long pid_max = 0;
  pid_max_file >> pid_max;
  ASSERT_GT(pid_max, 0);
  const std::string host = HostTag();
  const std::string dead = host + "." + std::to_string(pid_max + 1);
  const std::string alive = host + "." + std::to_string(::getpid());
  const std::string elsewhere = "other-machine." + std::to_string(pid_max + 1);
  for (const std::string& name : std::vector<std::string>{
           "summary.json.tmp." + dead + ".0", "model.pt.tmp." + dead + ".7",
           "repeat_0/frames.csv.tmp." + dead + ".12", "summary.json.tmp." + alive + ".3",
           "summary.json.tmp." + elsewhere + ".0", "notes.tmp.txt", "summary.json"}) {
    std::ofstream(dir / name) << "x";
  }
  EXPECT_EQ(RemoveStrayTemporaries(dir), 3);
  EXPECT_FALSE(std::filesystem::exists(dir / ("summary.json.tmp." + dead + ".0")));
  EXPECT_FALSE(std::filesystem::exists(dir / ("model.pt.tmp." + dead + ".7")));
  EXPECT_FALSE(std::filesystem::exists(dir / "repeat_0" / ("frames.csv.tmp." + dead + ".12")));
  // A live writer's temporary, another machine's, and files that only look alike, stay.
  EXPECT_TRUE(std::filesystem::exists(dir / ("summary.json.tmp." + alive + ".3")));
  EXPECT_TRUE(std::filesystem::exists(dir / ("summary.json.tmp." + elsewhere + ".0")));
  EXPECT_TRUE(std::filesystem::exists(dir / "notes.tmp.txt"));
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.json"));
  EXPECT_EQ(RemoveStrayTemporaries(dir / "no_such_folder"), 0);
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
