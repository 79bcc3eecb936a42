#pragma once
// Running the pptrack executable from a test: its exit code and output (PPTRACK_BIN, set per
// test target by tests/CMakeLists.txt).
#include <sys/wait.h>

#include <cstdio>
#include <sstream>
#include <string>

namespace pptrack::test {

struct RunResult {
  int code;
  std::string out;  // stdout and stderr
};

/// A shell command's exit code and its stdout (add 2>&1 for stderr).
inline RunResult Shell(const std::string& cmd) {
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof(buf), pipe)) out.append(buf, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// `pptrack ARGS`, stderr with stdout.
inline RunResult Pptrack(const std::string& args) {
  return Shell(std::string(PPTRACK_BIN) + " " + args + " 2>&1");
}

/// Lines of `text` that hold `needle`.
inline int CountLines(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += line.find(needle) != std::string::npos;
  return n;
}

}  // namespace pptrack::test
