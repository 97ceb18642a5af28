#pragma once
// Access to ../shared/ (the independent references that exist only on the developers'
// machines and in CI). Tests that use it call PPFC_REQUIRE_SHARED(path) and skip with a
// clear message when it is absent; nothing at run time depends on it.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace ppfc::testing {
inline std::filesystem::path shared_dir() {
  return std::filesystem::path(PPFC_SHARED_DIR);
}
inline std::filesystem::path source_dir() {
  return std::filesystem::path(PPFC_SOURCE_DIR);
}
}  // namespace ppfc::testing

#define PPFC_REQUIRE_SHARED(relative)                                                          \
  do {                                                                                         \
    if (!std::filesystem::exists(::ppfc::testing::shared_dir() / (relative))) {                \
      GTEST_SKIP() << "independent reference " << (::ppfc::testing::shared_dir() / (relative)) \
                   << " is absent (it exists only beside the developers' checkout); skipped";  \
    }                                                                                          \
  } while (0)
