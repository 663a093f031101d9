// The one command runner of the tests: runs a shell command (the fbaplayer
// built beside the tests, or a tool such as node or pngcheck) and captures its
// exit code and output (stdout + stderr together).
//
//   const CliRun r = run_fbaplayer("face " + quote(path));
//   EXPECT_EQ(r.code, 0) << r.out;
//
// Tests that start the player in the background (kill it, feed its stdin) fork
// and, in the child, call exec_fbaplayer(args) after setting up its files.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace fba::test {

struct CliRun {
  int code = -1;    // exit code, -1 when it did not exit normally (or could not start)
  std::string out;  // stdout + stderr
};

// Single-quotes a path or argument for the shell.
inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
inline std::string quote(const std::filesystem::path& p) { return quote(p.string()); }

// `command` is shell text; its stderr is captured with its stdout.
inline CliRun run_command(const std::string& command) {
  CliRun r;
  FILE* p = popen(("(" + command + ") 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// `args` is appended to the fbaplayer path as shell text.
inline CliRun run_fbaplayer(const std::string& args) { return run_command(std::string(FBAPLAYER_PATH) + " " + args); }

// In a forked child: becomes the fbaplayer built beside the tests with `args`
// (no shell). Does not return; exit code 127 when the exec fails.
[[noreturn]] inline void exec_fbaplayer(const std::vector<std::string>& args) {
  std::string exe = FBAPLAYER_PATH;
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  argv.push_back(exe.data());
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(exe.c_str(), argv.data());
  ::_exit(127);
}

}  // namespace fba::test
