#pragma once
// The one size-capped reader of the text files ppfc takes as input (URDF, path CSV,
// scenario JSON). A file is read in blocks up to a limit, so that /dev/zero or a wrong
// multi-GB file is refused instead of read without end; folders are refused too. Every
// error names the file and what it was read as.
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ppfc::kinematics {

class TextFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::size_t kMaxTextFileBytes = std::size_t{64} << 20;  // 64 MiB

/// The whole file. `what` names it in errors ("URDF file", "path file", ...):
///   "'<file>' is a folder, not a <what>", "cannot open <what> '<file>'",
///   "<what> '<file>' is larger than <N> MiB: not read", "cannot read <what> '<file>'".
/// Throws TextFileError.
[[nodiscard]] std::string read_text_file(const std::filesystem::path& file, std::string_view what,
                                         std::size_t max_bytes = kMaxTextFileBytes);

}  // namespace ppfc::kinematics
