// clean_mesh (ppfc/sim/mesh.hpp): merge identical vertices, drop degenerate and
// duplicate triangles, make the winding consistent and outward, count holes and
// non-manifold edges. Sort-based (no hashing of doubles): O(n log n).
#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <string>
#include <tuple>
#include <vector>

#include "ppfc/sim/mesh.hpp"

namespace ppfc::sim {

std::string MeshReport::summary() const {
  return std::to_string(triangles_read) + " triangles read, " + std::to_string(vertices_merged) +
         " vertices merged, " + std::to_string(degenerate_removed) + " degenerate and " +
         std::to_string(duplicates_removed) + " duplicate triangles removed, " +
         std::to_string(triangles_flipped) + " flipped, " + std::to_string(boundary_edges) +
         " boundary edges, " + std::to_string(non_manifold_edges) + " non-manifold edges, " +
         std::to_string(components) + " components";
}

namespace {

using Tri = std::array<std::uint32_t, 3>;

void merge_vertices(TriangleMesh& m) {
  const std::size_t n = m.vertices.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  auto key = [&](std::uint32_t i) {
    const auto& v = m.vertices[i];
    return std::make_tuple(v.x(), v.y(), v.z());
  };
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return key(a) < key(b); });
  std::vector<std::uint32_t> remap(n);
  std::vector<Eigen::Vector3d> merged;
  merged.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (k == 0 || key(order[k]) != key(order[k - 1])) merged.push_back(m.vertices[order[k]]);
    remap[order[k]] = static_cast<std::uint32_t>(merged.size() - 1);
  }
  m.report.vertices_merged += n - merged.size();
  m.vertices = std::move(merged);
  for (Tri& t : m.triangles) {
    for (auto& i : t) i = remap[i];
  }
}

void drop_degenerate_and_duplicates(TriangleMesh& m) {
  Eigen::Vector3d lo = m.vertices.front(), hi = m.vertices.front();
  for (const auto& v : m.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double min_area2 = std::pow(1e-12 * (hi - lo).squaredNorm(), 2);
  std::vector<Tri> kept;
  kept.reserve(m.triangles.size());
  for (const Tri& t : m.triangles) {
    const Eigen::Vector3d& a = m.vertices[t[0]];
    const double area2 = 0.25 * (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a).squaredNorm();
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || !(area2 > min_area2)) {
      ++m.report.degenerate_removed;
      continue;
    }
    kept.push_back(t);
  }
  // Duplicates: the same vertex set; the first one read is kept.
  std::vector<std::pair<Tri, std::uint32_t>> keys(kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) {
    Tri s = kept[i];
    std::sort(s.begin(), s.end());
    keys[i] = {s, static_cast<std::uint32_t>(i)};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<char> keep(kept.size(), 1);
  for (std::size_t i = 1; i < keys.size(); ++i) {
    if (keys[i].first == keys[i - 1].first) keep[keys[i].second] = 0;
  }
  m.triangles.clear();
  for (std::size_t i = 0; i < kept.size(); ++i) {
    if (keep[i]) {
      m.triangles.push_back(kept[i]);
    } else {
      ++m.report.duplicates_removed;
    }
  }
}

struct Edge {
  std::uint32_t a, b;  // a < b
  std::uint32_t tri;
  bool forward;  // the triangle runs a -> b
  bool operator<(const Edge& o) const { return std::tie(a, b, tri) < std::tie(o.a, o.b, o.tri); }
};

// Consistent winding over manifold edges, then outward per component.
void orient(TriangleMesh& m) {
  const std::size_t nt = m.triangles.size();
  std::vector<Edge> edges;
  edges.reserve(3 * nt);
  for (std::uint32_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = m.triangles[t][static_cast<std::size_t>(k)];
      const std::uint32_t v = m.triangles[t][static_cast<std::size_t>((k + 1) % 3)];
      edges.push_back({std::min(u, v), std::max(u, v), t, u < v});
    }
  }
  std::sort(edges.begin(), edges.end());
  // Neighbours across manifold edges: (other triangle, same direction?).
  std::vector<std::vector<std::pair<std::uint32_t, bool>>> adj(nt);
  std::vector<char> open(nt, 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) ++j;
    if (j - i == 1) {
      ++m.report.boundary_edges;
      open[edges[i].tri] = 1;
    } else if (j - i == 2) {
      const bool same = edges[i].forward == edges[i + 1].forward;
      adj[edges[i].tri].push_back({edges[i + 1].tri, same});
      adj[edges[i + 1].tri].push_back({edges[i].tri, same});
    } else {
      ++m.report.non_manifold_edges;
      for (std::size_t k = i; k < j; ++k) open[edges[k].tri] = 1;
    }
    i = j;
  }
  std::vector<int> flip(nt, -1);
  std::vector<std::uint32_t> component;
  for (std::uint32_t seed = 0; seed < nt; ++seed) {
    if (flip[seed] >= 0) continue;
    ++m.report.components;
    component.clear();
    std::queue<std::uint32_t> q;
    flip[seed] = 0;
    q.push(seed);
    bool closed = true;
    while (!q.empty()) {
      const std::uint32_t t = q.front();
      q.pop();
      component.push_back(t);
      closed = closed && !open[t];
      for (auto [s, same] : adj[t]) {
        if (flip[s] < 0) {
          flip[s] = flip[t] ^ static_cast<int>(same);
          q.push(s);
        }
      }
    }
    // Signed volume (closed) or area kept as read vs flipped (open) decides the side.
    double volume = 0.0, area_kept = 0.0, area_flipped = 0.0;
    for (auto t : component) {
      const auto& T = m.triangles[t];
      const Eigen::Vector3d &a = m.vertices[T[0]], &b = m.vertices[T[1]], &c = m.vertices[T[2]];
      const double sign = flip[t] ? -1.0 : 1.0;
      volume += sign * a.dot(b.cross(c));
      (flip[t] ? area_flipped : area_kept) += (b - a).cross(c - a).norm();
    }
    const bool invert = closed ? volume < 0.0 : area_flipped > area_kept;
    for (auto t : component) {
      if ((flip[t] != 0) != invert) {
        std::swap(m.triangles[t][1], m.triangles[t][2]);
        ++m.report.triangles_flipped;
      }
    }
  }
}

}  // namespace

void clean_mesh(TriangleMesh& mesh, const std::string& source) {
  if (mesh.vertices.empty() || mesh.triangles.empty()) {
    throw MeshError(source + ": no triangles (empty mesh)");
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (auto i : mesh.triangles[t]) {
      if (i >= mesh.vertices.size()) {
        throw MeshError(source + ": triangle " + std::to_string(t) + ": vertex index " +
                        std::to_string(i) + " out of range");
      }
    }
  }
  merge_vertices(mesh);
  drop_degenerate_and_duplicates(mesh);
  if (mesh.triangles.empty()) {
    throw MeshError(source + ": every triangle is degenerate (" +
                    std::to_string(mesh.report.degenerate_removed) + " removed)");
  }
  orient(mesh);
}

}  // namespace ppfc::sim
