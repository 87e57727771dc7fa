// `vtrbench report` on a real (tiny) run plus an offline comparison: the HTML holds every section
// with its figures embedded and nothing fetched from elsewhere; headless Chromium loads it without
// errors and shows every image.

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "tests/fresh_dir.h"
#include "tests/scenarios/shell.h"

namespace {

using vtrb::testing::ReadFile;
using vtrb::testing::Result;
using vtrb::testing::Shell;

namespace fs = std::filesystem;

/// The left camera images the run saved (each repeat_N/left_M.png).
int SavedImages(const fs::path& run) {
  int n = 0;
  for (const auto& entry : fs::recursive_directory_iterator(run)) {
    const std::string name = entry.path().filename().string();
    n += name.rfind("left_", 0) == 0 && entry.path().extension() == ".png" ? 1 : 0;
  }
  return n;
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

/// A tiny run (3 m of the proving ground, two repeats) and a comparison beside it, made once.
class ReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Per process: ctest runs each test in its own process, possibly two at a time.
    dir_ = vtrb::testing::FreshDir("report_" + std::to_string(::getpid()));
    std::ofstream(dir_ / "tiny.yaml") << R"(name: tiny_report
world: proving_ground
teach: "2021-08-03 12:00"
repeats: {datetimes: ["2021-08-03 12:00", "2021-08-03 18:00"]}
route: {from_m: 0, length_m: 3}
camera_rate_hz: 5
images_per_repeat: 2
)";
    const Result run =
        Shell(std::string("env -u DISPLAY ") + VTRB_CLI_PATH + " run " +
              (dir_ / "tiny.yaml").string() + " --out " + (dir_ / "out").string() + " 2>&1");
    run_ = run;  // checked by SetUp: a failure here would count as a skip
    if (run.exit_code != 0) return;
    std::ofstream(dir_ / "out" / "compare.json") << R"({"scene": "proving_ground", "features": {
      "orb": {"teach": ["12:00"], "repeat": ["03:00", "12:00"], "median_inliers": [[0, 140]],
              "success_rate": [[0.05, 1.0]]}}})";
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  void SetUp() override { ASSERT_EQ(run_.exit_code, 0) << run_.output; }
  static fs::path dir_;
  static Result run_;
};
fs::path ReportTest::dir_;
Result ReportTest::run_;

TEST_F(ReportTest, HtmlHoldsEverySectionWithEmbeddedFiguresAndThePngs) {
  const fs::path out = dir_ / "out";
  const Result r = Shell(std::string(VTRB_CLI_PATH) + " report " + out.string() + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string html = ReadFile(out / "report.html");
  for (const char* section :
       {"Localization inliers per repeat time", "Path-tracking error", "<h2>Map</h2>",
        "Localization failures", "id='failure-table'", "Camera images per repeat time",
        "Offline feature comparison", "Every repeat"}) {
    EXPECT_NE(html.find(section), std::string::npos) << section;
  }
  // Figures: inliers, error, map, conditions; a thumbnail per saved image.
  EXPECT_EQ(Count(html, "src='data:image/png;base64,"), 4);
  EXPECT_GE(SavedImages(out), 4);
  EXPECT_EQ(Count(html, "src='data:image/jpeg;base64,"), SavedImages(out));
  EXPECT_EQ(Count(html, "http://") + Count(html, "https://"), 0);
  // The comparison's cells are coloured: red for 5%, green for 100%.
  EXPECT_TRUE(std::regex_search(html, std::regex("background:#(a|b|c|d)[0-9a-f]{5}'>0<br>")))
      << "low success rate not red";
  EXPECT_TRUE(std::regex_search(html, std::regex("background:#[0-4][0-9a-f]{5}'>140<br>")))
      << "full success rate not green";
  // Every repeat's row shows its wrong localizations and how many were taken, from the summary.
  EXPECT_NE(html.find("<th>wrong localizations (taken)</th>"), std::string::npos);
  std::ifstream summary_file(out / "summary.json");
  // Held in a variable: a range-for over a member of the temporary would outlive it.
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  for (const auto& repeat : summary.at("repeats")) {
    const std::string cell =
        "<td>" + std::to_string(repeat.at("wrong_localizations").get<int>()) + " (" +
        std::to_string(repeat.at("wrong_localizations_taken").get<int>()) + ")</td>";
    EXPECT_NE(html.find(cell), std::string::npos) << cell;
  }
  for (const char* png : {"inliers_0.png", "error_0.png", "map.png", "conditions_0.png"}) {
    EXPECT_GT(fs::file_size(out / "report" / png), 5000u) << png;
  }
  // No temporary files left behind.
  for (const auto& entry : fs::directory_iterator(out / "report")) {
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }

  // --out in a folder that does not exist yet: the folder is made.
  const fs::path elsewhere = dir_ / "elsewhere" / "new" / "tiny.html";
  const Result moved = Shell(std::string(VTRB_CLI_PATH) + " report " + out.string() + " --out " +
                             elsewhere.string() + " 2>&1");
  ASSERT_EQ(moved.exit_code, 0) << moved.output;
  EXPECT_NE(ReadFile(elsewhere).find("Path-tracking error"), std::string::npos);
}

TEST_F(ReportTest, HeadlessChromiumLoadsItWithoutErrorsAndShowsEveryImage) {
  const fs::path chromium = "/usr/bin/chromium";
  if (!fs::exists(chromium)) GTEST_SKIP() << "chromium is not installed (tools/setup.sh)";
  const fs::path out = dir_ / "out";
  fs::path html = out / "report.html";
  if (!fs::exists(html)) {
    ASSERT_EQ(Shell(std::string(VTRB_CLI_PATH) + " report " + out.string() + " 2>&1").exit_code, 0);
  }
  const Result dom = Shell(chromium.string() +
                           " --headless --no-sandbox --disable-gpu --no-first-run "
                           "--virtual-time-budget=10000 --user-data-dir=" +
                           (dir_ / "chromium").string() + " --dump-dom file://" +
                           fs::absolute(html).string() + " 2>/dev/null");
  ASSERT_EQ(dom.exit_code, 0);
  EXPECT_NE(dom.output.find("data-report-loaded=\"yes\""), std::string::npos)
      << dom.output.substr(0, 500);
  EXPECT_NE(dom.output.find("data-images-broken=\"0\""), std::string::npos);
  const std::string shown = "data-images-shown=\"" + std::to_string(4 + SavedImages(out)) + "\"";
  EXPECT_NE(dom.output.find(shown), std::string::npos) << shown;
  EXPECT_EQ(dom.output.find("data-errors="), std::string::npos);
}

}  // namespace
