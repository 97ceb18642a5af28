// The summary's speed figures recomputed from log.csv alone: the tool speed along the path
// e_k . p' from finite differences of the forward kinematics along the logged q' (not the
// Jacobian the loop uses), e_k from the path points, and the window from the logged
// time, mode and arc length (sim::speed_window_description()).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "ppfc/kinematics/evaluate.hpp"
#include "ppfc/sim/closed_loop.hpp"
#include "scratch_dir.hpp"

namespace {

using namespace ppfc;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  return out;
}

TEST(SpeedMetrics, SummaryToolSpeedIsRecomputedFromTheLog) {
  auto sc = sim::default_scenario();
  sc.simulation.duration = 8.0;
  sim::RunOptions o;
  o.solver = "gpsqp";
  sim::ClosedLoop loop(sc, o);
  const auto s = loop.run();
  const auto dir = ::ppfc::testing::scratch_dir() / "ppfc_speed_metrics_test";
  std::filesystem::create_directories(dir);
  sim::write_records_csv(loop.records(), dir / "log.csv");

  const auto& world = loop.world();
  const int n = world.chain.num_joints();
  kinematics::ChainData kin(world.chain);
  std::ifstream log(dir / "log.csv");
  std::string line;
  std::getline(log, line);
  std::map<std::string, std::size_t> col;
  const auto header = split(line);
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  ASSERT_TRUE(col.count("tool_speed") && col.count("arc_length_rate"));
  // Columns q1..qn, then qd1..qdn, right after time (docs/simulation.md).
  ASSERT_EQ(col["q1"], 1u);
  ASSERT_EQ(col["qd1"], 1u + static_cast<std::size_t>(n));

  const double end_window = world.path.length() - sc.ocp.v_d * 2.0 * sc.controller.stop_time;
  std::vector<double> speeds;
  double prev_arc = 0.0;
  long rows = 0;
  while (std::getline(log, line)) {
    const auto f = split(line);
    const double t = std::stod(f[col["time"]]);
    Eigen::VectorXd q(n), qd(n);
    for (int a = 0; a < n; ++a) {
      q[a] = std::stod(f[1 + static_cast<std::size_t>(a)]);
      qd[a] = std::stod(f[1 + static_cast<std::size_t>(n + a)]);
    }
    // p' = d/dh p(q + h q') at h = 0, central differences.
    const double h = 1e-4;
    kinematics::compute_pose(world.chain, kin, q + h * qd);
    const Eigen::Vector3d plus = kin.position;
    kinematics::compute_pose(world.chain, kin, q - h * qd);
    const Eigen::Vector3d velocity = (plus - kin.position) / (2.0 * h);
    const auto k = static_cast<std::size_t>(std::stoul(f[col["segment"]]));
    const Eigen::Vector3d e = (world.path.point(k + 1) - world.path.point(k)).normalized();
    const double speed = e.dot(velocity);
    EXPECT_NEAR(std::stod(f[col["tool_speed"]]), speed, 1e-8) << "t = " << t;
    const double arc = std::stod(f[col["arc_length"]]);
    if (rows > 0) {
      EXPECT_NEAR(std::stod(f[col["arc_length_rate"]]), (arc - prev_arc) / sc.ocp.dt, 1e-6);
    }
    prev_arc = arc;
    ++rows;
    const std::string mode = f[col["mode"]];
    if (t >= sc.simulation.settling_time && (mode == "normal" || mode == "reuse") &&
        arc < end_window) {
      speeds.push_back(1e3 * speed);
    }
  }
  ASSERT_GT(speeds.size(), 200u);
  double sum = 0.0, sq = 0.0;
  for (double v : speeds) {
    sum += v;
    sq += (v - s.v_d_mm_s) * (v - s.v_d_mm_s);
  }
  const double count = static_cast<double>(speeds.size());
  EXPECT_EQ(s.tool_speed_mm_s.count, static_cast<long>(speeds.size()));
  // 1e-4 mm/s: the finite differences and the log's 10 digits, far below the 0.2 mm/s
  // deficit the figure exists to show.
  EXPECT_NEAR(s.tool_speed_mm_s.mean, sum / count, 1e-4);
  EXPECT_NEAR(s.tool_speed_error_mm_s.rms, std::sqrt(sq / count), 1e-4);
  EXPECT_NEAR(s.tool_speed_error_mm_s.mean, sum / count - s.v_d_mm_s, 1e-4);
  std::filesystem::remove_all(dir);
}

}  // namespace
