#pragma once
// Running commands and the vtrbench executable from tests, as a user would.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace vtrb::testing {

/// What a command did.
struct Result {
  int exit_code = -1;  ///< -1 when it did not exit normally
  std::string output;  ///< its standard output (add 2>&1 to a command for its errors too)
};

/// Runs `command` through the shell.
inline Result Shell(const std::string& command) {
  Result result;
  FILE* pipe = ::popen(command.c_str(), "r");
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) result.output += buffer.data();
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

/// Runs `vtrbench ARGUMENTS` with no DISPLAY (and `environment`, "NAME=value ..."); output holds
/// its standard output and errors together.
inline Result RunCli(const std::string& arguments, const std::string& environment = "") {
  return Shell(std::string("env -u DISPLAY ") + environment + " " + VTRB_CLI_PATH + " " +
               arguments + " 2>&1");
}

/// The comma-separated fields of one CSV line (no quoting); empty fields are kept, except a
/// trailing one.
inline std::vector<std::string> CsvFields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream row(line);
  for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
  return fields;
}

/// A whole file as text (empty when it cannot be read).
inline std::string ReadFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace vtrb::testing
