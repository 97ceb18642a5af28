// `ppfc make-forearm`: the project's own scan inputs (docs/mesh.md): a forearm-like mesh
// (tapered elliptic section with bulges) and a noisy partial point-cloud scan of it.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "command.hpp"
#include "ppfc/sim/mesh_shapes.hpp"

namespace {

struct ForearmOptions {
  std::string out;
  int around = 512;
  int along = 320;
  double noise_mm = 0.1;
  double scan_spacing_mm = 0.5;
  unsigned long long seed = 1;
};

int run_make_forearm(const ForearmOptions& o) {
  const std::filesystem::path dir = ppfc::app::make_output_folder(o.out);
  const Eigen::Vector3d center(0.45, 0.0, 0.365);  // the top of the section at z = 0.40 m
  const ppfc::sim::TriangleMesh mesh = ppfc::sim::make_forearm_mesh(center, o.around, o.along);
  ppfc::sim::write_ply(dir / "forearm.ply", mesh);
  // The scan: from above, 50 mm wide and 100 mm along the arm (a partial view).
  const ppfc::sim::PointCloud cloud = ppfc::sim::scan_from_above(
      mesh, 0.425, 0.475, -0.05, 0.05, 1e-3 * o.scan_spacing_mm, 1e-3 * o.noise_mm, o.seed);
  ppfc::sim::write_ply(dir / "forearm_scan.ply", cloud);
  std::cerr << "ppfc make-forearm: " << (dir / "forearm.ply").string() << " ("
            << mesh.triangles.size() << " triangles), " << (dir / "forearm_scan.ply").string()
            << " (" << cloud.points.size() << " points, noise " << o.noise_mm << " mm)\n";
  return 0;
}

const ppfc::app::CommandRegistration kMakeForearmCommand{ppfc::app::Command{
    "make-forearm",
    "Write the project's forearm-like mesh and a noisy partial point-cloud scan of it",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<ForearmOptions>();
      sub.add_option("--out", o->out, "Folder for forearm.ply and forearm_scan.ply")->required();
      sub.add_option("--around", o->around, "Quads around the section (default 512)")
          ->check(CLI::Range(3, 100000));
      sub.add_option("--along", o->along, "Quads along the arm (default 320)")
          ->check(CLI::Range(1, 100000));
      sub.add_option("--noise", o->noise_mm, "Scan noise, standard deviation [mm] (default 0.1)")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--scan-spacing", o->scan_spacing_mm, "Scan grid spacing [mm] (default 0.5)")
          ->check(ppfc::app::positive_finite());
      sub.add_option("--seed", o->seed, "Noise seed (default 1)");
      return [o] { return run_make_forearm(*o); };
    }}};

}  // namespace
