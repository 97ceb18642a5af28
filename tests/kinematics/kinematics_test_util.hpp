#pragma once
// Helpers shared by the kinematics tests: a table-driven synthetic URDF, an independent
// (templated, AutoDiff-able) forward kinematics written directly from the URDF
// semantics, and random configurations.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "ppfc/kinematics/kinematics.hpp"

namespace ppfc::kinematics::test {

struct JointSpec {
  std::string name;
  std::string type;  // revolute, continuous, prismatic, fixed
  std::string parent;
  std::string child;
  double xyz[3];
  double rpy[3];
  double axis[3];
};

inline std::string fmt(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

inline std::string make_urdf(const std::string& robot, const std::vector<JointSpec>& joints) {
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n<robot name=\"" << robot << "\">\n";
  std::vector<std::string> links;
  auto add_link = [&](const std::string& l) {
    for (const auto& x : links)
      if (x == l) return;
    links.push_back(l);
  };
  for (const auto& j : joints) {
    add_link(j.parent);
    add_link(j.child);
  }
  for (const auto& l : links) s << "  <link name=\"" << l << "\"/>\n";
  for (const auto& j : joints) {
    s << "  <joint name=\"" << j.name << "\" type=\"" << j.type << "\">\n"
      << "    <parent link=\"" << j.parent << "\"/>\n    <child link=\"" << j.child << "\"/>\n"
      << "    <origin xyz=\"" << fmt(j.xyz[0]) << " " << fmt(j.xyz[1]) << " " << fmt(j.xyz[2])
      << "\" rpy=\"" << fmt(j.rpy[0]) << " " << fmt(j.rpy[1]) << " " << fmt(j.rpy[2]) << "\"/>\n";
    if (j.type != "fixed") {
      s << "    <axis xyz=\"" << fmt(j.axis[0]) << " " << fmt(j.axis[1]) << " " << fmt(j.axis[2])
        << "\"/>\n";
    }
    if (j.type == "revolute" || j.type == "prismatic") {
      s << "    <limit lower=\"-2.5\" upper=\"2.0\" velocity=\"1.5\" effort=\"10\"/>\n";
    } else if (j.type == "continuous") {
      s << "    <limit velocity=\"3.0\" effort=\"10\"/>\n";
    }
    s << "  </joint>\n";
  }
  s << "</robot>\n";
  return s.str();
}

// A chain exercising every feature: non-unit and tilted axes, rpy origins, prismatic and
// continuous joints, fixed joints in the middle and at the end; plus a side branch.
inline std::vector<JointSpec> kitchen_sink_joints() {
  return {
      {"j1", "revolute", "base", "l1", {0.1, -0.2, 0.3}, {0.3, -0.2, 0.5}, {0, 0, 2}},
      {"j2", "prismatic", "l1", "l2", {0.0, 0.1, 0.2}, {-0.4, 0.1, 0.2}, {1, 1, 0}},
      {"f1", "fixed", "l2", "l3", {0.05, 0.0, 0.1}, {0.7, 0.2, -0.3}, {0, 0, 0}},
      {"j3", "continuous", "l3", "l4", {0.0, 0.0, 0.25}, {0.0, 1.2, 0.0}, {0.3, -0.5, 0.8}},
      {"j4", "revolute", "l4", "l5", {0.2, 0.1, 0.0}, {1.5707963267948966, 0.0, 0.3}, {0, -1, 0}},
      {"f2", "fixed", "l5", "l5b", {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0, 0, 0}},
      {"j5", "prismatic", "l5b", "l6", {0.0, 0.3, 0.1}, {0.1, 0.2, 0.3}, {0, 0, -3}},
      {"j6", "revolute", "l6", "tip", {0.1, 0.0, 0.05}, {-0.6, 0.4, 1.1}, {-1, 0.2, 0.1}},
      {"f3", "fixed", "tip", "flange", {0.0, 0.0, 0.12}, {0.0, 0.0, 0.9}, {0, 0, 0}},
      {"side_joint", "revolute", "l3", "side", {0.1, 0.1, 0.1}, {0, 0, 0}, {1, 0, 0}},
  };
}

// ---- independent FK -----------------------------------------------------------------

template <class S>
using Mat3 = Eigen::Matrix<S, 3, 3>;
template <class S>
using Vec3 = Eigen::Matrix<S, 3, 1>;

inline Eigen::Matrix3d rpy_reference(double r, double p, double y) {
  const double cr = std::cos(r), sr = std::sin(r), cp = std::cos(p), sp = std::sin(p),
               cy = std::cos(y), sy = std::sin(y);
  Eigen::Matrix3d rx, ry, rz;
  rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
  ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  return rz * ry * rx;
}

// Rotation of angle `angle` about the unit axis `k` (Rodrigues), any scalar type.
template <class S>
Mat3<S> rodrigues(const Eigen::Vector3d& k, const S& angle) {
  Mat3<S> kx;
  kx << S(0), S(-k.z()), S(k.y()), S(k.z()), S(0), S(-k.x()), S(-k.y()), S(k.x()), S(0);
  using std::cos;
  using std::sin;
  const S s = sin(angle);
  const S c = cos(angle);
  Mat3<S> r = Mat3<S>::Identity();
  r += s * kx + (S(1) - c) * (kx * kx);
  return r;
}

template <class S>
struct GenericResult {
  Mat3<S> rotation;
  Vec3<S> position;
  std::vector<Vec3<S>> axes;     // z_j (base frame)
  std::vector<Vec3<S>> origins;  // o_j
  bool prismatic[64];
};

// Straight composition T = prod_j origin_j * motion_j(q_j) * tip_offset * tool, using the
// chain's URDF-level joint description (not its internal canonical form).
template <class S>
GenericResult<S> generic_fk(const Chain& chain, const Eigen::Matrix<S, Eigen::Dynamic, 1>& q) {
  GenericResult<S> out;
  Mat3<S> r = Mat3<S>::Identity();
  Vec3<S> t = Vec3<S>::Zero();
  for (int j = 0; j < chain.num_joints(); ++j) {
    const Joint& joint = chain.joints()[static_cast<std::size_t>(j)];
    t = t + r * joint.origin.translation().cast<S>();
    r = r * joint.origin.linear().cast<S>();
    const Vec3<S> z = r * joint.axis.cast<S>();
    out.axes.push_back(z);
    out.origins.push_back(t);
    out.prismatic[j] = joint.type == JointType::kPrismatic;
    if (out.prismatic[j]) {
      t = t + q[j] * z;
    } else {
      r = r * rodrigues<S>(joint.axis, q[j]);
    }
  }
  const Eigen::Isometry3d end = chain.tip_offset() * chain.tool();
  out.position = t + r * end.translation().cast<S>();
  out.rotation = r * end.linear().cast<S>();
  return out;
}

inline Eigen::VectorXd random_q(const Chain& chain, std::mt19937& rng) {
  Eigen::VectorXd q(chain.num_joints());
  for (int j = 0; j < chain.num_joints(); ++j) {
    double lo = chain.position_lower()[j];
    double hi = chain.position_upper()[j];
    if (!std::isfinite(lo)) lo = -3.5;
    if (!std::isfinite(hi)) hi = 3.5;
    q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

inline Eigen::VectorXd random_vector(int n, double scale, std::mt19937& rng) {
  Eigen::VectorXd v(n);
  for (int j = 0; j < n; ++j) v[j] = std::uniform_real_distribution<double>(-scale, scale)(rng);
  return v;
}

inline Chain kitchen_sink_chain() {
  Chain chain = Chain::from_urdf_string(make_urdf("sink", kitchen_sink_joints()), "base", "flange");
  chain.set_tool(0.01, -0.02, 0.15, 0.2, -0.3, 0.4);
  return chain;
}

inline Chain panda_with_tool() {
  Chain chain = panda_chain();
  chain.set_tool(0.0, 0.0, 0.1034, 0.0, 0.0, -0.7853981633974483);
  return chain;
}

}  // namespace ppfc::kinematics::test
