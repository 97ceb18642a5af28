// surface.scan of a scenario (docs/scenario.md, docs/mesh.md): read and written here so
// that scenario_reader.cpp stays within its size.
#include "scenario_json.hpp"

namespace ppfc::sim::detail {

void read_scan(Reader r, ScanParams& c, bool required, const std::filesystem::path& base) {
  r.string("file", c.file);
  if (required && c.file.empty()) r.fail_at(r.child("file"), "required for surface.shape \"scan\"");
  if (!c.file.empty()) c.file = resolve_file(c.file, base);
  r.string("true_file", c.true_file);
  if (!c.true_file.empty()) c.true_file = resolve_file(c.true_file, base);
  r.number(
      "scale", c.scale, [](double x) { return x > 0.0; }, "must be > 0");
  Reader f = r.object("frame");
  f.vec3("origin", c.frame_origin);
  f.vec3("normal", c.frame_normal, true);
  f.vec3("u_direction", c.frame_u_direction, true);
  f.finish();
  const Eigen::Vector3d n = c.frame_normal.normalized();
  if ((c.frame_u_direction - c.frame_u_direction.dot(n) * n).norm() <
      1e-6 * c.frame_u_direction.norm()) {
    f.fail_at(f.child("u_direction"), "must not be parallel to frame.normal");
  }
  r.finish();
}

ojson scan_json(const ScanParams& c) {
  const auto vec3_json = [](const Eigen::Vector3d& v) {
    return ojson::array({v.x(), v.y(), v.z()});
  };
  ojson j{{"file", c.file}};
  if (!c.true_file.empty()) j["true_file"] = c.true_file;
  j["scale"] = c.scale;
  j["frame"] = ojson{{"origin", vec3_json(c.frame_origin)},
                     {"normal", vec3_json(c.frame_normal)},
                     {"u_direction", vec3_json(c.frame_u_direction)}};
  return j;
}

}  // namespace ppfc::sim::detail
