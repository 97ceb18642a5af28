#pragma once
// Scanned surfaces as data (docs/mesh.md): triangle meshes (STL ascii/binary, PLY
// ascii/binary, OBJ) and point clouds (PLY, XYZ), read strictly and repaired in a
// documented way. Every error is a MeshError whose message starts with the file name.
//
// Reading a mesh (read_mesh) then clean_mesh():
//   - refused: an empty file or one without triangles, a truncated file, counts beyond
//     kMaxMeshElements or beyond what the file's size can hold, a non-finite vertex, an
//     index out of range, a malformed line/header;
//   - repaired (counted in MeshReport): vertices with identical coordinates merged (STL
//     stores triangle soups), degenerate triangles (a repeated vertex, or an area below
//     1e-12 of the bounding box diagonal squared) dropped, duplicate triangles (the same
//     three vertices in any order) dropped, polygons of OBJ/PLY fan-triangulated;
//   - orientation: triangles are flipped to agree with their neighbours across every
//     manifold edge (breadth first over each connected component); a closed component is
//     then turned outward (positive signed volume), an open one keeps the orientation of
//     the larger part (by area) of its triangles as read;
//   - accepted and counted: boundary edges (holes, the rim of a partial scan: a ray
//     through a hole misses) and non-manifold edges (> 2 triangles; they do not join
//     components for the orientation).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace ppfc::sim {

class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Vertex and triangle counts above this are refused (a header claiming 4e9 faces).
inline constexpr std::size_t kMaxMeshElements = std::size_t{50'000'000};

struct MeshReport {
  std::size_t triangles_read = 0;
  std::size_t vertices_merged = 0;
  std::size_t degenerate_removed = 0;
  std::size_t duplicates_removed = 0;
  std::size_t triangles_flipped = 0;  // to make the winding consistent / outward
  std::size_t boundary_edges = 0;
  std::size_t non_manifold_edges = 0;
  std::size_t components = 0;
  [[nodiscard]] std::string summary() const;
};

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;                // [m]
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from outside
  MeshReport report;
};

struct PointCloud {
  std::vector<Eigen::Vector3d> points;   // [m]
  std::vector<Eigen::Vector3d> normals;  // empty, or one unit normal per point
};

/// Reads an .stl, .ply or .obj file (by extension, case-insensitive) and cleans it.
/// `scale` multiplies the coordinates (0.001 for a file in millimetres).
[[nodiscard]] TriangleMesh read_mesh(const std::filesystem::path& file, double scale = 1.0);
/// The repairs above, in place; `source` names the mesh in errors (no triangle left).
void clean_mesh(TriangleMesh& mesh, const std::string& source);

/// Reads a .ply (vertex x, y, z and optionally nx, ny, nz; faces ignored) or an .xyz
/// text file (3 or 6 numbers per line, '#' comments). Refuses empty files, non-finite
/// values, zero normals and fewer than kMinCloudPoints points.
[[nodiscard]] PointCloud read_point_cloud(const std::filesystem::path& file, double scale = 1.0);
inline constexpr std::size_t kMinCloudPoints = 16;

/// Writers for the project's own test inputs: binary little-endian PLY (mesh and cloud,
/// the cloud's normals if any), binary STL and ascii OBJ.
void write_ply(const std::filesystem::path& file, const TriangleMesh& mesh);
void write_ply(const std::filesystem::path& file, const PointCloud& cloud);
void write_stl(const std::filesystem::path& file, const TriangleMesh& mesh);
void write_obj(const std::filesystem::path& file, const TriangleMesh& mesh);

}  // namespace ppfc::sim
