// libFuzzer target: the path CSV reader (problems/src/path/path_csv.cpp, docs/path.md).
// Bad input must throw ppfc::problems::PathError; anything else escaping (another
// exception type, a crash, a sanitizer report) is a finding. An accepted path must
// survive the round trip through format_path_csv.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "ppfc/problems/path.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const ppfc::problems::Path path = ppfc::problems::parse_path_csv(text, "fuzz.csv");
    // What the reader accepts, the writer must write so that the reader accepts it again.
    const ppfc::problems::Path again =
        ppfc::problems::parse_path_csv(ppfc::problems::format_path_csv(path), "round-trip");
    if (again.num_points() != path.num_points()) std::abort();
    for (std::size_t i = 0; i < path.num_points(); ++i) {
      if (again.point(i) != path.point(i)) std::abort();
    }
    (void)path.length();
  } catch (const ppfc::problems::PathError&) {
    // the documented refusal
  }
  return 0;
}
