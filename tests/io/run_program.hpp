#pragma once
// Runs the built dcgplan program (DCGPLAN_EXECUTABLE) and captures stdout, stderr and the exit code.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace dcgplan::testing {

struct ProgramRun {
  int exit_code = -1;
  std::string out, err;
};

inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

inline ProgramRun runDcgplan(const std::vector<std::string>& args) {
  std::random_device rd;
  const std::filesystem::path err_file =
      std::filesystem::temp_directory_path() / ("dcgplan-test-stderr-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
  std::string command = shellQuote(DCGPLAN_EXECUTABLE);
  for (const std::string& a : args) {
    command += ' ';
    command += shellQuote(a);
  }
  command += " 2>";
  command += shellQuote(err_file.string());
  ProgramRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[4096];
  std::size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) run.out.append(buffer, n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_file);
  std::stringstream ss;
  ss << in.rdbuf();
  run.err = ss.str();
  std::error_code ec;
  std::filesystem::remove(err_file, ec);
  return run;
}

}  // namespace dcgplan::testing
