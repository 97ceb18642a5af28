// PointCloudSurface and estimate_normals (ppfc/sim/mesh_surface.hpp) on a nanoflann
// kd-tree.
#include <nanoflann.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <queue>
#include <string>
#include <vector>

#include "ppfc/sim/mesh_surface.hpp"

namespace ppfc::sim {
namespace {

struct CloudAdaptor {
  const std::vector<Eigen::Vector3d>* points;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return points->size(); }
  [[nodiscard]] double kdtree_get_pt(std::size_t i, std::size_t d) const {
    return (*points)[i][static_cast<Eigen::Index>(d)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*box*/) const {
    return false;
  }
};
using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>,
                                        CloudAdaptor, 3>;

// k nearest points in fixed storage (no allocation per query).
struct Knn {
  std::array<std::uint32_t, kMaxCloudNeighbours> index{};
  std::array<double, kMaxCloudNeighbours> d2{};
  std::size_t n = 0;
  void search(const KdTree& tree, const Eigen::Vector3d& p, int k) {
    n = tree.knnSearch(p.data(), static_cast<std::size_t>(k), index.data(), d2.data());
  }
};

Eigen::Vector3d pca_normal(const std::vector<Eigen::Vector3d>& pts, const Knn& knn) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < knn.n; ++j) mean += pts[knn.index[j]];
  mean /= static_cast<double>(knn.n);
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (std::size_t j = 0; j < knn.n; ++j) {
    const Eigen::Vector3d d = pts[knn.index[j]] - mean;
    C += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  return es.eigenvectors().col(0);  // smallest eigenvalue
}

}  // namespace

std::vector<Eigen::Vector3d> estimate_normals(const std::vector<Eigen::Vector3d>& points,
                                              int neighbours, const Eigen::Vector3d& view) {
  if (points.size() < kMinCloudPoints || neighbours < 3 || neighbours > kMaxCloudNeighbours) {
    throw SurfaceError("estimate_normals: needs at least " + std::to_string(kMinCloudPoints) +
                       " points and 3 to 64 neighbours");
  }
  const CloudAdaptor adaptor{&points};
  const KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  const std::size_t n = points.size();
  const int k = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(neighbours), n));
  std::vector<Eigen::Vector3d> normals(n);
  std::vector<std::vector<std::uint32_t>> graph(n);
  Knn knn;
  for (std::size_t i = 0; i < n; ++i) {
    knn.search(tree, points[i], k);
    normals[i] = pca_normal(points, knn);
    graph[i].assign(knn.index.begin(), knn.index.begin() + static_cast<std::ptrdiff_t>(knn.n));
  }
  // Orientation: Prim's minimum spanning tree on 1 - |n_i . n_j| (the symmetric
  // k-neighbour graph), each part seeded at its point furthest along `view`.
  for (std::size_t i = 0; i < n; ++i) {
    for (auto j : graph[i]) {
      if (j != i) graph[j].push_back(static_cast<std::uint32_t>(i));
    }
  }
  std::vector<char> done(n, 0);
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
  std::sort(order.begin(), order.end(),
            [&](auto a, auto b) { return points[a].dot(view) > points[b].dot(view); });
  using Item = std::pair<double, std::pair<std::uint32_t, std::uint32_t>>;  // cost, (to, from)
  for (auto seed : order) {
    if (done[seed]) continue;
    if (normals[seed].dot(view) < 0) normals[seed] = -normals[seed];
    std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
    q.push({0.0, {seed, seed}});
    while (!q.empty()) {
      const auto [cost, edge] = q.top();
      q.pop();
      const auto [to, from] = edge;
      if (done[to]) continue;
      done[to] = 1;
      if (to != from && normals[to].dot(normals[from]) < 0) normals[to] = -normals[to];
      for (auto j : graph[to]) {
        if (!done[j]) q.push({1.0 - std::abs(normals[to].dot(normals[j])), {j, to}});
      }
    }
  }
  return normals;
}

struct PointCloudSurface::Index {
  PointCloud cloud;
  PointCloudOptions options;
  CloudAdaptor adaptor;
  std::unique_ptr<KdTree> tree;
  double h = 0.0;        // median nearest-neighbour spacing
  double support = 0.0;  // the surface exists within this of a point
  double sigma2 = 0.0;
  Eigen::Vector3d lo, hi;

  // f and its weighted normal at x; false beyond the support.
  bool implicit(const Eigen::Vector3d& x, double& f, Eigen::Vector3d& normal,
                double& nearest) const {
    Knn knn;
    knn.search(*tree, x, options.surface_neighbours);
    nearest = std::sqrt(knn.d2[0]);
    if (nearest > support) {
      const Eigen::Vector3d& p = cloud.points[knn.index[0]];
      f = cloud.normals[knn.index[0]].dot(x - p) < 0 ? -nearest : nearest;
      normal = cloud.normals[knn.index[0]];
      return false;
    }
    double sw = 0.0, sf = 0.0;
    Eigen::Vector3d sn = Eigen::Vector3d::Zero();
    for (std::size_t j = 0; j < knn.n; ++j) {
      const double w = std::exp(-knn.d2[j] / sigma2);
      const auto i = knn.index[j];
      sw += w;
      sf += w * cloud.normals[i].dot(x - cloud.points[i]);
      sn += w * cloud.normals[i];
    }
    f = sf / sw;
    normal = sn.normalized();
    return true;
  }
};

