#pragma once
// Runs the built `trueseams` binary the way a user does, capturing exit code and output.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "util/temp_folder.h"

namespace trueseams::test {

struct CliRun {
  int exitCode = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs `binary args` (args already shell-quoted) with stdin closed.
inline CliRun runTool(const std::string& binary, const std::string& args) {
  static int counter = 0;
  const std::string base = "/tmp/trueseams_cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const std::string cmd = binary + " " + args + " </dev/null >" + base + ".out 2>" + base + ".err";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  std::remove((base + ".out").c_str());
  std::remove((base + ".err").c_str());
  return r;
}

inline CliRun runCli(const std::string& args) { return runTool(TRUESEAMS_CLI, args); }

inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

}  // namespace trueseams::test
