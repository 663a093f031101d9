// Where the tests find ../shared and the project's own files.
//
// FBA_SHARED (environment) overrides the configured path. Tests that need the
// shared data call FBA_REQUIRE_SHARED() first: it skips the test with a clear
// message when the folder is absent, so the suite passes anywhere.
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

}  // namespace fba::test

#define FBA_REQUIRE_SHARED()                                                              \
  do {                                                                                    \
    if (!::fba::test::have_shared())                                                      \
      GTEST_SKIP() << "shared data not found at " << ::fba::test::shared_dir()            \
                   << " (set FBA_SHARED or check out ../shared beside the project)";     \
  } while (0)
