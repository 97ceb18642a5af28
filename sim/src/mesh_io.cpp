// Mesh and point-cloud files (ppfc/sim/mesh.hpp): small strict readers and writers for
// STL, PLY, OBJ and XYZ. Every error names the file; sizes are checked against the file
// before anything is allocated.
#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "ppfc/sim/mesh.hpp"

namespace ppfc::sim {
namespace {

constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{4} << 30;  // 4 GiB

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  throw MeshError(file.string() + ": " + what);
}

std::string read_all(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) fail(file, "is a folder, not a mesh file");
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) fail(file, "cannot open (" + ec.message() + ")");
  if (size > kMaxFileBytes) fail(file, "larger than 4 GiB: not read");
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open");
  std::string data(static_cast<std::size_t>(size), '\0');
  in.read(data.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(in.gcount()) != size) fail(file, "cannot read");
  if (data.empty()) fail(file, "empty file");
  return data;
}

std::string lower_extension(const std::filesystem::path& file) {
  std::string e = file.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

bool parse_double(std::string_view s, double& x) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// Splits a line into whitespace-separated tokens (no allocation of the line itself).
void tokens(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    std::size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
}

// Iterates over the lines of a text, numbering them from 1.
struct Lines {
  std::string_view text;
  std::size_t pos = 0;
  std::size_t number = 0;
  bool next(std::string_view& line) {
    if (pos >= text.size()) return false;
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    line = text.substr(pos, end - pos);
    pos = end + 1;
    ++number;
    return true;
  }
};

Eigen::Vector3d vertex_or_fail(const std::filesystem::path& file, const double* xyz, double scale,
                               std::size_t index) {
  const Eigen::Vector3d v(xyz[0] * scale, xyz[1] * scale, xyz[2] * scale);
  if (!v.allFinite()) fail(file, "vertex " + std::to_string(index) + " is not finite (NaN or inf)");
  return v;
}

void check_count(const std::filesystem::path& file, std::size_t n, const char* what) {
  if (n > kMaxMeshElements) {
    fail(file, std::to_string(n) + " " + what + ", more than the limit " +
                   std::to_string(kMaxMeshElements));
  }
}

// ---------------------------------------------------------------------------- STL
TriangleMesh read_stl(const std::filesystem::path& file, const std::string& data, double scale) {
  TriangleMesh m;
  const bool binary_size = data.size() >= 84 && [&] {
    std::uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    return data.size() == 84 + 50 * static_cast<std::uint64_t>(n);
  }();
  const bool ascii = !binary_size && data.compare(0, 5, "solid") == 0;
  if (!ascii) {
    if (data.size() < 84) fail(file, "truncated binary STL (shorter than its 84-byte header)");
    std::uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    check_count(file, n, "triangles");
    if (data.size() < 84 + 50 * static_cast<std::uint64_t>(n)) {
      fail(file, "truncated binary STL: " + std::to_string(n) + " triangles need " +
                     std::to_string(84 + 50 * static_cast<std::uint64_t>(n)) +
                     " bytes, the file has " + std::to_string(data.size()));
    }
    m.vertices.reserve(3 * std::size_t{n});
    for (std::uint32_t t = 0; t < n; ++t) {
      for (int k = 0; k < 3; ++k) {
        float f[3];
        std::memcpy(f, data.data() + 84 + 50 * std::size_t{t} + 12 + 12 * k, 12);
        const double d[3] = {f[0], f[1], f[2]};
        m.vertices.push_back(vertex_or_fail(file, d, scale, m.vertices.size()));
      }
    }
  } else {
    Lines lines{data};
    std::string_view line;
    std::vector<std::string_view> tok;
    while (lines.next(line)) {
      tokens(line, tok);
      if (tok.empty() || tok[0] != "vertex") continue;
      double d[3];
      if (tok.size() != 4 || !parse_double(tok[1], d[0]) || !parse_double(tok[2], d[1]) ||
          !parse_double(tok[3], d[2])) {
        fail(file, "line " + std::to_string(lines.number) + ": expected 'vertex x y z'");
      }
      m.vertices.push_back(vertex_or_fail(file, d, scale, m.vertices.size()));
      check_count(file, m.vertices.size(), "vertices");
    }
    if (m.vertices.size() % 3 != 0) fail(file, "ascii STL: vertex count not a multiple of 3");
  }
  for (std::uint32_t i = 0; i + 2 < m.vertices.size(); i += 3)
    m.triangles.push_back({i, i + 1, i + 2});
  return m;
}

// ---------------------------------------------------------------------------- OBJ
TriangleMesh read_obj(const std::filesystem::path& file, const std::string& data, double scale) {
  TriangleMesh m;
  Lines lines{data};
  std::string_view line;
  std::vector<std::string_view> tok;
  std::vector<std::uint32_t> poly;
  auto at = [&](const std::string& what) {
    fail(file, "line " + std::to_string(lines.number) + ": " + what);
  };
  while (lines.next(line)) {
    if (const auto hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    tokens(line, tok);
    if (tok.empty()) continue;
    if (tok[0] == "v") {
      double d[3];
      if (tok.size() < 4 || !parse_double(tok[1], d[0]) || !parse_double(tok[2], d[1]) ||
          !parse_double(tok[3], d[2])) {
        at("expected 'v x y z'");
      }
      m.vertices.push_back(vertex_or_fail(file, d, scale, m.vertices.size()));
      check_count(file, m.vertices.size(), "vertices");
    } else if (tok[0] == "f") {
      poly.clear();
      for (std::size_t k = 1; k < tok.size(); ++k) {
        const std::string_view idx = tok[k].substr(0, tok[k].find('/'));
        long long i = 0;
        const auto r = std::from_chars(idx.data(), idx.data() + idx.size(), i);
        if (r.ec != std::errc() || r.ptr != idx.data() + idx.size() || i == 0) {
          at("bad face index '" + std::string(tok[k]) + "'");
        }
        const long long n = static_cast<long long>(m.vertices.size());
        const long long zero_based = i > 0 ? i - 1 : n + i;  // negative: relative to the end
        if (zero_based < 0 || zero_based >= n)
          at("face index " + std::to_string(i) + " out of range");
        poly.push_back(static_cast<std::uint32_t>(zero_based));
      }
      if (poly.size() < 3) at("a face needs at least 3 vertices");
      for (std::size_t k = 1; k + 1 < poly.size(); ++k)
        m.triangles.push_back({poly[0], poly[k], poly[k + 1]});
      check_count(file, m.triangles.size(), "triangles");
    }
  }
  return m;
}

// ---------------------------------------------------------------------------- PLY
enum class PlyType { kI8, kU8, kI16, kU16, kI32, kU32, kF32, kF64 };
int ply_size(PlyType t) {
  constexpr int sizes[] = {1, 1, 2, 2, 4, 4, 4, 8};
  return sizes[static_cast<int>(t)];
}
bool ply_type(std::string_view s, PlyType& t) {
  static const std::pair<std::string_view, PlyType> names[] = {
      {"char", PlyType::kI8},    {"int8", PlyType::kI8},     {"uchar", PlyType::kU8},
      {"uint8", PlyType::kU8},   {"short", PlyType::kI16},   {"int16", PlyType::kI16},
      {"ushort", PlyType::kU16}, {"uint16", PlyType::kU16},  {"int", PlyType::kI32},
      {"int32", PlyType::kI32},  {"uint", PlyType::kU32},    {"uint32", PlyType::kU32},
      {"float", PlyType::kF32},  {"float32", PlyType::kF32}, {"double", PlyType::kF64},
      {"float64", PlyType::kF64}};
  for (const auto& [n, v] : names) {
    if (s == n) {
      t = v;
      return true;
    }
  }
  return false;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kF32;
  bool list = false;
  PlyType count_type = PlyType::kU8;
};
struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

// Reads PLY binary or ascii values in turn.
struct PlyCursor {
  const std::filesystem::path& file;
  const std::string& data;
  std::size_t pos;
  int format;  // 0 ascii, 1 little, 2 big endian
  double next(PlyType t) {
    if (format == 0) {
      while (pos < data.size() && std::isspace(static_cast<unsigned char>(data[pos]))) ++pos;
      std::size_t end = pos;
      while (end < data.size() && !std::isspace(static_cast<unsigned char>(data[end]))) ++end;
      double x = 0.0;
      if (end == pos) fail(file, "truncated PLY: fewer values than the header announces");
      if (!parse_double(std::string_view(data).substr(pos, end - pos), x)) {
        fail(file, "PLY: '" + data.substr(pos, std::min<std::size_t>(end - pos, 32)) +
                       "' is not a number");
      }
      pos = end;
      return x;
    }
    const int n = ply_size(t);
    if (pos + static_cast<std::size_t>(n) > data.size()) {
      fail(file, "truncated PLY: the data ends before the header's counts");
    }
    unsigned char b[8];
    std::memcpy(b, data.data() + pos, static_cast<std::size_t>(n));
    pos += static_cast<std::size_t>(n);
    if ((format == 2) == (std::endian::native == std::endian::little)) std::reverse(b, b + n);
    switch (t) {
      case PlyType::kI8:
        return static_cast<double>(static_cast<std::int8_t>(b[0]));
      case PlyType::kU8:
        return b[0];
      case PlyType::kI16: {
        std::int16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case PlyType::kU16: {
        std::uint16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case PlyType::kI32: {
        std::int32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case PlyType::kU32: {
        std::uint32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case PlyType::kF32: {
        float v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case PlyType::kF64: {
        double v;
        std::memcpy(&v, b, 8);
        return v;
      }
    }
    return 0.0;
  }
};

struct PlyData {
  std::vector<Eigen::Vector3d> points, normals;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

std::vector<PlyElement> ply_header(const std::filesystem::path& file, const std::string& data,
                                   int& format, std::size_t& body) {
  const std::size_t end = data.find("end_header");
  if (data.compare(0, 3, "ply") != 0 || end == std::string::npos)
    fail(file, "not a PLY file (no 'ply' ... 'end_header')");
  body = data.find('\n', end);
  body = body == std::string::npos ? data.size() : body + 1;
  Lines lines{std::string_view(data).substr(0, end)};
  std::string_view line;
  std::vector<std::string_view> tok;
  std::vector<PlyElement> elements;
  format = -1;
  while (lines.next(line)) {
    tokens(line, tok);
    if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info" || tok[0] == "ply") continue;
    const std::string where = "PLY header line " + std::to_string(lines.number) + ": ";
    if (tok[0] == "format" && tok.size() >= 2) {
      format = tok[1] == "ascii"                  ? 0
               : tok[1] == "binary_little_endian" ? 1
               : tok[1] == "binary_big_endian"    ? 2
                                                  : -1;
      if (format < 0) fail(file, where + "unknown format '" + std::string(tok[1]) + "'");
    } else if (tok[0] == "element" && tok.size() == 3) {
      std::size_t n = 0;
      const auto r = std::from_chars(tok[2].data(), tok[2].data() + tok[2].size(), n);
      if (r.ec != std::errc() || r.ptr != tok[2].data() + tok[2].size())
        fail(file, where + "bad element count");
      check_count(file, n, (std::string(tok[1]) + " elements").c_str());
      elements.push_back({std::string(tok[1]), n, {}});
    } else if (tok[0] == "property" && !elements.empty()) {
      PlyProperty p;
      const bool list = tok.size() == 5 && tok[1] == "list";
      if (list) {
        p.list = true;
        if (!ply_type(tok[2], p.count_type) || !ply_type(tok[3], p.type))
          fail(file, where + "unknown type");
        p.name = std::string(tok[4]);
      } else {
        if (tok.size() != 3 || !ply_type(tok[1], p.type)) fail(file, where + "bad property");
        p.name = std::string(tok[2]);
      }
      elements.back().properties.push_back(p);
    } else {
      fail(file, where + "unexpected '" + std::string(line) + "'");
    }
  }
  if (format < 0) fail(file, "PLY header has no format line");
  return elements;
}

PlyData read_ply(const std::filesystem::path& file, const std::string& data, double scale) {
  int format = 0;
  std::size_t body = 0;
  const std::vector<PlyElement> elements = ply_header(file, data, format, body);
  PlyCursor cur{file, data, body, format};
  PlyData out;
  for (const PlyElement& e : elements) {
    // A binary element of fixed size must fit in the rest of the file (huge counts).
    if (format != 0 &&
        std::none_of(e.properties.begin(), e.properties.end(), [](auto& p) { return p.list; })) {
      std::size_t bytes = 0;
      for (const auto& p : e.properties) bytes += static_cast<std::size_t>(ply_size(p.type));
      if (bytes * e.count > data.size() - cur.pos) {
        fail(file, "truncated PLY: " + std::to_string(e.count) + " " + e.name + " elements need " +
                       std::to_string(bytes * e.count) + " bytes, " +
                       std::to_string(data.size() - cur.pos) + " left");
      }
    }
    // Columns of x, y, z and nx, ny, nz by name (any order), -1 if absent.
    std::array<int, 6> col{-1, -1, -1, -1, -1, -1};
    int iface = -1;
    static const std::array<const char*, 6> kNames = {"x", "y", "z", "nx", "ny", "nz"};
    for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
      const std::string& n = e.properties[static_cast<std::size_t>(k)].name;
      for (std::size_t c = 0; c < 6; ++c) {
        if (n == kNames[c]) col[c] = k;
      }
      if (n == "vertex_indices" || n == "vertex_index") iface = k;
    }
    const bool vertex = e.name == "vertex";
    if (vertex && (col[0] < 0 || col[1] < 0 || col[2] < 0)) {
      fail(file, "PLY vertex element without x, y, z");
    }
    const bool has_normals = col[3] >= 0 && col[4] >= 0 && col[5] >= 0;
    std::vector<double> row(e.properties.size(), 0.0);
    std::vector<std::uint32_t> poly;
    for (std::size_t i = 0; i < e.count; ++i) {
      poly.clear();
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        if (!p.list) {
          row[k] = cur.next(p.type);
          continue;
        }
        const double c = cur.next(p.count_type);
        if (!(c >= 0.0) || c > 1e6)
          fail(file, "PLY " + e.name + " " + std::to_string(i) + ": bad list length");
        for (int j = 0; j < static_cast<int>(c); ++j) {
          const double v = cur.next(p.type);
          if (static_cast<int>(k) == iface)
            poly.push_back(static_cast<std::uint32_t>(std::max(0.0, v)));
          if (static_cast<int>(k) == iface && !(v >= 0.0))
            fail(file, "PLY face " + std::to_string(i) + ": negative index");
        }
      }
      if (vertex) {
        auto at = [&](std::size_t c) { return row[static_cast<std::size_t>(col[c])]; };
        const double xyz[3] = {at(0), at(1), at(2)};
        out.points.push_back(vertex_or_fail(file, xyz, scale, i));
        if (has_normals) {
          const Eigen::Vector3d nrm(at(3), at(4), at(5));
          if (!nrm.allFinite() || nrm.norm() < 1e-12)
            fail(file, "vertex " + std::to_string(i) + ": zero or non-finite normal");
          out.normals.push_back(nrm.normalized());
        }
      } else if (e.name == "face" && iface >= 0) {
        if (poly.size() < 3)
          fail(file, "PLY face " + std::to_string(i) + " has fewer than 3 vertices");
        for (std::size_t k = 1; k + 1 < poly.size(); ++k)
          out.triangles.push_back({poly[0], poly[k], poly[k + 1]});
      }
    }
  }
  for (std::size_t t = 0; t < out.triangles.size(); ++t) {
    for (auto v : out.triangles[t]) {
      if (v >= out.points.size())
        fail(file, "PLY face " + std::to_string(t) + ": vertex index " + std::to_string(v) +
                       " out of range");
    }
  }
  return out;
}

template <class T>
void put(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s.append(b, sizeof(T));
}

void write_file(const std::filesystem::path& file, const std::string& data) {
  std::ofstream out(file, std::ios::binary);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  if (!out) fail(file, "cannot write");
}

}  // namespace

TriangleMesh read_mesh(const std::filesystem::path& file, double scale) {
  if (!std::isfinite(scale) || !(scale > 0.0)) fail(file, "scale must be finite and > 0");
  const std::string ext = lower_extension(file);
  if (ext != ".stl" && ext != ".ply" && ext != ".obj") {
    fail(file, "unknown mesh format '" + ext + "' (known: .stl, .ply, .obj)");
  }
  const std::string data = read_all(file);
  TriangleMesh m;
  if (ext == ".stl") {
    m = read_stl(file, data, scale);
  } else if (ext == ".obj") {
    m = read_obj(file, data, scale);
  } else {
    PlyData p = read_ply(file, data, scale);
    m.vertices = std::move(p.points);
    m.triangles = std::move(p.triangles);
  }
  m.report.triangles_read = m.triangles.size();
  clean_mesh(m, file.string());
  return m;
}

PointCloud read_point_cloud(const std::filesystem::path& file, double scale) {
  if (!std::isfinite(scale) || !(scale > 0.0)) fail(file, "scale must be finite and > 0");
  const std::string ext = lower_extension(file);
  const std::string data = read_all(file);
  PointCloud c;
  if (ext == ".ply") {
    PlyData p = read_ply(file, data, scale);
    c.points = std::move(p.points);
    c.normals = std::move(p.normals);
  } else if (ext == ".xyz" || ext == ".txt") {
    Lines lines{data};
    std::string_view line;
    std::vector<std::string_view> tok;
    while (lines.next(line)) {
      if (const auto hash = line.find('#'); hash != std::string_view::npos)
        line = line.substr(0, hash);
      tokens(line, tok);
      if (tok.empty()) continue;
      double d[6];
      const bool ok = (tok.size() == 3 || tok.size() == 6) &&
                      std::all_of(tok.begin(), tok.end(), [&, k = 0](std::string_view t) mutable {
                        return parse_double(t, d[k++]);
                      });
      if (!ok) fail(file, "line " + std::to_string(lines.number) + ": expected 3 or 6 numbers");
      if (!c.points.empty() && (tok.size() == 6) != !c.normals.empty()) {
        fail(file, "line " + std::to_string(lines.number) + ": normals on some lines only");
      }
      c.points.push_back(vertex_or_fail(file, d, scale, c.points.size()));
      check_count(file, c.points.size(), "points");
      if (tok.size() == 6) {
        const Eigen::Vector3d n(d[3], d[4], d[5]);
        if (!n.allFinite() || n.norm() < 1e-12)
          fail(file, "line " + std::to_string(lines.number) + ": zero or non-finite normal");
        c.normals.push_back(n.normalized());
      }
    }
  } else {
    fail(file, "unknown point-cloud format '" + ext + "' (known: .ply, .xyz)");
  }
  if (c.points.size() < kMinCloudPoints) {
    fail(file, "a point cloud needs at least " + std::to_string(kMinCloudPoints) + " points, got " +
                   std::to_string(c.points.size()));
  }
  return c;
}

void write_ply(const std::filesystem::path& file, const TriangleMesh& mesh) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                  std::to_string(mesh.vertices.size()) +
                  "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                  std::to_string(mesh.triangles.size()) +
                  "\nproperty list uchar uint vertex_indices\nend_header\n";
  for (const auto& v : mesh.vertices) put(s, v.x()), put(s, v.y()), put(s, v.z());
  for (const auto& t : mesh.triangles) {
    put(s, std::uint8_t{3});
    for (auto i : t) put(s, i);
  }
  write_file(file, s);
}

void write_ply(const std::filesystem::path& file, const PointCloud& cloud) {
  const bool normals = !cloud.normals.empty();
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                  std::to_string(cloud.points.size()) +
                  "\nproperty double x\nproperty double y\nproperty double z\n" +
                  (normals ? "property double nx\nproperty double ny\nproperty double nz\n" : "") +
                  "end_header\n";
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    for (int k = 0; k < 3; ++k) put(s, cloud.points[i][k]);
    if (normals)
      for (int k = 0; k < 3; ++k) put(s, cloud.normals[i][k]);
  }
  write_file(file, s);
}

void write_stl(const std::filesystem::path& file, const TriangleMesh& mesh) {
  std::string s(80, ' ');
  s.replace(0, 24, "ppfc binary STL (metres)");
  put(s, static_cast<std::uint32_t>(mesh.triangles.size()));
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d n = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).normalized();
    for (int k = 0; k < 3; ++k) put(s, static_cast<float>(n[k]));
    for (auto i : t)
      for (int k = 0; k < 3; ++k) put(s, static_cast<float>(mesh.vertices[i][k]));
    put(s, std::uint16_t{0});
  }
  write_file(file, s);
}

void write_obj(const std::filesystem::path& file, const TriangleMesh& mesh) {
  std::ostringstream s;
  s.precision(17);
  s << "# ppfc OBJ (metres)\n";
  for (const auto& v : mesh.vertices) s << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const auto& t : mesh.triangles)
    s << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  write_file(file, s.str());
}

}  // namespace ppfc::sim
