// The Panda shipped in robots/panda.urdf: against an independent modified-DH
// implementation of Franka's published table, its limits, the embedded copy, and (when
// ../shared/robots exists) against the independent reference description and FK data.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <fstream>
#include <numbers>
#include <sstream>

#include "kinematics_test_util.hpp"
#include "ppfc/kinematics/kinematics.hpp"
#include "shared_dir.hpp"

namespace ppfc::kinematics {
namespace {

constexpr double kPi = std::numbers::pi;

// Craig (modified DH): T_i = RotX(alpha_i) TransX(a_i) RotZ(theta_i) TransZ(d_i).
Eigen::Isometry3d dh_panda(const Eigen::VectorXd& q) {
  const std::array<double, 8> a = {0, 0, 0, 0.0825, -0.0825, 0, 0.088, 0};
  const std::array<double, 8> d = {0.333, 0, 0.316, 0, 0.384, 0, 0, 0.107};
  const std::array<double, 8> alpha = {0,        -kPi / 2, kPi / 2, kPi / 2,
                                       -kPi / 2, kPi / 2,  kPi / 2, 0};
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 8; ++i) {
    const double theta = i < 7 ? q[i] : 0.0;
    const double ca = std::cos(alpha[i]), sa = std::sin(alpha[i]);
    const double ct = std::cos(theta), st = std::sin(theta);
    Eigen::Matrix4d m;
    // Closed form of RotX(alpha) TransX(a) RotZ(theta) TransZ(d) (Craig eq. 3.6).
    m << ct, -st, 0, a[i],                  //
        st * ca, ct * ca, -sa, -sa * d[i],  //
        st * sa, ct * sa, ca, ca * d[i],    //
        0, 0, 0, 1;
    t = t * m;
  }
  Eigen::Isometry3d out;
  out.matrix() = t;
  return out;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(kinematicsPanda, MatchesModifiedDhTable) {
  const Chain chain = panda_chain();
  ASSERT_EQ(chain.num_joints(), 7);
  EXPECT_EQ(chain.joint_names(), (std::vector<std::string>{
                                     "panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4",
                                     "panda_joint5", "panda_joint6", "panda_joint7"}));
  ChainData data(chain);
  std::mt19937 rng(2023);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = test::random_q(chain, rng);
    compute_pose(chain, data, q);
    const Eigen::Isometry3d ref = dh_panda(q);
    EXPECT_LT((data.position - ref.translation()).cwiseAbs().maxCoeff(), 1e-12) << trial;
    EXPECT_LT((data.rotation - ref.linear()).cwiseAbs().maxCoeff(), 1e-12) << trial;
  }
  // Zero configuration: the flange is at (0.088, 0, 0.926), pointing down.
  compute_pose(chain, data, Eigen::VectorXd::Zero(7));
  EXPECT_LT((data.position - Eigen::Vector3d(0.088, 0, 0.926)).norm(), 1e-12);
  EXPECT_LT((data.axis - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
}

TEST(kinematicsPanda, PublishedLimits) {
  const Chain chain = panda_chain();
  const std::array<double, 7> q_max = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
  const std::array<double, 7> q_min = {-2.8973, -1.7628, -2.8973, -3.0718,
                                       -2.8973, -0.0175, -2.8973};
  const std::array<double, 7> v_max = {2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100};
  const std::array<double, 7> a_max = {15, 7.5, 10, 12.5, 15, 20, 20};
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(chain.position_upper()[j], q_max[static_cast<std::size_t>(j)]) << j;
    EXPECT_EQ(chain.position_lower()[j], q_min[static_cast<std::size_t>(j)]) << j;
    EXPECT_EQ(chain.velocity_limits()[j], v_max[static_cast<std::size_t>(j)]) << j;
    EXPECT_EQ(chain.acceleration_limits()[j], a_max[static_cast<std::size_t>(j)]) << j;
  }
}

TEST(kinematicsPanda, EmbeddedCopyEqualsRobotsFile) {
  const std::filesystem::path file = ppfc::testing::source_dir() / "robots" / "panda.urdf";
  ASSERT_TRUE(std::filesystem::exists(file)) << file;
  EXPECT_EQ(std::string(panda_urdf()), read_text(file))
      << "rebuild: the embedded URDF is stale with respect to " << file;
  const Chain from_file = Chain::from_urdf_file(file, kPandaBaseLink, kPandaFlangeLink);
  EXPECT_EQ(from_file.joint_names(), panda_chain().joint_names());
}

// ---- against the independent references in ../shared/robots -------------------------

TEST(kinematicsPanda, SameAsSharedReferenceUrdf) {
  PPFC_REQUIRE_SHARED("robots/panda.urdf");
  const auto real_file = ppfc::testing::shared_dir() / "robots" / "panda.urdf";
  const Chain real = Chain::from_urdf_file(real_file, kPandaBaseLink, kPandaFlangeLink);
  const Chain ours = panda_chain();
  ASSERT_EQ(real.joint_names(), ours.joint_names());
  for (int j = 0; j < 7; ++j) {
    EXPECT_NEAR(real.position_lower()[j], ours.position_lower()[j], 1e-9) << j;
    EXPECT_NEAR(real.position_upper()[j], ours.position_upper()[j], 1e-9) << j;
    EXPECT_NEAR(real.velocity_limits()[j], ours.velocity_limits()[j], 1e-9) << j;
  }
  ChainData a(real), b(ours);
  std::mt19937 rng(77);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = test::random_q(ours, rng);
    compute_jacobian(real, a, q);
    compute_jacobian(ours, b, q);
    EXPECT_LT((a.position - b.position).cwiseAbs().maxCoeff(), 1e-9) << trial;
    EXPECT_LT((a.rotation - b.rotation).cwiseAbs().maxCoeff(), 1e-9) << trial;
    EXPECT_LT((a.jacobian - b.jacobian).cwiseAbs().maxCoeff(), 1e-9) << trial;
  }
}

// reference_fk.json (layout in ../shared/robots/README.md): top-level "chains", each with
// base_link, tip_link, joint_names and samples of q, position, rotation (3x3 nested,
// row-major) and a 6 x N geometric Jacobian [linear; angular] in the base frame, all
// computed with orocos KDL. Both chains (flange and hand TCP) are checked through the
// shared URDF, and the flange chain also through the project's own robots/panda.urdf.
Eigen::MatrixXd to_matrix(const nlohmann::json& j, std::size_t rows, std::size_t cols) {
  if (!j.is_array() || j.size() != rows)
    throw std::runtime_error("expected " + std::to_string(rows) + " rows");
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (std::size_t r = 0; r < rows; ++r) {
    const auto& row = j[r];
    if (!row.is_array() || row.size() != cols) {
      throw std::runtime_error("row " + std::to_string(r) + " is not " + std::to_string(cols) +
                               " numbers");
    }
    for (std::size_t c = 0; c < cols; ++c) {
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = row[c].get<double>();
    }
  }
  return m;
}

TEST(kinematicsPanda, ReproducesSharedReferenceFk) {
  PPFC_REQUIRE_SHARED("robots/panda.urdf");
  PPFC_REQUIRE_SHARED("robots/reference_fk.json");
  const auto dir = ppfc::testing::shared_dir() / "robots";
  const auto file = dir / "reference_fk.json";
  int checked = 0;
  try {
    const nlohmann::json doc = nlohmann::json::parse(read_text(file));
    const auto& chains = doc.at("chains");
    ASSERT_TRUE(chains.is_array() && !chains.empty()) << file << ": no chains";
    for (const auto& c : chains) {
      const std::string base = c.at("base_link"), tip = c.at("tip_link");
      const Chain real = Chain::from_urdf_file(dir / c.at("urdf").get<std::string>(), base, tip);
      ASSERT_EQ(real.joint_names(), c.at("joint_names").get<std::vector<std::string>>()) << tip;
      std::vector<const Chain*> models = {&real};
      const Chain ours = panda_chain();  // robots/panda.urdf, flange chain
      if (base == kPandaBaseLink && tip == kPandaFlangeLink) models.push_back(&ours);
      const auto n = static_cast<std::size_t>(real.num_joints());
      for (const auto& s : c.at("samples")) {
        const Eigen::VectorXd q = to_matrix(nlohmann::json::array({s.at("q")}), 1, n).row(0);
        const Eigen::Vector3d p = to_matrix(nlohmann::json::array({s.at("position")}), 1, 3).row(0);
        const Eigen::Matrix3d r = to_matrix(s.at("rotation"), 3, 3);
        const Eigen::MatrixXd jac = to_matrix(s.at("jacobian"), 6, n);
        const std::string label = tip + "/" + s.at("label").get<std::string>();
        for (const Chain* model : models) {
          ChainData data(*model);
          compute_jacobian(*model, data, q);
          EXPECT_LT((data.position - p).cwiseAbs().maxCoeff(), 1e-9) << label;
          EXPECT_LT((data.rotation - r).cwiseAbs().maxCoeff(), 1e-9) << label;
          EXPECT_LT((data.jacobian - jac).cwiseAbs().maxCoeff(), 1e-9) << label;
          ++checked;
        }
      }
    }
  } catch (const std::exception& e) {
    FAIL() << file << ": " << e.what() << " (layout: ../shared/robots/README.md)";
  }
  // 2 chains x 6 samples through the shared URDF, 6 more through ours.
  EXPECT_GE(checked, 18);
}

}  // namespace
}  // namespace ppfc::kinematics
