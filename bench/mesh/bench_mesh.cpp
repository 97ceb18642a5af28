// Google Benchmark of the scanned surfaces (issue 19; targets: a 1M-triangle mesh loads
// and plans in <= 5 s, one ray cast <= 5 us, one closest point <= 5 us):
//   LoadAndPlan1M      read_mesh (binary PLY, ~1.0M triangles) + MeshSurface (BVH) +
//                      the default 28 x 28 mm raster planned on it
//   RayCast            MeshSurface::intersect_ray, a sensor-like ray 0.8-3 mm above the skin
//   ClosestPoint       MeshSurface::closest_point (Embree point query, exact on triangles)
//   ClosestVertexKdTree the nearest VERTEX by a nanoflann kd-tree (not a closest point on
//                      the mesh: the alternative weighed for the library choice)
//   PointCloudRayCast  PointCloudSurface::intersect_ray on the forearm scan
// Run: build/bench/mesh/bench_mesh --benchmark_min_time=0.2
#include <benchmark/benchmark.h>
#include <nanoflann.hpp>

#include <filesystem>
#include <random>
#include <vector>

#include "ppfc/sim/mesh_shapes.hpp"
#include "ppfc/sim/planner.hpp"

namespace {

using namespace ppfc::sim;  // NOLINT
using Eigen::Vector3d;

const Vector3d kCenter(0.45, 0.0, 0.365);
const ProjectionFrame kFrame{Vector3d(0.45, 0, 0.40), Vector3d::UnitZ(), Vector3d::UnitX()};

// The forearm at 1024 x 490 quads: 1,003,520 triangles, written once.
const std::filesystem::path& million_file() {
  static const std::filesystem::path f = [] {
    const auto p = std::filesystem::temp_directory_path() / "ppfc_bench_forearm_1M.ply";
    write_ply(p, make_forearm_mesh(kCenter, 1024, 490));
    return p;
  }();
  return f;
}

const MeshSurface& million_surface() {
  static const MeshSurface s(read_mesh(million_file()), kFrame);
  return s;
}

// Sensor-like queries: points 0.8-3 mm above the top of the arm.
std::vector<Vector3d> queries(const Surface& s) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.014, 0.014), h(0.0008, 0.003);
  std::vector<Vector3d> q;
  for (int i = 0; i < 1024; ++i) {
    const double a = u(rng), b = u(rng);
    q.push_back(s.point(a, b) + h(rng) * s.normal(a, b));
  }
  return q;
}

void LoadAndPlan1M(benchmark::State& state) {
  (void)million_file();
  for (auto _ : state) {
    const MeshSurface s(read_mesh(million_file()), kFrame);
    benchmark::DoNotOptimize(plan_path(s, PlanOptions{}).num_points());
    state.counters["triangles"] = static_cast<double>(s.mesh().triangles.size());
  }
}
BENCHMARK(LoadAndPlan1M)->Unit(benchmark::kMillisecond)->Iterations(2);

void RayCast(benchmark::State& state) {
  const MeshSurface& s = million_surface();
  const auto q = queries(s);
  std::vector<Vector3d> down;  // along the inward normal, as the tool axis
  for (const Vector3d& p : q) down.push_back(-s.normal_at(p));
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % q.size();
    double t = 0;
    Vector3d hit, n;
    benchmark::DoNotOptimize(s.intersect_ray(q[k], down[k], t, hit, n));
  }
}
BENCHMARK(RayCast)->Unit(benchmark::kMicrosecond);

void ClosestPoint(benchmark::State& state) {
  const MeshSurface& s = million_surface();
  const auto q = queries(s);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(s.closest_point(q[i++ % q.size()]).distance);
}
BENCHMARK(ClosestPoint)->Unit(benchmark::kMicrosecond);

struct VertexAdaptor {
  const std::vector<Vector3d>* v;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return v->size(); }
  [[nodiscard]] double kdtree_get_pt(std::size_t i, std::size_t d) const {
    return (*v)[i][static_cast<Eigen::Index>(d)];
  }
  template <class B>
  bool kdtree_get_bbox(B& /*b*/) const {
    return false;
  }
};

void ClosestVertexKdTree(benchmark::State& state) {
  const MeshSurface& s = million_surface();
  const VertexAdaptor a{&s.mesh().vertices};
  using Tree =
      nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, VertexAdaptor>,
                                          VertexAdaptor, 3>;
  const Tree tree(3, a, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  const auto q = queries(s);
  std::size_t i = 0;
  for (auto _ : state) {
    std::uint32_t index = 0;
    double d2 = 0;
    benchmark::DoNotOptimize(tree.knnSearch(q[i++ % q.size()].data(), 1, &index, &d2));
  }
}
BENCHMARK(ClosestVertexKdTree)->Unit(benchmark::kMicrosecond);

void PointCloudRayCast(benchmark::State& state) {
  static const PointCloudSurface cloud(
      scan_from_above(make_forearm_mesh(kCenter), 0.425, 0.475, -0.05, 0.05, 5e-4, 1e-4, 1),
      kFrame);
  const auto q = queries(cloud);
  std::size_t i = 0;
  for (auto _ : state) {
    const Vector3d& p = q[i++ % q.size()];
    double t = 0;
    Vector3d hit, n;
    benchmark::DoNotOptimize(cloud.intersect_ray(p, -Vector3d::UnitZ(), t, hit, n));
  }
}
BENCHMARK(PointCloudRayCast)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
