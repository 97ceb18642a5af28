// The 3D view's data (apps/view): what view.html carries is checked against values
// computed independently here (forward kinematics of the logged q, the surfaces' own
// distance functions, the log's rows), and bad run folders give errors naming the file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_run.hpp"
#include "ppfc/kinematics/evaluate.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"
#include "ppfc/view/view.hpp"
#include "scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write(const fs::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

// The data element of a written page.
json page_data(const fs::path& page) {
  const std::string html = read(page);
  const std::string open = R"(<script id="ppfc-data" type="application/json">)";
  const std::size_t begin = html.find(open);
  EXPECT_NE(begin, std::string::npos);
  const std::size_t end = html.find("</script>", begin);
  return json::parse(html.substr(begin + open.size(), end - begin - open.size()));
}

// A folder of this process's own: ctest runs the cases as parallel processes.
fs::path scratch(const std::string& name) {
  return ::ppfc::testing::scratch_dir() /
         ("ppfc_view_test_" + std::to_string(static_cast<long>(getpid())) + "_" + name);
}

// One short run of the default scenario shared by the tests (simulate writes view.html).
const fs::path& run_folder() {
  static const fs::path dir = [] {
    const fs::path d = scratch("run");
    fs::remove_all(d);
    const auto r =
        ppfc_test::run_cli("simulate --duration 1.5 --no-timing --quiet --out " + d.string());
    EXPECT_EQ(r.status, 3) << r.output;  // 1.5 s: a timeout, not the path's end
    return d;
  }();
  return dir;
}

std::string error_of(const fs::path& dir) {
  try {
    ppfc::view::write_view(dir);
  } catch (const ppfc::view::ViewError& e) {
    return e.what();
  }
  return "no error";
}

// A copy of the run folder with one file replaced (empty text: removed).
fs::path broken_copy(const std::string& name, const std::string& file, const std::string& text) {
  const fs::path dir = scratch(name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* f : {"scenario.json", "summary.json", "log.csv"}) {
    fs::copy_file(run_folder() / f, dir / f);
  }
  if (text.empty()) {
    fs::remove(dir / file);
  } else {
    write(dir / file, text);
  }
  return dir;
}

