// The true surface as MuJoCo geometry, the distance sensor by mj_ray and the tool's
// contact (issue 18, deliverable 4; docs/simulation.md "The MuJoCo plant"): MuJoCo's
// geoms agree with ppfc's surfaces ray by ray, the closed loop's sensor reads the
// plant's rays, the tool's contact has the scenario's stiffness.
#include <mujoco/mujoco.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <random>

#include "ppfc/kinematics/evaluate.hpp"
#include "ppfc/kinematics/panda.hpp"
#include "ppfc/sim/closed_loop.hpp"
#include "ppfc/sim/mesh_shapes.hpp"
#include "ppfc/sim/mesh_surface.hpp"
#include "ppfc/sim/mujoco_model.hpp"
#include "ppfc/sim/mujoco_plant.hpp"
#include "ppfc/sim/mujoco_surface.hpp"
#include "ppfc/sim/robot.hpp"
#include "ppfc/sim/sensor.hpp"
#include "ppfc/sim/variants.hpp"
#include "shared_dir.hpp"

namespace {

using Eigen::Vector3d;
using ppfc::kinematics::Chain;
using ppfc::sim::Surface;

// ppfc's reading along n from p: the distance sensor's convention (negative inside).
bool ppfc_cast(const Surface& s, const Vector3d& p, const Vector3d& n, double& t) {
  Vector3d hit, normal;
  if (s.signed_distance(p) < 0.0) {
    if (!s.intersect_ray(p, -n, t, hit, normal)) return false;
    t = -t;
    return true;
  }
  return s.intersect_ray(p, n, t, hit, normal);
}

// Rays from points around the surface point(u, v) (outside and inside, up to 20 mm),
// tilted up to ~17 degrees from the inward normal: MuJoCo's and ppfc's readings agree
// to `tolerance` [m]; returns how many rays hit.
int compare_rays(const Surface& s, double u_half, double v_half, double tolerance,
                 bool inside_too = true) {
  const Chain chain = ppfc::kinematics::panda_chain();
  ppfc::sim::MujocoModelOptions o;
  o.surface = &s;
  const ppfc::sim::MujocoModel mj(chain, o);
  EXPECT_TRUE(mj.has_surface());
  mj_forward(mj.model(), mj.data());
  const ppfc::sim::MujocoRayCaster caster(mj);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  int hits = 0;
  for (int k = 0; k < 200; ++k) {
    const double u = u_half * uni(rng), v = v_half * uni(rng);
    const Vector3d n =
        (-s.normal(u, v) + 0.3 * Vector3d(uni(rng), uni(rng), uni(rng))).normalized();
    const double depth = uni(rng);
    const Vector3d p = s.point(u, v) - 0.02 * (inside_too ? depth : 0.5 * (depth - 1.0)) * n;
    double t_ppfc = 0.0, t_mj = 0.0;
    Vector3d hit;
    const bool a = ppfc_cast(s, p, n, t_ppfc);
    const bool b = caster.cast(p, n, t_mj, hit);
    EXPECT_EQ(a, b) << "ray " << k;
    if (!a || !b) continue;
    ++hits;
    EXPECT_NEAR(t_mj, t_ppfc, tolerance) << "ray " << k << " from " << p.transpose();
    EXPECT_LT((hit - (p + t_mj * n)).norm(), 1e-12);
  }
  return hits;
}

TEST(MujocoSurface, APlaneGeomAgreesWithThePlane) {
  const ppfc::sim::Plane plane(Vector3d(0.5, 0.1, 0.2), Vector3d(0.1, -0.2, 1.0));
  EXPECT_EQ(compare_rays(plane, 0.1, 0.1, 1e-9), 200);
}

TEST(MujocoSurface, ACylinderGeomAgreesWithTheCylinder) {
  const ppfc::sim::Cylinder c(0.25, Vector3d(0.45, 0.0, 0.15), Vector3d(0.0, 1.0, 0.0));
  EXPECT_EQ(compare_rays(c, 0.3, 0.2, 1e-9), 200);
}

TEST(MujocoSurface, ARotatedEllipsoidGeomAgreesWithTheEllipsoid) {
  const ppfc::sim::Ellipsoid e(Vector3d(0.5, 0.0, 0.1), Vector3d(0.12, 0.08, 0.05),
                               ppfc::kinematics::rotation_from_rpy(0.2, -0.1, 0.7));
  EXPECT_EQ(compare_rays(e, 0.08, 0.05, 1e-9), 200);
}

TEST(MujocoSurface, TheFilletIsTwoPlaneGeoms) {
  const ppfc::sim::Fillet f(Vector3d(0.5, 0.0, 0.2), Vector3d(0.0, 1.0, 0.0),
                            Vector3d(-1.0, 0.0, 1.0));
  // Rays from the free space (on both plates, near the corner), toward the plates (from
  // inside, near the corner, "the entry behind" differs: ppfc's backward ray may exit
  // through the other plate).
  EXPECT_EQ(compare_rays(f, 0.05, 0.05, 1e-9, false), 200);
}

TEST(MujocoSurface, TheCalibrationErrorMovesTheGeoms) {
  auto nominal =
      std::make_shared<ppfc::sim::Cylinder>(0.25, Vector3d(0.45, 0.0, 0.15), Vector3d::UnitY());
  const ppfc::sim::TransformedSurface truth(
      nominal, ppfc::sim::calibration_error(2.0, 1.0, -Vector3d::UnitZ(), Vector3d::UnitX(),
                                            Vector3d(0.45, 0.0, 0.4)));
  EXPECT_EQ(compare_rays(truth, 0.2, 0.2, 1e-9), 200);
}

TEST(MujocoSurface, AMeshGeomAgreesWithTheMeshAndWithinTheChordalErrorWithTheCylinder) {
  // A 96-around tube: chordal error R (1 - cos(pi / 96)) = 0.13 mm.
  const double r = 0.25;
  const Vector3d c(0.45, 0.0, 0.15);
  const ppfc::sim::MeshSurface mesh(
      ppfc::sim::make_cylinder_mesh(r, c, Vector3d::UnitY(), 0.4, 96, 8),
      {c + Vector3d(0, 0, r), Vector3d::UnitZ(), Vector3d::UnitX()});
  // The same triangles: MuJoCo keeps its vertices in single precision (~0.5 m * 2^-24).
  EXPECT_GT(compare_rays(mesh, 0.1, 0.1, 1e-6), 150);
  // Against the analytic cylinder: the chordal error, over the cosine of the <= ~20
  // degree tilt, plus the rounding.
  const ppfc::sim::Cylinder cylinder(r, c, Vector3d::UnitY());
  const Chain chain = ppfc::kinematics::panda_chain();
  ppfc::sim::MujocoModelOptions o;
  o.surface = &mesh;
  const ppfc::sim::MujocoModel mj(chain, o);
  mj_forward(mj.model(), mj.data());
  const ppfc::sim::MujocoRayCaster caster(mj);
  const double chordal = r * (1.0 - std::cos(std::numbers::pi / 96));
  double worst = 0.0;
  for (int k = 0; k < 50; ++k) {
    const double u = -0.1 + 0.004 * k;
    const Vector3d n = -cylinder.normal(u, 0.01 * (k % 7));
    const Vector3d p = cylinder.point(u, 0.01 * (k % 7)) - 0.01 * n;
    double t_mesh = 0.0, t_cyl = 0.0;
    Vector3d hit;
    ASSERT_TRUE(caster.cast(p, n, t_mesh, hit));
    ASSERT_TRUE(ppfc_cast(cylinder, p, n, t_cyl));
    worst = std::max(worst, std::abs(t_mesh - t_cyl));
  }
  EXPECT_LE(worst, chordal + 1e-6);
  EXPECT_GT(worst, 0.1 * chordal);  // the facets show: the rays hit the mesh, not a cylinder
}

TEST(MujocoSurface, APointCloudHasNoGeometryAndTheModelNone) {
  const ppfc::sim::PointCloudSurface cloud(
      ppfc::sim::scan_from_above(ppfc::sim::make_sphere_mesh(Vector3d(0.5, 0.0, 0.0), 0.1, 8), 0.45,
                                 0.55, -0.05, 0.05, 0.005, 0.0, 1));
  ppfc::sim::MujocoSurfaceXml xml;
  EXPECT_FALSE(ppfc::sim::mjcf_surface(cloud, "", xml));
  ppfc::sim::MujocoModelOptions o;
  o.surface = &cloud;
  const ppfc::sim::MujocoModel mj(ppfc::kinematics::panda_chain(), o);
  EXPECT_FALSE(mj.has_surface());
  EXPECT_EQ(mj.model()->ngeom, 0);
}

// The Panda at home with a 0.1 m tool over a plane `gap` below its TCP (negative: the
// plane cuts through it), the surface's normal along the tool axis.
struct PlaneUnderTool {
  Chain chain = ppfc::kinematics::panda_chain();
  Eigen::VectorXd q0 = ppfc::sim::panda_home();
  std::unique_ptr<ppfc::sim::Plane> plane;
  Vector3d tcp, axis;
  explicit PlaneUnderTool(double gap) {
    chain.set_tool(0.0, 0.0, 0.1, 0.0, 0.0, 0.0);
    ppfc::kinematics::ChainData d(chain);
    ppfc::kinematics::compute_pose(chain, d, q0);
    tcp = d.position;
    axis = d.axis;
    plane = std::make_unique<ppfc::sim::Plane>(tcp + gap * axis, -axis);
  }
  ppfc::sim::MujocoPlantOptions options(double tool_radius) const {
    ppfc::sim::MujocoPlantOptions o;
    o.torque_limits = Eigen::VectorXd::Constant(7, 1e3);
    o.latency = 0.0;
    o.model.surface = plane.get();
    o.model.tool_contact.radius = tool_radius;
    o.model.tool_contact.stiffness = 5000.0;
    return o;
  }
};

TEST(MujocoPlant, TheSensorReadsThePlantsRayLikePpfcsOnTheTrueSurface) {
  const PlaneUnderTool w(0.004);
  ppfc::sim::MujocoPlant plant(w.chain, w.q0, w.options(0.0));
  ASSERT_NE(plant.ray_caster(), nullptr);
  EXPECT_FALSE(plant.simulates_contact());  // no tool geometry
  ppfc::sim::SensorOptions so;
  so.noise_std = 0.0;
  ppfc::sim::DistanceSensor ours(*w.plane, so), mujoco(*w.plane, so);
  mujoco.set_ray_caster(plant.ray_caster());
  // The arm moves (joint 6 turns): the sensor follows the true TCP.
  Eigen::VectorXd cmd = Eigen::VectorXd::Zero(7);
  cmd[5] = 0.05;
  ppfc::kinematics::ChainData d(w.chain);
  for (int k = 0; k < 50; ++k) {
    plant.step(cmd, 0.01);
    ppfc::kinematics::compute_pose(w.chain, d, plant.q());
    const auto a = ours.ideal(0.0, d.position, d.axis);
    const auto b = mujoco.ideal(0.0, d.position, d.axis);
    ASSERT_EQ(a.valid, b.valid) << k;
    EXPECT_NEAR(a.value, b.value, 1e-9) << k;
  }
  EXPECT_GT(ours.ideal(0.0, d.position, d.axis).value, 0.0045);  // tilted: longer than 4 mm
}

TEST(MujocoPlant, ThePlantsRayKeepsTheSensorsInsideAndNoHitStatuses) {
  const PlaneUnderTool w(-0.003);  // the TCP 3 mm inside
  ppfc::sim::MujocoPlant plant(w.chain, w.q0, w.options(0.0));
  ppfc::sim::SensorOptions so;
  so.noise_std = 0.0;
  ppfc::sim::DistanceSensor sensor(*w.plane, so);
  sensor.set_ray_caster(plant.ray_caster());
  EXPECT_NEAR(sensor.ideal(0.0, w.tcp, w.axis).value, -0.003, 1e-9);
  so.report_penetration = false;
  ppfc::sim::DistanceSensor strict(*w.plane, so);
  strict.set_ray_caster(plant.ray_caster());
  EXPECT_EQ(strict.ideal(0.0, w.tcp, w.axis).status, ppfc::sim::ReadingStatus::kInside);
  // Looking away from the plane (from outside): no hit.
  EXPECT_EQ(sensor.ideal(0.0, w.tcp - 0.01 * w.axis, -w.axis).status,
            ppfc::sim::ReadingStatus::kNoHit);
}

TEST(MujocoPlant, TheToolContactHasTheScenariosStiffnessAndItsForceIsMeasured) {
  // The plane 2 mm into the tool: the arm's impedance pushes back until it balances.
  const PlaneUnderTool w(-0.002);
  ppfc::sim::MujocoPlant plant(w.chain, w.q0, w.options(0.005));
  ASSERT_TRUE(plant.simulates_contact());
  for (int k = 0; k < 200; ++k) plant.step(Eigen::VectorXd::Zero(7), 0.01);
  const ppfc::sim::PlantContact c = plant.contact();
  ASSERT_TRUE(c.contact);
  EXPECT_GT(c.force, 1.0);
  EXPECT_NEAR(c.force / c.penetration, 5000.0, 250.0) << c.force << " N at " << c.penetration;
  // The tool point was pushed back along the axis: the remaining penetration, read by
  // the sensor's ray (negative), equals the contact's.
  ppfc::kinematics::ChainData d(w.chain);
  ppfc::kinematics::compute_pose(w.chain, d, plant.q());
  double t = 0.0;
  Vector3d hit;
  ASSERT_TRUE(plant.ray_caster()->cast(d.position, d.axis, t, hit));
  EXPECT_NEAR(-t, c.penetration, 2e-5);
  EXPECT_LT(c.penetration, 0.002);
  // Out of contact: no force.
  const PlaneUnderTool away(0.003);
  ppfc::sim::MujocoPlant free(away.chain, away.q0, away.options(0.005));
  free.step(Eigen::VectorXd::Zero(7), 0.01);
  EXPECT_FALSE(free.contact().contact);
  EXPECT_EQ(free.contact().force, 0.0);
}

}  // namespace

