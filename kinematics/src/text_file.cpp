#include "ppfc/kinematics/text_file.hpp"

#include <fstream>
#include <system_error>
#include <vector>

namespace ppfc::kinematics {

std::string read_text_file(const std::filesystem::path& file, std::string_view what,
                           std::size_t max_bytes) {
  // Built by append: GCC 12 warns falsely (-Wrestrict) on "'" + std::string.
  std::string name(1, '\'');
  name.append(file.string()).push_back('\'');
  const std::string kind(what);
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) {
    throw TextFileError(name + " is a folder, not a " + kind);
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw TextFileError("cannot open " + kind + " " + name);
  std::string text;
  std::vector<char> block(std::size_t{1} << 16);
  while (in.read(block.data(), static_cast<std::streamsize>(block.size())) || in.gcount() > 0) {
    text.append(block.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes) {
      throw TextFileError(kind + " " + name + " is larger than " + std::to_string(max_bytes >> 20) +
                          " MiB: not read");
    }
  }
  if (in.bad()) throw TextFileError("cannot read " + kind + " " + name);
  return text;
}

}  // namespace ppfc::kinematics
