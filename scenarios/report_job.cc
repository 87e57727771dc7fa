#include "scenarios/report_job.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "robot/util/atomic_file.h"
#include "robot/util/input_error.h"
#include "scenarios/report_script.h"

extern char** environ;

namespace vtrb::scenarios {
namespace {

namespace fs = std::filesystem;

/// The last non-empty line of a text.
std::string LastLine(const std::string& text) {
  std::string last;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) last = line;
  }
  return last;
}

}  // namespace

ReportResult RunReport(const ReportRequest& request) {
  // What the directory holds.
  const fs::path& results = request.results;
  if (!fs::is_directory(results)) throw InputError(results.string() + ": no such directory");
  if (!fs::exists(results / "summary.json") && !fs::exists(results / "sweep.json") &&
      !fs::exists(results / "compare.json")) {
    const std::string hint = fs::exists(results / "plan.json")
                                 ? " (a sweep without sweep.json: run `vtrbench sweep ... --merge`)"
                                 : "";
    throw InputError(results.string() +
                     ": holds no summary.json (run), sweep.json (sweep) or compare.json" + hint);
  }
  const fs::path html = request.out_html.empty() ? results / "report.html" : request.out_html;
  const fs::path figures = results / "report";
  fs::create_directories(figures);
  if (html.has_parent_path()) fs::create_directories(html.parent_path());

  // The script, from the binary, into a temporary file.
  const fs::path script =
      fs::temp_directory_path() / ("vtrbench_report_" + std::to_string(::getpid()) + ".py");
  const fs::path errors =
      fs::temp_directory_path() / ("vtrbench_report_" + std::to_string(::getpid()) + ".err");
  WriteFileAtomically(script, kReportScript);

  // Run it: python3 script RESULTS HTML FIGURES, its stderr into a file.
  std::string python = request.python;
  if (const char* override_python = std::getenv("VTRB_PYTHON")) python = override_python;
  std::vector<std::string> args = {python, script.string(), results.string(), html.string(),
                                   figures.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, errors.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  if (spawned == 0) ::waitpid(pid, &status, 0);
  std::ifstream in(errors);
  std::stringstream error_text;
  error_text << in.rdbuf();
  fs::remove(script);
  fs::remove(errors);
  if (spawned != 0) {
    throw std::runtime_error(python +
                             ": cannot start (install python3-matplotlib: tools/setup.sh)");
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == 2) {
    std::string message = LastLine(error_text.str());
    if (message.rfind("error: ", 0) == 0) message = message.substr(7);
    throw InputError(message);
  }
  if (code != 0) {
    throw std::runtime_error("report script failed (exit " + std::to_string(code) +
                             "): " + LastLine(error_text.str()));
  }

  // The files it wrote.
  ReportResult result{.html = html, .figures = {}};
  for (const auto& entry : fs::directory_iterator(figures)) {
    if (entry.path().extension() == ".png") result.figures.push_back(entry.path());
  }
  std::sort(result.figures.begin(), result.figures.end());
  return result;
}

}  // namespace vtrb::scenarios
