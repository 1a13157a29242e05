#pragma once
// Runs the built dcgplan program (DCGPLAN_EXECUTABLE) and captures stdout, stderr and the exit code.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "temp_dir.hpp"

namespace dcgplan::testing {

struct ProgramRun {
  int exit_code = -1;
  std::string out, err;
};

inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

inline ProgramRun runDcgplan(const std::vector<std::string>& args) {
  const TempDir tmp("dcgplan-test-run");
  std::string command = shellQuote(DCGPLAN_EXECUTABLE);
  for (const std::string& a : args) {
    command += ' ';
    command += shellQuote(a);
  }
  command += " 2>";
  command += shellQuote((tmp.path() / "stderr").string());
  ProgramRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[4096];
  std::size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) run.out.append(buffer, n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(tmp.path() / "stderr");
  std::stringstream ss;
  ss << in.rdbuf();
  run.err = ss.str();
  return run;
}

}  // namespace dcgplan::testing
