// Runs the fbaplayer built beside the tests and captures its exit code and output.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace fba::test {

struct CliRun {
  int code = -1;    // exit code, -1 when it did not exit normally
  std::string out;  // stdout + stderr
};

// `args` is appended to the fbaplayer path as shell text.
inline CliRun run_fbaplayer(const std::string& args) {
  CliRun r;
  FILE* p = popen((std::string(FBAPLAYER_PATH) + " " + args + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace fba::test
