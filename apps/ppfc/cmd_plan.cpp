// `ppfc plan`: a print path planned on a scanned surface (docs/mesh.md "Planning"),
// written as the path CSV of docs/path.md.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "ppfc/problems/path.hpp"
#include "ppfc/sim/planner.hpp"

namespace {

struct PlanCliOptions {
  std::string surface;
  std::string pattern = "raster";
  std::vector<double> region{0.0, 0.0, 28.0, 28.0};  // [mm] c_u, c_v, W, L
  std::vector<double> frame{0.45, 0.0, 0.40, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0};
  double spacing = 2.0;        // [mm]
  double point_spacing = 1.0;  // [mm]
  double height = 0.8;         // [mm]
  double scale = 1.0;
  std::string region_patch;  // a mesh file: the region instead of --region
  std::string out;
};

int run_plan(const PlanCliOptions& o) {
  if (o.region.size() != 4)
    throw ppfc::app::UsageError("--region expects 4 numbers: cu,cv,W,L [mm]");
  if (o.frame.size() != 6 && o.frame.size() != 9) {
    throw ppfc::app::UsageError("--frame expects ox,oy,oz,nx,ny,nz[,ux,uy,uz] [m]");
  }
  ppfc::sim::ProjectionFrame frame;
  frame.origin = {o.frame[0], o.frame[1], o.frame[2]};
  frame.normal = {o.frame[3], o.frame[4], o.frame[5]};
  if (o.frame.size() == 9) frame.u_direction = {o.frame[6], o.frame[7], o.frame[8]};
  ppfc::sim::PlanOptions p;
  try {
    p.pattern = ppfc::sim::plan_pattern_from_string(o.pattern);
  } catch (const std::invalid_argument& e) {
    throw ppfc::app::UsageError(std::string("--pattern: ") + e.what());
  }
  p.center_u = 1e-3 * o.region[0];
  p.center_v = 1e-3 * o.region[1];
  p.width = 1e-3 * o.region[2];
  p.length = 1e-3 * o.region[3];
  p.spacing = 1e-3 * o.spacing;
  p.point_spacing = 1e-3 * o.point_spacing;
  p.height = 1e-3 * o.height;
  const auto surface = ppfc::sim::load_scanned_surface(o.surface, frame, o.scale);
  if (!o.region_patch.empty()) {
    p.region_patch = ppfc::sim::load_scanned_surface(o.region_patch, frame, o.scale);
    if (dynamic_cast<const ppfc::sim::MeshSurface*>(p.region_patch.get()) == nullptr) {
      throw ppfc::app::UsageError("--region-patch " + o.region_patch +
                                  ": a mesh (.stl, .obj or a .ply with faces), not a point cloud");
    }
  }
  if (const auto* mesh = dynamic_cast<const ppfc::sim::MeshSurface*>(surface.get())) {
    std::cerr << "ppfc plan: " << o.surface << ": " << mesh->mesh().report.summary() << "\n";
  }
  const ppfc::problems::Path path = ppfc::sim::plan_path(*surface, p);
  ppfc::problems::write_path_csv(path, o.out);
  std::cerr << "ppfc plan: " << path.num_points() << " points, " << path.length() * 1e3
            << " mm of path -> " << o.out << "\n";
  return 0;
}

const ppfc::app::CommandRegistration kPlanCommand{ppfc::app::Command{
    "plan", "Plan a print path (raster, spiral, contour) on a mesh or point-cloud scan",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<PlanCliOptions>();
      sub.add_option("--surface", o->surface, "Scan: .stl/.ply/.obj mesh or .ply/.xyz point cloud")
          ->required();
      sub.add_option("--pattern", o->pattern, "raster | spiral | contour (default raster)");
      sub.add_option("--region", o->region,
                     "Region in the projection frame: cu,cv,W,L [mm] (centre, extent along u, "
                     "along v; default 0,0,28,28)")
          ->delimiter(',')
          ->expected(4);
      sub.add_option("--region-patch", o->region_patch,
                     "Region as a mesh patch (a piece of the scan, same frame and --scale): "
                     "the raster covers the part under it instead of --region")
          ->check(CLI::ExistingFile);
      sub.add_option("--frame", o->frame,
                     "Projection frame: ox,oy,oz,nx,ny,nz[,ux,uy,uz] [m] (origin, normal towards "
                     "the viewer, u direction; default 0.45,0,0.40,0,0,1,1,0,0)")
          ->delimiter(',');
      sub.add_option("--spacing", o->spacing, "Between lines / rings / contours [mm] (default 2)")
          ->check(ppfc::app::positive_finite());
      sub.add_option("--point-spacing", o->point_spacing,
                     "Largest distance between points [mm] (default 1)")
          ->check(ppfc::app::positive_finite());
      sub.add_option("--height", o->height,
                     "Above the surface along its normal [mm] (default 0.8)");
      sub.add_option("--scale", o->scale, "Multiplies the file's coordinates (0.001: a file in mm)")
          ->check(ppfc::app::positive_finite());
      sub.add_option("--out", o->out, "The path CSV to write (docs/path.md)")->required();
      return [o] { return run_plan(*o); };
    }}};

}  // namespace
