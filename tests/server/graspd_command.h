// graspd_command.h — test helper: the graspd binary run as a user runs it, with its exit code,
// stdout and stderr.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

namespace {

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};

CommandResult graspd(const std::string& args) {
  // ctest runs tests in parallel processes: the stderr file must be private to this one.
  const std::string err_path =
      testing::TempDir() + "/graspd_stderr_" + std::to_string(getpid()) + ".txt";
  const std::string command = std::string(GRASPD_BINARY) + " " + args + " 2>" + err_path;
  CommandResult run;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return run;
  char buffer[65536];
  for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) run.out.append(buffer, n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_path);
  run.err.assign(std::istreambuf_iterator<char>(err), {});
  return run;
}

}  // namespace
