#pragma once
// The folder tests write their scratch files in: one per test process under the system's
// temp folder. Two ctest runs on one machine (another build tree, a CI clone, the ASan
// tree next to the Release one) would otherwise write into each other's files, as the
// fixed names under /tmp did. Removed with its contents at exit, unless the environment
// sets PPFC_KEEP_TEST_FILES (to look at what a failing test wrote).
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace ppfc::testing {
inline const std::filesystem::path& scratch_dir() {
  struct Folder {
    std::filesystem::path path;
    Folder()
        : path(std::filesystem::temp_directory_path() /
               ("ppfc_test_" + std::to_string(::getpid()))) {
      std::filesystem::create_directories(path);
    }
    ~Folder() {
      if (std::getenv("PPFC_KEEP_TEST_FILES") != nullptr) return;
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Folder folder;
  return folder.path;
}
}  // namespace ppfc::testing
