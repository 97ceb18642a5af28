// The path CSV format (docs/path.md): `x,y,z,nx,ny,nz` per row, optional header,
// `#` comments, blank lines, whitespace around fields.
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "ppfc/kinematics/text_file.hpp"
#include "ppfc/problems/path.hpp"

namespace ppfc::problems {
namespace {

constexpr std::size_t kColumns = 6;
constexpr std::array<const char*, kColumns> kColumnNames = {"x", "y", "z", "nx", "ny", "nz"};

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

enum class NumberStatus { kOk, kEmpty, kNotANumber, kOutOfRange };

NumberStatus parse_number(std::string_view field, double& value) {
  if (field.empty()) return NumberStatus::kEmpty;
  if (field.size() > 1 && field.front() == '+' && field[1] != '-' && field[1] != '+') {
    field.remove_prefix(1);
  }
  const char* first = field.data();
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(first, end, value);
  // Trailing characters first: "1e999x" is not a number, "1e999" out of range.
  if (ptr != end) return NumberStatus::kNotANumber;
  if (ec == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (ec != std::errc()) return NumberStatus::kNotANumber;
  return NumberStatus::kOk;
}

// Splits a comma-separated line into at most `out.size()` trimmed fields; returns the
// total number of fields (which may exceed out.size()).
std::size_t split(std::string_view line, std::array<std::string_view, kColumns>& out) {
  std::size_t count = 0;
  while (true) {
    const std::size_t comma = line.find(',');
    const std::string_view field = trim(line.substr(0, comma));
    if (count < out.size()) out[count] = field;
    ++count;
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  return count;
}

// A field quoted for an error message: control and non-ASCII bytes escaped as \xNN (a
// NUL or an escape sequence in a hostile file must not reach the terminal raw), and
// long fields cut, so that the message stays one readable line.
std::string quoted(std::string_view field) {
  constexpr std::size_t kMaxShown = 40;
  constexpr char kHex[] = "0123456789abcdef";
  std::string out = "'";
  for (std::size_t i = 0; i < field.size() && i < kMaxShown; ++i) {
    const auto c = static_cast<unsigned char>(field[i]);
    if (c < 0x20 || c >= 0x7f || c == '\\') {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    } else {
      out += static_cast<char>(c);
    }
  }
  out += '\'';
  if (field.size() > kMaxShown) {
    out += " (" + std::to_string(field.size()) + " characters, first " + std::to_string(kMaxShown) +
           " shown)";
  }
  return out;
}

[[noreturn]] void fail_at(std::string_view source, std::size_t line, const std::string& what) {
  std::ostringstream os;
  os << source << ':' << line << ": " << what;
  throw PathError(os.str());
}

}  // namespace

Path parse_path_csv(std::string_view text, std::string_view source_name,
                    const PathOptions& options) {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> axes;
  std::vector<std::size_t> lines;
  std::array<std::string_view, kColumns> fields{};
  bool first_content_line = true;
  std::size_t line_no = 0;

  while (!text.empty()) {
    ++line_no;
    const std::size_t eol = text.find('\n');
    std::string_view line = text.substr(0, eol);
    text.remove_prefix(eol == std::string_view::npos ? text.size() : eol + 1);

    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    line = trim(line);
    if (line.empty()) continue;

    const std::size_t count = split(line, fields);
    std::array<double, kColumns> values{};
    std::array<NumberStatus, kColumns> status{};
    bool any_number = false;
    for (std::size_t c = 0; c < std::min(count, kColumns); ++c) {
      status[c] = parse_number(fields[c], values[c]);
      any_number = any_number || status[c] == NumberStatus::kOk;
    }

    if (first_content_line) {
      first_content_line = false;
      if (!any_number) {  // a header: no field is a number
        if (count != kColumns) {
          fail_at(source_name, line_no,
                  "header has " + std::to_string(count) + " columns, expected 6 (x,y,z,nx,ny,nz)");
        }
        continue;
      }
    }

    const std::string row = "row " + std::to_string(points.size());
    if (count != kColumns) {
      fail_at(source_name, line_no,
              row + ": " + std::to_string(count) + " columns, expected 6 (x,y,z,nx,ny,nz)");
    }
    for (std::size_t c = 0; c < kColumns; ++c) {
      const std::string col =
          row + ", column " + std::to_string(c + 1) + " (" + kColumnNames[c] + "): ";
      switch (status[c]) {
        case NumberStatus::kOk:
          break;
        case NumberStatus::kEmpty:
          fail_at(source_name, line_no, col + "empty value");
        case NumberStatus::kNotANumber:
          fail_at(source_name, line_no, col + quoted(fields[c]) + " is not a number");
        case NumberStatus::kOutOfRange:
          fail_at(source_name, line_no,
                  col + quoted(fields[c]) + " is out of the range of a double");
      }
      if (!std::isfinite(values[c])) {
        fail_at(source_name, line_no, col + "non-finite value " + quoted(fields[c]));
      }
    }
    points.emplace_back(values[0], values[1], values[2]);
    axes.emplace_back(values[3], values[4], values[5]);
    lines.push_back(line_no);
  }

  if (points.size() < 2) {
    throw PathError(std::string(source_name) + ": a path needs at least 2 points, got " +
                    std::to_string(points.size()) + " data rows (" + std::to_string(line_no) +
                    " lines read)");
  }
  return detail::build_path(std::move(points), std::move(axes), options, source_name, lines);
}

Path load_path_csv(const std::filesystem::path& file, const PathOptions& options) {
  // A million-point path is about 60 MB: the cap is above the usual 64 MiB.
  constexpr std::size_t kMaxBytes = std::size_t{512} << 20;
  const std::string text = [&] {
    try {
      return kinematics::read_text_file(file, "path file", kMaxBytes);
    } catch (const kinematics::TextFileError& e) {
      throw PathError(e.what());
    }
  }();
  return parse_path_csv(text, file.string(), options);
}

std::string format_path_csv(const Path& path) {
  std::string out = "x,y,z,nx,ny,nz\n";
  out.reserve(out.size() + path.num_points() * 6 * 25);
  std::array<char, 32> buf{};
  const auto append = [&](double v, char sep) {
    const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
    out.append(buf.data(), res.ptr);
    out.push_back(sep);
  };
  for (std::size_t i = 0; i < path.num_points(); ++i) {
    const Eigen::Vector3d& p = path.point(i);
    const Eigen::Vector3d& n = path.axis(i);
    append(p.x(), ',');
    append(p.y(), ',');
    append(p.z(), ',');
    append(n.x(), ',');
    append(n.y(), ',');
    append(n.z(), '\n');
  }
  return out;
}

void write_path_csv(const Path& path, const std::filesystem::path& file) {
  std::ofstream outf(file, std::ios::binary | std::ios::trunc);
  if (!outf) throw PathError(file.string() + ": cannot open path file for writing");
  const std::string text = format_path_csv(path);
  outf.write(text.data(), static_cast<std::streamsize>(text.size()));
  outf.close();
  if (!outf) throw PathError(file.string() + ": error while writing path file");
}

}  // namespace ppfc::problems
