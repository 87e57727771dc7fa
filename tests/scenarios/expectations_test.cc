#include "scenarios/expectations.h"

#include <gtest/gtest.h>
#include <tinyxml2.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "robot/util/input_error.h"
#include "scenarios/runner.h"
#include "scenarios/scenario.h"

namespace vtrb::scenarios {
namespace {

Expectations Read(const std::string& text) {
  const YAML::Node node = YAML::Load(text);
  yaml::MapReader map(node, "e.yaml", "expectations");
  return ReadExpectations(map);
}

/// A repeat as summary.json writes it.
nlohmann::json Repeat(const std::string& label, const std::string& time, bool autonomous,
                      double rmse, int failures, int attempts, double median_inliers) {
  return {{"label", label},
          {"datetime", "2021-08-03T" + time},
          {"autonomous", autonomous},
          {"rmse_m", rmse},
          {"max_error_m", 3.0 * rmse},
          {"localization_failures", failures},
          {"localization_attempts", attempts},
          {"vo_distance_during_failures_m", 0.5 * failures},
          {"inliers", {{"min", 0}, {"q1", 0}, {"median", median_inliers}, {"q3", 0}, {"max", 0}}},
          {"wall_s", 12.5}};
}

constexpr const char* kFull = R"(
repeats:
  - name: every repeat
    autonomous: true
    max_rmse_m: 0.05
    max_error_m: 0.3
    max_failure_rate: 0.01
    max_vo_distance_during_failures_m: 2
    min_median_inliers: 50
  - name: night
    select: {from: "21:00", to: "04:00"}
    max_failure_rate: 0.05
  - name: noon only
    select: {labels: ["12:00"]}
    max_wall_s: 600
overall:
  max_mean_rmse_m: 0.04
  max_failure_rate: 0.02
  min_autonomous: 3
regression:
  rmse_m: {abs: 0.005}
  median_inliers: {rel: 0.1}
)";

TEST(Expectations, ReadsEveryBoundAndWritesThemBack) {
  const Expectations e = Read(kFull);
  ASSERT_EQ(e.repeats.size(), 3u);
  EXPECT_EQ(e.repeats[0].name, "every repeat");
  EXPECT_EQ(e.repeats[0].autonomous, true);
  EXPECT_EQ(e.repeats[0].max_rmse_m, 0.05);
  EXPECT_EQ(e.repeats[0].max_error_m, 0.3);
  EXPECT_EQ(e.repeats[0].max_failure_rate, 0.01);
  EXPECT_EQ(e.repeats[0].max_vo_distance_during_failures_m, 2.0);
  EXPECT_EQ(e.repeats[0].min_median_inliers, 50.0);
  EXPECT_FALSE(e.repeats[0].max_wall_s.has_value());  // off unless set
  EXPECT_EQ(e.repeats[1].select.from, "21:00");
  EXPECT_EQ(e.repeats[1].select.to, "04:00");
  EXPECT_FALSE(e.repeats[1].autonomous.has_value());
  EXPECT_EQ(e.repeats[2].select.labels, std::vector<std::string>{"12:00"});
  EXPECT_EQ(e.repeats[2].max_wall_s, 600.0);
  EXPECT_EQ(e.overall.max_mean_rmse_m, 0.04);
  EXPECT_EQ(e.overall.max_failure_rate, 0.02);
  EXPECT_EQ(e.overall.min_autonomous, 3);
  ASSERT_EQ(e.regression.size(), 2u);
  EXPECT_FALSE(e.regression.at("rmse_m").is_relative);
  EXPECT_EQ(e.regression.at("rmse_m").absolute, 0.005);
  EXPECT_TRUE(e.regression.at("median_inliers").is_relative);
  EXPECT_EQ(e.regression.at("median_inliers").relative, 0.1);

  // Written and read again: the same bounds, field by field.
  EXPECT_EQ(Read(ExpectationsYaml(e, 0)), e);
  EXPECT_EQ(ExpectationsYaml(Expectations{}, 2), "");
  // Names and labels with quotes and backslashes survive too.
  Expectations odd = e;
  odd.repeats[0].name = "say \"night\" \\ twice";
  odd.repeats[2].select.labels = {"a\"b"};
  EXPECT_EQ(Read(ExpectationsYaml(odd, 0)), odd);
}

TEST(Expectations, BadFieldsAreInputErrorsNamingFileLineAndField) {
  const auto message = [](const std::string& text) {
    try {
      Read(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("repeats:\n  - name: a\n    max_failure_rate: 2\n"),
            "e.yaml:3:23: field 'expectations.repeats[0].max_failure_rate' must be in [0, 1] "
            "(failures/attempts)");
  EXPECT_NE(message("repeats:\n  - name: a\n    select: {from: \"21:00\"}\n")
                .find("'expectations.repeats[0].select.from' must be given together with 'to'"),
            std::string::npos);
  EXPECT_NE(message("repeats:\n  - name: a\n    select: {from: \"25:00\", to: \"04:00\"}\n")
                .find("'expectations.repeats[0].select.from' must be a local time HH:MM"),
            std::string::npos);
  EXPECT_NE(message("repeats:\n  - max_rmse_m: 1\n")
                .find("'expectations.repeats[0].name' is "
                      "required"),
            std::string::npos);
  EXPECT_NE(message("repeats:\n  - name: a\n    max_rmse: 1\n")
                .find("unknown field 'expectations.repeats[0].max_rmse'"),
            std::string::npos);
  EXPECT_NE(
      message("overall: {min_autonomous: -1}\n").find("'expectations.overall.min_autonomous'"),
      std::string::npos);
  EXPECT_NE(message("regression: {rmse_m: {abs: 0.1, rel: 0.1}}\n")
                .find("'expectations.regression.rmse_m.rel' must be given alone"),
            std::string::npos);
  EXPECT_NE(message("regression: {speed: {abs: 0.1}}\n")
                .find("unknown field 'expectations.regression.speed'"),
            std::string::npos);
}

TEST(Expectations, SelectorsTakeLabelsAndTimeRangesThatWrapPastMidnight) {
  const RepeatSelector night{.from = "21:00", .to = "04:00"};
  EXPECT_TRUE(night.Selects("22:18", "2021-08-03T22:18"));
  EXPECT_TRUE(night.Selects("03:08", "2021-08-03T03:08"));
  EXPECT_TRUE(night.Selects("21:00", "2021-08-03T21:00"));  // inclusive
  EXPECT_TRUE(night.Selects("04:00", "2021-08-03T04:00"));
  EXPECT_FALSE(night.Selects("04:01", "2021-08-03T04:01"));
  EXPECT_FALSE(night.Selects("12:00", "2021-08-03T12:00"));
  const RepeatSelector morning{.from = "06:00", .to = "09:00"};
  EXPECT_TRUE(morning.Selects("07:16", "2021-08-03T07:16"));
  EXPECT_FALSE(morning.Selects("22:00", "2021-08-03T22:00"));
  const RepeatSelector labels{.labels = {"12:00", "2021-08-09 07:49"}};
  EXPECT_TRUE(labels.Selects("2021-08-09 07:49", "2021-08-09T07:49"));
  EXPECT_FALSE(labels.Selects("07:49", "2021-08-03T07:49"));
  EXPECT_TRUE(RepeatSelector{}.Selects("anything", "2021-08-03T00:00"));
}

TEST(Expectations, ChecksEachSelectedRepeatAndTheOverallBounds) {
  const Expectations e = Read(kFull);
  const nlohmann::json repeats = nlohmann::json::array(
      {Repeat("12:00", "12:00", true, 0.03, 0, 100, 300),
       Repeat("22:00", "22:00", true, 0.06, 4, 100, 40),      // night: 4% failures
       Repeat("03:00", "03:00", false, 0.02, 10, 100, 60)});  // night: 10%
  const std::vector<Check> checks = CheckExpectations(e, repeats);
  // 6 bounds of "every repeat" on 3 repeats, "night" on 2, "noon only" on 1, 3 overall.
  ASSERT_EQ(checks.size(), 6u * 3 + 2 + 1 + 3);
  const auto find = [&](const std::string& repeat, const std::string& name,
                        const std::string& metric) {
    for (const Check& c : checks) {
      if (c.repeat == repeat && c.name == name && c.metric == metric) return c;
    }
    ADD_FAILURE() << "no check " << repeat << " " << name << " " << metric;
    return Check{};
  };
  EXPECT_TRUE(find("12:00", "every repeat", "rmse_m").passed);
  EXPECT_FALSE(find("22:00", "every repeat", "rmse_m").passed);
  EXPECT_EQ(find("22:00", "every repeat", "rmse_m").Text(), "rmse_m = 0.06 m, bound <= 0.05 m");
  EXPECT_EQ(find("22:00", "every repeat", "rmse_m").unit, "m");
  EXPECT_FALSE(find("22:00", "every repeat", "median_inliers").passed);  // 40 < 50
  EXPECT_EQ(find("22:00", "every repeat", "median_inliers").op, ">=");
  EXPECT_TRUE(find("22:00", "night", "failure_rate").passed);  // 0.04 <= 0.05
  EXPECT_FALSE(find("03:00", "night", "failure_rate").passed);
  EXPECT_DOUBLE_EQ(find("03:00", "night", "failure_rate").value, 0.1);
  EXPECT_FALSE(find("03:00", "every repeat", "autonomous").passed);
  EXPECT_EQ(find("03:00", "every repeat", "autonomous").Text(),
            "autonomous = false, bound == true");
  EXPECT_DOUBLE_EQ(find("03:00", "every repeat", "vo_distance_during_failures_m").value, 5.0);
  EXPECT_TRUE(find("12:00", "noon only", "wall_s").passed);
  EXPECT_DOUBLE_EQ(find("12:00", "noon only", "wall_s").time_s, 12.5);
  // Overall: mean RMSE 0.0367 <= 0.04, 14/300 failures > 0.02, 2 autonomous < 3.
  EXPECT_TRUE(find("all", "overall", "mean_rmse_m").passed);
  EXPECT_NEAR(find("all", "overall", "mean_rmse_m").value, 0.11 / 3, 1e-12);
  EXPECT_FALSE(find("all", "overall", "failure_rate").passed);
  EXPECT_NEAR(find("all", "overall", "failure_rate").value, 14.0 / 300, 1e-12);
  EXPECT_FALSE(find("all", "overall", "autonomous_repeats").passed);
  EXPECT_EQ(find("all", "overall", "autonomous_repeats").unit, "repeats");
  EXPECT_FALSE(AllPassed(checks));

  // The bounds that held, alone, all pass; no bound, no check.
  Expectations loose;
  loose.repeats.push_back({.name = "loose", .max_rmse_m = 1.0});
  EXPECT_TRUE(AllPassed(CheckExpectations(loose, repeats)));
  EXPECT_EQ(ChecksJson(CheckExpectations(loose, repeats)).at("passed"), true);
  EXPECT_TRUE(CheckExpectations(Expectations{}, repeats).empty());

  // A bound that selects no repeat fails, naming itself; one never tried to localize has failed.
  Expectations mistyped;
  mistyped.repeats.push_back({.name = "dusk", .select = {.labels = {"20:51"}}, .max_rmse_m = 1.0});
  const std::vector<Check> none = CheckExpectations(mistyped, repeats);
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none[0].Text(), "repeats_selected = 0 repeats, bound >= 1 repeats");
  EXPECT_EQ(none[0].name, "dusk");
  EXPECT_FALSE(none[0].passed);
  const nlohmann::json untried =
      nlohmann::json::array({Repeat("12:00", "12:00", true, 0.03, 0, 0, 0)});
  EXPECT_DOUBLE_EQ(MetricOf(untried[0], "failure_rate"), 1.0);
  EXPECT_FALSE(AllPassed(CheckExpectations(Read("overall: {max_failure_rate: 0.5}\n"), untried)));
}

TEST(Expectations, ARunOfOneRepeatKeepsTheBoundsThatSelectIt) {
  const Expectations e = Read(kFull);
  const Expectations night = ForOneRepeat(e, "22:00", "2021-08-03T22:00");
  ASSERT_EQ(night.repeats.size(), 2u);
  EXPECT_EQ(night.repeats[0].name, "every repeat");
  EXPECT_EQ(night.repeats[1].name, "night");
  EXPECT_TRUE(night.overall.empty());
  EXPECT_EQ(night.regression, e.regression);
  EXPECT_EQ(ForOneRepeat(e, "12:00", "2021-08-03T12:00").repeats.size(), 2u);  // and "noon only"
}

TEST(Expectations, JunitHasOneTestCasePerRepeatAndExpectationWithTheFailures) {
  const Expectations e = Read(kFull);
  const nlohmann::json repeats =
      nlohmann::json::array({Repeat("12:00", "12:00", true, 0.03, 0, 100, 300),
                             Repeat("22:00", "22:00", true, 0.06, 4, 100, 40)});
  const nlohmann::json checks = ChecksJson(CheckExpectations(e, repeats));
  const std::string xml =
      JunitXml({{.name = "ci_smoke", .time_s = 30.0, .checks = checks.at("checks")}});
  // Markup in names is escaped: the document still parses and gives the name back.
  nlohmann::json marked = checks.at("checks");
  marked[0]["name"] = "<night> & \"dawn\" 'fog'";
  tinyxml2::XMLDocument escaped;
  ASSERT_EQ(escaped.Parse(JunitXml({{.name = "a<b", .checks = marked}}).c_str()),
            tinyxml2::XML_SUCCESS);
  EXPECT_STREQ(escaped.RootElement()->FirstChildElement("testsuite")->Attribute("name"), "a<b");
  EXPECT_STREQ(escaped.RootElement()
                   ->FirstChildElement("testsuite")
                   ->FirstChildElement("testcase")
                   ->Attribute("name"),
               "12:00: <night> & \"dawn\" 'fog': autonomous == true");

  tinyxml2::XMLDocument document;
  ASSERT_EQ(document.Parse(xml.c_str()), tinyxml2::XML_SUCCESS) << xml;
  const tinyxml2::XMLElement* suites = document.RootElement();
  ASSERT_NE(suites, nullptr);
  EXPECT_STREQ(suites->Name(), "testsuites");
  const tinyxml2::XMLElement* suite = suites->FirstChildElement("testsuite");
  ASSERT_NE(suite, nullptr);
  EXPECT_EQ(suite->NextSiblingElement("testsuite"), nullptr);
  EXPECT_STREQ(suite->Attribute("name"), "ci_smoke");
  EXPECT_DOUBLE_EQ(suite->DoubleAttribute("time"), 30.0);
  int cases = 0;
  int failures = 0;
  bool saw_rmse_failure = false;
  for (const tinyxml2::XMLElement* c = suite->FirstChildElement("testcase"); c != nullptr;
       c = c->NextSiblingElement("testcase")) {
    ++cases;
    ASSERT_NE(c->Attribute("name"), nullptr);
    ASSERT_NE(c->Attribute("classname"), nullptr);
    ASSERT_NE(c->Attribute("time"), nullptr);
    const std::string name = c->Attribute("name");
    const std::string classname = c->Attribute("classname");
    // A repeat's checks take its wall time; the overall ones none.
    EXPECT_DOUBLE_EQ(c->DoubleAttribute("time"), classname == "ci_smoke.all" ? 0.0 : 12.5);
    EXPECT_TRUE(classname == "ci_smoke.12:00" || classname == "ci_smoke.22:00" ||
                classname == "ci_smoke.all")
        << classname;
    const tinyxml2::XMLElement* failure = c->FirstChildElement("failure");
    if (failure == nullptr) continue;
    ++failures;
    ASSERT_NE(failure->Attribute("message"), nullptr);
    if (name == "22:00: every repeat: rmse_m <= 0.05 m") {
      saw_rmse_failure = true;
      EXPECT_STREQ(failure->Attribute("message"), "rmse_m = 0.06 m, bound <= 0.05 m");
    }
  }
  // 6 + 6 "every repeat", 1 "night" (22:00), 1 "noon only", 3 overall.
  EXPECT_EQ(cases, 17);
  EXPECT_TRUE(saw_rmse_failure) << xml;
  // 22:00: RMSE, failure rate and median inliers; overall: the mean RMSE 0.045 > 0.04 and 2
  // autonomous < 3 (the total failure rate 4/200 = 0.02 holds).
  EXPECT_EQ(failures, 5) << xml;
  EXPECT_EQ(suite->IntAttribute("tests"), cases);
  EXPECT_EQ(suite->IntAttribute("failures"), failures);
  EXPECT_EQ(suites->IntAttribute("tests"), cases);
  EXPECT_EQ(suites->IntAttribute("failures"), failures);
}

TEST(Expectations, MarkdownSummaryTablesTheRepeatsAndListsTheFailures) {
  const Expectations e = Read("repeats: [{name: tight, max_rmse_m: 0.05}]\n");
  nlohmann::json summary = {
      {"repeats", nlohmann::json::array({Repeat("12:00", "12:00", true, 0.03, 0, 100, 300),
                                         Repeat("22:00", "22:00", false, 0.06, 4, 100, 40)})}};
  summary["expectations"] = ChecksJson(CheckExpectations(e, summary.at("repeats")));
  const std::string md = SummaryMarkdown({{"ci_smoke", summary}});
  EXPECT_EQ(md.rfind("### vtrbench: 1 of 2 expectations failed\n", 0), 0u) << md;
  EXPECT_NE(md.find("| ci_smoke | 12:00 | yes | 0.030 | 0.090 | 0 / 100 | 0.0 | 300 | 12 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| ci_smoke | 22:00 | **no** | 0.060 | 0.180 | 4 / 100 | 2.0 | 40 | 12 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("- ci_smoke, 22:00, tight: rmse_m = 0.06 m, bound <= 0.05 m"),
            std::string::npos)
      << md;
  summary.erase("expectations");
  EXPECT_EQ(SummaryMarkdown({{"ci_smoke", summary}}).rfind("### vtrbench: no expectations set", 0),
            0u);
}

TEST(Expectations, DoNotChangeTheTeachKeyAndAreWrittenOnlyWhenSet) {
  Scenario plain;
  plain.name = "s";
  plain.world = "campus";
  plain.repeats = {{"12:00", "2021-08-03 12:00"}};
  Scenario expecting = plain;
  expecting.expectations = Read(kFull);
  EXPECT_EQ(TeachSettingsYaml(plain), TeachSettingsYaml(expecting));
  EXPECT_EQ(ScenarioYaml(plain).find("expectations"), std::string::npos);
  // The effective scenario carries them, and reads back the same.
  const std::string yaml = ScenarioYaml(expecting);
  const Scenario read = ParseScenario(YAML::Load(yaml), "scenario.yaml");
  EXPECT_EQ(ExpectationsYaml(read.expectations, 0), ExpectationsYaml(expecting.expectations, 0));
}

}  // namespace
}  // namespace vtrb::scenarios