namespace {

TEST(MujocoClosedLoop, PolishingHoldsTenNewtonsByMujocosContact) {
  // scenarios/polishing.json on the MuJoCo plant, the first 20 s (issue 18's acceptance
  // on the whole path: force error RMS <= 1 N at 10 N, in contact >= 99 %; measured
  // 0.062 N and 100 %, docs/simulation.md).
  ppfc::sim::Scenario sc =
      ppfc::sim::load_scenario(ppfc::testing::source_dir() / "scenarios" / "polishing.json");
  sc.plant.kind = ppfc::sim::PlantKind::kMujoco;
  sc.simulation.duration = 20.0;
  ppfc::sim::RunOptions ro;
  ro.plants[ppfc::sim::PlantKind::kMujoco] = ppfc::sim::mujoco_plant_factory();
  ro.record_timing = false;
  ppfc::sim::ClosedLoop loop(sc, ro);
  const ppfc::sim::RunSummary s = loop.run();
  EXPECT_EQ(s.plant, "mujoco");
  EXPECT_LE(s.process_metrics.at("force_error_rms_N"), 1.0);
  EXPECT_GE(s.process_metrics.at("contact_fraction"), 0.99);
  EXPECT_LE(s.lateral_error_mm.rms, 0.01);
  EXPECT_EQ(s.joint_limit_violations, 0);
  EXPECT_EQ(s.plant_figures.torque_limit_violations, 0);
  // MuJoCo's contact keeps the scenario's stiffness (5 N/mm) in the loop: the tool point
  // sits F / k_c inside the true surface, as the plant's ray reads it (negative).
  const ppfc::sim::PeriodRecord& last = loop.records().back();
  EXPECT_NEAR(last.contact_force, 10.0, 1.0);
  EXPECT_NEAR(-last.height_true, last.contact_force / 5000.0, 2e-4);
}

}  // namespace
