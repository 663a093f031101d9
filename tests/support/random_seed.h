// The seed of a random test: FBA_SEED (environment) when set, so a failure can
// be replayed, else a fresh one from std::random_device.
//
//   FBA_RANDOM_SEED(seed);        // declares `seed`, prints it, and adds
//   std::mt19937 rng(seed);       // "rerun with FBA_SEED=N" to every failure
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace fba::test {

// FBA_SEED as an unsigned 32-bit number when set and valid, else random.
inline std::uint32_t test_seed() {
  if (const char* env = std::getenv("FBA_SEED")) {
    char* end = nullptr;
    const unsigned long v = std::strtoul(env, &end, 10);
    if (end != env && *end == '\0') return static_cast<std::uint32_t>(v);
    std::fprintf(stderr, "FBA_SEED='%s' is not a number: using a random seed\n", env);
  }
  return std::random_device{}();
}

// FBA_SEED when set, else `fallback`: for tests whose ratchets were measured
// with one seed (the face variants of the recognition and drive tests).
inline std::uint64_t seed_or(std::uint64_t fallback) {
  if (const char* s = std::getenv("FBA_SEED")) return std::strtoull(s, nullptr, 10);
  return fallback;
}

}  // namespace fba::test

#define FBA_RANDOM_SEED(var)                                                     \
  const std::uint32_t var = ::fba::test::test_seed();                            \
  std::printf("seed %u (rerun with FBA_SEED=%u)\n", var, var);                    \
  SCOPED_TRACE("random test: rerun with FBA_SEED=" + std::to_string(var))