TEST(View, SimulateWritesASelfContainedPage) {
  const fs::path page = run_folder() / "view.html";
  ASSERT_TRUE(fs::exists(page));
  const std::string html = read(page);
  // three.js is inlined (an import map of data: URLs) and nothing is fetched.
  EXPECT_NE(html.find(R"("three": "data:text/javascript;base64,)"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("from 'https:"), std::string::npos);
  EXPECT_LT(fs::file_size(page), 5'000'000u);
}

TEST(View, DataMatchesTheLogAndForwardKinematics) {
  const json data = page_data(run_folder() / "view.html");
  const auto scenario = ppfc::sim::load_scenario(run_folder() / "scenario.json");
  const auto chain = ppfc::sim::make_chain(scenario);
  const auto& frames = data["frames"];
  // 1.5 s at dt = 10 ms: 151 periods (t = 0 included), all shown.
  ASSERT_EQ(data["meta"]["periods"].get<int>(), 151);
  ASSERT_EQ(frames["t"].size(), 151u);
  const Eigen::Vector3d origin(data["origin_mm"][0], data["origin_mm"][1], data["origin_mm"][2]);
  // The robot's last point is the tool point by FK of the logged q: the log's p.
  std::ifstream log(run_folder() / "log.csv");
  std::string line;
  std::getline(log, line);
  const int per_frame = data["robot"]["points_per_frame"];
  ASSERT_EQ(per_frame, chain.num_joints() + 2);
  for (int r = 0; std::getline(log, line); ++r) {
    std::stringstream fields(line);
    std::vector<double> v;
    for (std::string f; v.size() < 18 && std::getline(fields, f, ',');) v.push_back(std::stod(f));
    const Eigen::Vector3d p_log(v[15], v[16], v[17]);
    const auto& pts = data["robot"]["points"];
    const std::size_t tool = 3 * static_cast<std::size_t>(r * per_frame + per_frame - 1);
    const Eigen::Vector3d p_page =
        1e-3 * (Eigen::Vector3d(pts[tool], pts[tool + 1], pts[tool + 2]) + origin);
    EXPECT_LT((p_page - p_log).norm(), 2e-6) << "period " << r;
    const std::size_t i = 3 * static_cast<std::size_t>(r);
    const auto& p = frames["p"];
    EXPECT_LT((1e-3 * (Eigen::Vector3d(p[i], p[i + 1], p[i + 2]) + origin) - p_log).norm(), 2e-6);
    // FK of the row's q gives the same tool point (the page's robot is the logged one).
    Eigen::VectorXd q(chain.num_joints());
    for (int j = 0; j < chain.num_joints(); ++j) q[j] = v[static_cast<std::size_t>(1 + j)];
    EXPECT_LT((ppfc::kinematics::tool_pose(chain, q).translation() - p_log).norm(), 1e-8);
  }
}

TEST(View, SurfaceSamplesLieOnTheirSurfaces) {
  const json data = page_data(run_folder() / "view.html");
  const auto scenario = ppfc::sim::load_scenario(run_folder() / "scenario.json");
  const auto nominal = ppfc::sim::make_nominal_surface(scenario);
  const auto truth = ppfc::sim::make_true_surface(scenario, nominal);
  const Eigen::Vector3d origin(data["origin_mm"][0], data["origin_mm"][1], data["origin_mm"][2]);
  for (const auto& [name, surface] : {std::pair{"nominal", nominal}, std::pair{"true", truth}}) {
    const auto& pts = data["surfaces"][name]["points"];
    int hits = 0;
    double worst_own = 0.0, least_other = 1e9;
    const auto& other = surface == nominal ? *truth : *nominal;
    for (std::size_t i = 0; i < pts.size(); i += 3) {
      if (pts[i].is_null()) continue;
      ++hits;
      const Eigen::Vector3d p = 1e-3 * (Eigen::Vector3d(pts[i], pts[i + 1], pts[i + 2]) + origin);
      worst_own = std::max(worst_own, std::abs(surface->signed_distance(p)));
      least_other = std::min(least_other, std::abs(other.signed_distance(p)));
    }
    EXPECT_GT(hits, 0.9 * static_cast<double>(pts.size() / 3)) << name;
    EXPECT_LT(worst_own, 1e-6) << name;  // rounded to the micrometre
    // The calibration error moves the true surface away from the nominal one: the grids
    // are different surfaces, not one drawn twice.
    EXPECT_GT(least_other, 1e-4) << name;
  }
}

TEST(View, LongRunsAreDecimated) {
  ppfc::view::ViewOptions options;
  options.max_frames = 40;
  ppfc::view::write_view(run_folder(), ppfc::problems::builtin_term_registry(), options);
  const json data = page_data(run_folder() / "view.html");
  EXPECT_EQ(data["meta"]["stride"].get<int>(), 4);  // ceil(151 / 40)
  EXPECT_EQ(data["frames"]["t"].size(), 38u);       // periods 0, 4, ..., 148
  EXPECT_DOUBLE_EQ(data["frames"]["t"][1].get<double>(), 0.04);
  ppfc::view::write_view(run_folder());  // back to the default page for the other tests
}

TEST(View, BadFoldersNameTheFile) {
  EXPECT_NE(error_of("/nonexistent/run").find("/nonexistent/run: not a folder"), std::string::npos);
  EXPECT_NE(
      error_of(broken_copy("no_scenario", "scenario.json", "")).find("scenario.json: missing"),
      std::string::npos);
  EXPECT_NE(error_of(broken_copy("no_log", "log.csv", "")).find("log.csv: cannot be read (missing"),
            std::string::npos);
  EXPECT_NE(error_of(broken_copy("bad_summary", "summary.json", "{ nope"))
                .find("summary.json: not valid JSON"),
            std::string::npos);
  const std::string header =
      read(run_folder() / "log.csv").substr(0, read(run_folder() / "log.csv").find('\n'));
  EXPECT_NE(error_of(broken_copy("no_column", "log.csv", "time,q1\n0,0\n"))
                .find("log.csv: no column 'px'"),
            std::string::npos);
  std::string bad = header + "\n0";
  for (int i = 0; i < 40; ++i) bad += i == 14 ? ",oops" : ",0";
  EXPECT_NE(error_of(broken_copy("bad_number", "log.csv", bad + "\n"))
                .find("log.csv: line 2, column 'px': 'oops' is not a number"),
            std::string::npos);
}

TEST(View, CommandWritesThePageAndRefusesBadFolders) {
  fs::remove(run_folder() / "view.html");
  const auto ok = ppfc_test::run_cli("view " + run_folder().string());
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_TRUE(fs::exists(run_folder() / "view.html"));
  const auto bad = ppfc_test::run_cli("view /nonexistent/run");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.output.find("ppfc view: error: /nonexistent/run: not a folder"), std::string::npos)
      << bad.output;
}

}  // namespace