PointCloudSurface::PointCloudSurface(PointCloud cloud, const ProjectionFrame& frame,
                                     const PointCloudOptions& options) {
  if (cloud.points.size() < kMinCloudPoints) {
    throw SurfaceError("a point cloud needs at least " + std::to_string(kMinCloudPoints) +
                       " points, got " + std::to_string(cloud.points.size()));
  }
  if (options.normal_neighbours < 3 || options.surface_neighbours < 1 ||
      options.normal_neighbours > kMaxCloudNeighbours ||
      options.surface_neighbours > kMaxCloudNeighbours || !(options.support_spacings > 0) ||
      !(options.smoothing_spacings > 0)) {
    throw SurfaceError(
        "point cloud options: neighbours in [3, 64], support and smoothing spacings > 0 required");
  }
  auto index = std::make_shared<Index>();
  index->options = options;
  index->options.surface_neighbours = static_cast<int>(std::min<std::size_t>(
      static_cast<std::size_t>(options.surface_neighbours), cloud.points.size()));
  if (cloud.normals.empty()) {
    cloud.normals = estimate_normals(cloud.points, options.normal_neighbours, frame.normal);
  } else if (cloud.normals.size() != cloud.points.size()) {
    throw SurfaceError("point cloud: " + std::to_string(cloud.normals.size()) + " normals for " +
                       std::to_string(cloud.points.size()) + " points");
  }
  index->cloud = std::move(cloud);
  const auto& P = index->cloud.points;
  index->adaptor = CloudAdaptor{&index->cloud.points};
  index->tree =
      std::make_unique<KdTree>(3, index->adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  std::vector<double> nn(P.size());
  Knn knn;
  index->lo = index->hi = P.front();
  for (std::size_t i = 0; i < P.size(); ++i) {
    knn.search(*index->tree, P[i], 2);
    nn[i] = std::sqrt(knn.d2[1]);
    index->lo = index->lo.cwiseMin(P[i]);
    index->hi = index->hi.cwiseMax(P[i]);
  }
  std::nth_element(nn.begin(), nn.begin() + static_cast<std::ptrdiff_t>(nn.size() / 2), nn.end());
  index->h = nn[nn.size() / 2];
  if (!(index->h > 0.0))
    throw SurfaceError("point cloud: most points are duplicates (zero spacing)");
  index->support = options.support_spacings * index->h;
  index->sigma2 = std::pow(options.smoothing_spacings * index->h, 2);
  set_frame(frame, index->lo, index->hi);
  index_ = std::move(index);
}

std::unique_ptr<Surface> PointCloudSurface::clone() const {
  return std::make_unique<PointCloudSurface>(*this);
}
double PointCloudSurface::spacing() const {
  return index_->h;
}
const PointCloud& PointCloudSurface::cloud() const {
  return index_->cloud;
}

Eigen::Vector3d PointCloudSurface::normal_at(const Eigen::Vector3d& p) const {
  double f = 0.0, nearest = 0.0;
  Eigen::Vector3d n;
  (void)index_->implicit(p, f, n, nearest);
  return n;
}

double PointCloudSurface::signed_distance(const Eigen::Vector3d& p) const {
  double f = 0.0, nearest = 0.0;
  Eigen::Vector3d n;
  (void)index_->implicit(p, f, n, nearest);
  return f;
}

bool PointCloudSurface::intersect_ray(const Eigen::Vector3d& origin,
                                      const Eigen::Vector3d& direction, double& t,
                                      Eigen::Vector3d& point, Eigen::Vector3d& normal) const {
  const double len = direction.norm();
  if (!origin.allFinite() || !std::isfinite(len) || !(len > 1e-300)) return false;
  const Eigen::Vector3d d = direction / len;
  const Index& I = *index_;
  // The ray's stretch through the bounding box grown by the support.
  const Eigen::Vector3d lo = I.lo.array() - I.support, hi = I.hi.array() + I.support;
  double s0 = 0.0, s1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-300) {
      if (origin[k] < lo[k] || origin[k] > hi[k]) return false;
      continue;
    }
    double a = (lo[k] - origin[k]) / d[k], b = (hi[k] - origin[k]) / d[k];
    if (a > b) std::swap(a, b);
    s0 = std::max(s0, a);
    s1 = std::min(s1, b);
  }
  if (s0 > s1) return false;
  const double min_step = 0.05 * I.h;
  double s = s0, f_prev = 0.0, s_prev = 0.0;
  bool have_prev = false;
  Eigen::Vector3d n;
  for (int it = 0; it < 100000 && s <= s1; ++it) {
    double f = 0.0, nearest = 0.0;
    const bool inside = I.implicit(origin + s * d, f, n, nearest);
    if (!inside) {
      have_prev = false;
      s += std::max(nearest - I.support, min_step);
      continue;
    }
    if (have_prev && (f_prev > 0) != (f > 0)) {
      double a = s_prev, b = s, fa = f_prev;
      for (int k = 0; k < 60 && b - a > 1e-12; ++k) {  // bisection to ~1e-12 m
        const double m = 0.5 * (a + b);
        double fm = 0.0;
        if (!I.implicit(origin + m * d, fm, n, nearest)) break;
        if ((fm > 0) == (fa > 0)) {
          a = m;
          fa = fm;
        } else {
          b = m;
        }
      }
      const double sh = 0.5 * (a + b);
      t = sh / len;
      point = origin + sh * d;
      double fh = 0.0;
      (void)I.implicit(point, fh, normal, nearest);
      return true;
    }
    if (f == 0.0) {
      t = s / len;
      point = origin + s * d;
      normal = n;
      return true;
    }
    have_prev = true;
    f_prev = f;
    s_prev = s;
    s += std::max(0.5 * std::abs(f), min_step);
  }
  return false;
}

}  // namespace ppfc::sim
