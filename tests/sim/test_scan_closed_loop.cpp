// The closed loop on scanned surfaces (issue 19): the project's forearm mesh and its
// noisy partial point-cloud scan, written at test time by `ppfc make-forearm`; the
// shipped scenarios scenarios/forearm_scan.json and forearm_point_cloud.json run on
// them. Acceptance: lateral RMS <= 0.01 mm, layer height RMS <= 0.03 mm (mesh) and
// <= 0.05 mm (cloud, 0.1 mm noise), no limit violation; `ppfc plan` writes a path the
// loop follows (`simulate --surface FILE --path FILE`).
#include <gtest/gtest.h>

#include "cli_run.hpp"
#include "scratch_dir.hpp"

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

namespace {

namespace fs = std::filesystem;

using CliRun = ppfc_test::CliRun;
CliRun run(const std::string& args) {
  return ppfc_test::run_cli(args);
}

// The inputs, in a folder of each test's own (ctest runs the cases in parallel, each in
// its own process).
fs::path inputs() {
  const fs::path d = ::ppfc::testing::scratch_dir() /
                     (std::string("ppfc_scan_closed_loop_") +
                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::remove_all(d);
  const CliRun r = run("make-forearm --out " + d.string());
  EXPECT_EQ(r.status, 0) << r.output;
  for (const char* s : {"forearm_scan.json", "forearm_point_cloud.json"}) {
    fs::copy_file(fs::path(PPFC_SOURCE_DIR) / "scenarios" / s, d / s);
  }
  return d;
}

nlohmann::json simulate(const std::string& args, const fs::path& out) {
  const CliRun r = run("simulate " + args + " --no-timing --quiet --out " + out.string());
  EXPECT_EQ(r.status, 0) << r.output;
  return nlohmann::json::parse(std::ifstream(out / "summary.json"));
}

void expect_figures(const nlohmann::json& s, double height_rms_mm) {
  EXPECT_TRUE(s["completed"].get<bool>()) << s["outcome_detail"];
  EXPECT_LE(s["lateral_error_mm"]["rms"].get<double>(), 0.01);
  EXPECT_LE(s["layer_height_error_mm"]["rms"].get<double>(), height_rms_mm);
  for (const char* k : {"joint_limit_violations", "velocity_limit_violations",
                        "acceleration_limit_violations", "jerk_limit_violations"}) {
    EXPECT_EQ(s[k].get<long>(), 0) << k;
  }
  std::cout << s["scenario"].get<std::string>() << ": lateral RMS " << s["lateral_error_mm"]["rms"]
            << " mm, layer height RMS " << s["layer_height_error_mm"]["rms"] << " mm\n";
}

TEST(ScanClosedLoop, ForearmMesh) {
  const fs::path d = inputs();
  expect_figures(simulate("--scenario " + (d / "forearm_scan.json").string(), d / "run_mesh"),
                 0.03);
}

TEST(ScanClosedLoop, ForearmPointCloudScan) {
  const fs::path d = inputs();
  expect_figures(
      simulate("--scenario " + (d / "forearm_point_cloud.json").string(), d / "run_cloud"), 0.05);
}

TEST(ScanClosedLoop, PlannedSpiralOnTheMeshViaSurfaceAndPathFlags) {
  const fs::path d = inputs();
  const CliRun plan =
      run("plan --surface " + (d / "forearm.ply").string() +
          " --pattern spiral --region 0,0,16,16 --spacing 2 --point-spacing 1 --out " +
          (d / "spiral.csv").string());
  ASSERT_EQ(plan.status, 0) << plan.output;
  expect_figures(
      simulate("--scenario " + (d / "forearm_scan.json").string() + " --surface " +
                   (d / "forearm.ply").string() + " --path " + (d / "spiral.csv").string(),
               d / "run_spiral"),
      0.03);
  // A region off the arm is refused with the reason.
  const CliRun off = run("plan --surface " + (d / "forearm.ply").string() +
                         " --region 0,0,150,20 --out " + (d / "off.csv").string());
  EXPECT_NE(off.status, 0);
  EXPECT_NE(off.output.find("leaves the"), std::string::npos) << off.output;
}

}  // namespace
