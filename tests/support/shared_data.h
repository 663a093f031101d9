// Where the tests find ../shared and the project's own files, and the one
// skip/require mechanism of the tests.
//
// - FBA_REQUIRE_SHARED(): the test reads ../shared (FBA_SHARED overrides the
//   configured path). Where the folder is absent it skips with a clear message,
//   so the suite passes on a bare checkout; in CI (environment CI=true, or
//   FBA_NO_SKIP=1) it fails instead, because CI has ../shared beside the clone.
//   Tests that only read committed files (samples/, tests/data/) never use it.
// - FBA_REQUIRE_TOOL("pngcheck"): a program scripts/setup.sh installs. Missing
//   is a failure everywhere (run scripts/setup.sh), never a skip.
// - FBA_REQUIRE_NPM("tests/gltf_validator", "gltf-validator"): an npm package
//   scripts/test.sh installs with `npm ci`. Missing is a failure.
// .ci/run also fails when ctest reports any skipped test.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace fba::test {

inline std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("FBA_SHARED")) return env;
  return FBA_SHARED_DIR;
}

inline std::filesystem::path source_dir() { return FBA_SOURCE_DIR; }

inline bool have_shared() { return std::filesystem::is_directory(shared_dir() / "data"); }

// True in CI (CI=true) or when FBA_NO_SKIP=1: nothing may skip there.
inline bool skips_forbidden() {
  const char* ci = std::getenv("CI");
  const char* no_skip = std::getenv("FBA_NO_SKIP");
  return (ci && std::string(ci) == "true") || (no_skip && std::string(no_skip) == "1");
}

// True when `program` is on PATH.
inline bool have_tool(const std::string& program) {
  return std::system(("command -v '" + program + "' >/dev/null 2>&1").c_str()) == 0;
}

// True when `package` is installed under source_dir()/`prefix`/node_modules.
inline bool have_npm_package(const std::string& prefix, const std::string& package) {
  return std::filesystem::is_directory(source_dir() / prefix / "node_modules" / package);
}

}  // namespace fba::test

#define FBA_REQUIRE_SHARED()                                                                          \
  do {                                                                                                \
    if (!::fba::test::have_shared()) {                                                                \
      if (::fba::test::skips_forbidden())                                                             \
        FAIL() << "shared data not found at " << ::fba::test::shared_dir()                            \
               << " (CI has ../shared beside the clone: nothing may skip there)";                    \
      GTEST_SKIP() << "shared data not found at " << ::fba::test::shared_dir()                        \
                   << " (set FBA_SHARED or check out ../shared beside the project)";                 \
    }                                                                                                 \
  } while (0)

#define FBA_REQUIRE_TOOL(program)                                                                     \
  ASSERT_TRUE(::fba::test::have_tool(program)) << (program) << " not installed: run bash scripts/setup.sh"

#define FBA_REQUIRE_NPM(prefix, package)                                                              \
  ASSERT_TRUE(::fba::test::have_npm_package(prefix, package))                                         \
      << "npm package " << (package) << " not installed: npm ci --prefix "                            \
      << (::fba::test::source_dir() / (prefix)) << " (scripts/test.sh does it)"
