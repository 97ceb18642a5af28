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

// reference_fk.json: the layout is described by ../shared/robots/README*; it is read
// defensively: a list of samples (top level, or under one of a few usual keys), each with
// joint positions and a position, optionally a rotation (3x3 nested or 9 row-major
// numbers) or a quaternion; optional top-level "base"/"tip" link names.
const nlohmann::json* find_key(const nlohmann::json& j, std::initializer_list<const char*> keys) {
  if (!j.is_object()) return nullptr;
  for (const char* k : keys) {
    if (j.contains(k)) return &j.at(k);
  }
  return nullptr;
}

bool to_vector(const nlohmann::json& j, Eigen::VectorXd& out) {
  if (!j.is_array()) return false;
  out.resize(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number()) return false;
    out[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  }
  return true;
}

bool to_rotation(const nlohmann::json& j, Eigen::Matrix3d& out) {
  Eigen::VectorXd flat;
  if (j.is_array() && j.size() == 3 && j[0].is_array()) {
    for (int r = 0; r < 3; ++r) {
      Eigen::VectorXd row;
      if (!to_vector(j[static_cast<std::size_t>(r)], row) || row.size() != 3) return false;
      out.row(r) = row.transpose();
    }
    return true;
  }
  if (to_vector(j, flat) && flat.size() == 9) {
    out = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(flat.data());
    return true;
  }
  return false;
}

TEST(kinematicsPanda, ReproducesSharedReferenceFk) {
  PPFC_REQUIRE_SHARED("robots/panda.urdf");
  PPFC_REQUIRE_SHARED("robots/reference_fk.json");
  const auto dir = ppfc::testing::shared_dir() / "robots";
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(read_text(dir / "reference_fk.json"));
  } catch (const std::exception& e) {
    FAIL() << "cannot parse " << dir / "reference_fk.json"
           << ": " << e.what();
  }
  std::string base = kPandaBaseLink, tip = kPandaFlangeLink;
  if (const auto* b = find_key(doc, {"base", "base_link"}); b && b->is_string()) base = *b;
  if (const auto* t = find_key(doc, {"tip", "tip_link", "ee_link", "frame"}); t && t->is_string()) {
    tip = *t;
  }
  const nlohmann::json* samples =
      doc.is_array()
          ? &doc
          : find_key(doc, {"samples", "configurations", "cases", "data", "entries", "poses"});
  ASSERT_TRUE(samples && samples->is_array() && !samples->empty())
      << dir / "reference_fk.json"
      << ": unrecognised layout (expected a list of samples, at top level or under 'samples'); "
         "see the README in that folder and adapt this test";
  const Chain real = Chain::from_urdf_file(dir / "panda.urdf", base, tip);
  ChainData data(real);
  int checked = 0;
  for (const auto& s : *samples) {
    Eigen::VectorXd q, p;
    const auto* qj = find_key(s, {"q", "joint_positions", "joints"});
    const auto* pj = find_key(s, {"position", "p", "translation", "xyz"});
    ASSERT_TRUE(qj && pj && to_vector(*qj, q) && to_vector(*pj, p) && p.size() == 3)
        << "sample " << checked << " of reference_fk.json: expected numeric 'q' and 'position'";
    ASSERT_EQ(q.size(), real.num_joints()) << "sample " << checked;
    compute_jacobian(real, data, q);
    EXPECT_LT((data.position - p).cwiseAbs().maxCoeff(), 1e-9) << "sample " << checked;
    if (const auto* rj = find_key(s, {"rotation", "R", "orientation"})) {
      Eigen::Matrix3d r;
      ASSERT_TRUE(to_rotation(*rj, r)) << "sample " << checked << ": unrecognised rotation";
      EXPECT_LT((data.rotation - r).cwiseAbs().maxCoeff(), 1e-9) << "sample " << checked;
    } else if (const auto* quat = find_key(s, {"quaternion", "quat"})) {
      Eigen::VectorXd v;
      ASSERT_TRUE(to_vector(*quat, v) && v.size() == 4) << "sample " << checked;
      // Ambiguous order (xyzw or wxyz): accept the one that matches, report otherwise.
      const Eigen::Quaterniond xyzw(v[3], v[0], v[1], v[2]), wxyz(v[0], v[1], v[2], v[3]);
      const double e = std::min((xyzw.toRotationMatrix() - data.rotation).cwiseAbs().maxCoeff(),
                                (wxyz.toRotationMatrix() - data.rotation).cwiseAbs().maxCoeff());
      EXPECT_LT(e, 1e-9) << "sample " << checked;
    }
    if (const auto* jj = find_key(s, {"jacobian", "J"})) {
      Eigen::MatrixXd jac(6, real.num_joints());
      bool ok = jj->is_array() && jj->size() == 6;
      for (std::size_t r = 0; ok && r < 6; ++r) {
        Eigen::VectorXd row;
        ok = to_vector((*jj)[r], row) && row.size() == real.num_joints();
        if (ok) jac.row(static_cast<Eigen::Index>(r)) = row.transpose();
      }
      if (ok) {
        EXPECT_LT((data.jacobian - jac).cwiseAbs().maxCoeff(), 1e-9) << "sample " << checked;
      } else {
        ADD_FAILURE() << "sample " << checked << ": 'jacobian' is not 6 rows of n numbers";
      }
    }
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

}  // namespace
}  // namespace ppfc::kinematics
