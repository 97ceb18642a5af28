// Loading a Chain from a URDF with urdfdom. urdfdom reports parse problems through
// console_bridge (to stderr by default); while parsing, those messages are captured by
// our own handler and reported in the KinematicsError instead.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>
#include <vector>

#include "ppfc/kinematics/chain.hpp"
#include "ppfc/kinematics/error.hpp"
#include "ppfc/kinematics/text_file.hpp"
#include "urdf_extensions.hpp"
#include "urdf_precheck.hpp"

namespace ppfc::kinematics {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages_.empty()) messages_ += "; ";
      messages_ += text;
    }
  }
  const std::string& messages() const { return messages_; }

 private:
  std::string messages_;
};

// Parses with console_bridge output redirected to `handler` (console_bridge state is
// global, hence the mutex).
urdf::ModelInterfaceSharedPtr parse_quietly(const std::string& xml, CapturingHandler& handler,
                                            std::string& exception_text) {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  const console_bridge::LogLevel previous_level = console_bridge::getLogLevel();
  console_bridge::useOutputHandler(&handler);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_WARN);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    exception_text = e.what();
    model.reset();
  } catch (...) {
    exception_text = "unknown exception";
    model.reset();
  }
  console_bridge::useOutputHandler(previous);
  console_bridge::setLogLevel(previous_level);
  return model;
}

// The largest <origin> xyz component [m] (docs/scenario.md): far beyond any robot,
// small enough that sums of origins stay finite.
constexpr double kMaxOriginOffset = 1e3;

bool finite(const urdf::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

Eigen::Isometry3d to_isometry(const urdf::Pose& pose, const std::string& joint_name) {
  const urdf::Rotation& r = pose.rotation;
  if (!finite(pose.position) || !std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.z) ||
      !std::isfinite(r.w)) {
    throw KinematicsError("joint '" + joint_name + "' has a non-finite <origin> (xyz or rpy)");
  }
  Eigen::Quaterniond quaternion(r.w, r.x, r.y, r.z);
  if (quaternion.norm() < 1e-9) {
    throw KinematicsError("joint '" + joint_name + "' has a degenerate <origin> rotation");
  }
  const Eigen::Vector3d xyz(pose.position.x, pose.position.y, pose.position.z);
  if (xyz.cwiseAbs().maxCoeff() > kMaxOriginOffset) {
    std::ostringstream os;
    os << "joint '" << joint_name << "' has an <origin> xyz [" << xyz.x() << " " << xyz.y() << " "
       << xyz.z() << "] beyond the limit of " << kMaxOriginOffset << " m per component";
    throw KinematicsError(os.str());
  }
  quaternion.normalize();
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = quaternion.toRotationMatrix();
  iso.translation() = xyz;
  return iso;
}

bool finite(const Eigen::Isometry3d& iso) {
  return iso.matrix().allFinite();
}

// Adds link's <inertial> (pose `link_in_body` in the body frame) to the body's: masses
// add, the com is the weighted mean, the inertias move to it (parallel axes).
void add_inertial(const urdf::Link& link, const Eigen::Isometry3d& link_in_body, Joint& body) {
  if (!link.inertial) return;
  const urdf::Inertial& in = *link.inertial;
  const Eigen::Isometry3d frame = link_in_body * to_isometry(in.origin, "inertial of " + link.name);
  Eigen::Matrix3d i_link;
  i_link << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!std::isfinite(in.mass) || in.mass < 0.0 || !i_link.allFinite()) {
    throw KinematicsError("link '" + link.name + "' has a negative or non-finite <inertial>");
  }
  const Eigen::Matrix3d r = frame.linear();
  const Eigen::Vector3d c = frame.translation();
  Inertial& b = body.inertial;
  const double mass = b.mass + in.mass;
  const Eigen::Vector3d com = mass > 0.0 ? ((b.mass * b.com + in.mass * c) / mass).eval() : c;
  auto shift = [&](double m, const Eigen::Vector3d& d) {  // m (|d|^2 I - d d^T)
    return (m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose())).eval();
  };
  b.inertia =
      b.inertia + shift(b.mass, b.com - com) + r * i_link * r.transpose() + shift(in.mass, c - com);
  b.mass = mass;
  b.com = com;
  body.has_inertial = true;
}

}  // namespace

const char* to_string(JointType type) {
  switch (type) {
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
  }
  return "unknown";
}

Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d transform_from_xyz_rpy(double x, double y, double z, double roll, double pitch,
                                         double yaw) {
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = rotation_from_rpy(roll, pitch, yaw);
  iso.translation() = Eigen::Vector3d(x, y, z);
  return iso;
}

Chain Chain::from_urdf_file(const std::filesystem::path& urdf_file, const std::string& base_link,
                            const std::string& tip_link) {
  const std::string text = [&] {
    try {
      return read_text_file(urdf_file, "URDF file");  // the Panda's URDF is 20 kB
    } catch (const TextFileError& e) {
      throw KinematicsError(e.what());
    }
  }();
  try {
    return from_urdf_string(text, base_link, tip_link);
  } catch (const KinematicsError& e) {
    throw KinematicsError("URDF file '" + urdf_file.string() + "': " + e.what());
  }
}

Chain Chain::from_urdf_string(const std::string& urdf_xml, const std::string& base_link,
                              const std::string& tip_link) {
  if (const std::string problem = detail::check_xml_text(urdf_xml); !problem.empty()) {
    throw KinematicsError("malformed URDF: " + problem);
  }
  if (const std::string loop = detail::find_joint_loop(urdf_xml); !loop.empty()) {
    throw KinematicsError("malformed URDF: " + loop);
  }
  CapturingHandler handler;
  std::string exception_text;
  const urdf::ModelInterfaceSharedPtr model = parse_quietly(urdf_xml, handler, exception_text);
  // A URDF whose joints form a loop gives links that own each other (child_links are
  // shared pointers): unlink them when the model is dropped, or the model leaks.
  struct UnlinkOnExit {
    const urdf::ModelInterfaceSharedPtr& model;
    ~UnlinkOnExit() {
      if (!model) return;
      for (auto& entry : model->links_) {
        if (entry.second) entry.second->clear();
      }
    }
  } unlink_on_exit{model};
  if (!model) {
    std::string detail = handler.messages();
    if (!exception_text.empty()) detail += (detail.empty() ? "" : "; ") + exception_text;
    if (detail.empty()) detail = "urdfdom rejected the document";
    if (const std::string place = detail::locate_xml_error(urdf_xml); !place.empty()) {
      detail += " (" + place + ")";
    }
    throw KinematicsError("malformed URDF: " + detail);
  }

  // A misspelt link is the commonest mistake: name the links there are.
  auto links = [&] {
    std::string names;
    std::size_t count = 0;
    for (const auto& [name, link] : model->links_) {
      if (++count > 30) {
        names += ", ... (" + std::to_string(model->links_.size()) + " in all)";
        break;
      }
      names += (names.empty() ? "" : ", ") + name;
    }
    return names;
  };
  const urdf::LinkConstSharedPtr base = model->getLink(base_link);
  if (!base) {
    throw KinematicsError("unknown link '" + base_link + "' (base link) in robot '" +
                          model->getName() + "'; its links: " + links());
  }
  const urdf::LinkConstSharedPtr tip = model->getLink(tip_link);
  if (!tip) {
    throw KinematicsError("unknown link '" + tip_link + "' (tip link) in robot '" +
                          model->getName() + "'; its links: " + links());
  }

  // Walk from the tip up to the base through the parent links.
  std::vector<urdf::JointConstSharedPtr> path;
  urdf::LinkConstSharedPtr link = tip;
  while (link->name != base_link) {
    const urdf::JointConstSharedPtr joint = link->parent_joint;
    if (!joint) {
      throw KinematicsError("no path from base '" + base_link + "' to tip '" + tip_link + "': '" +
                            base_link + "' is not an ancestor of '" + tip_link +
                            "' (walking up from the tip reached the root link '" + link->name +
                            "')");
    }
    path.push_back(joint);
    link = model->getLink(joint->parent_link_name);
    if (!link) {
      throw KinematicsError("joint '" + joint->name + "' has an unknown parent link '" +
                            joint->parent_link_name + "'");
    }
    if (path.size() > 100000) {
      throw KinematicsError("cycle in the URDF tree above link '" + tip_link + "'");
    }
  }
  std::reverse(path.begin(), path.end());
  const auto extensions = detail::read_extension_limits(urdf_xml);

  Chain chain;
  chain.robot_name_ = model->getName();
  chain.base_link_ = base_link;
  chain.tip_link_ = tip_link;
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();
  for (const auto& joint : path) {
    const Eigen::Isometry3d origin =
        to_isometry(joint->parent_to_joint_origin_transform, joint->name);
    if (joint->type == urdf::Joint::FIXED) {
      pending = pending * origin;
      // A link fixed to the last moving body is part of it.
      if (!chain.joints_.empty()) {
        add_inertial(*model->getLink(joint->child_link_name), pending, chain.joints_.back());
      }
      continue;
    }
    Joint j;
    j.name = joint->name;
    switch (joint->type) {
      case urdf::Joint::REVOLUTE:
        j.type = JointType::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        j.type = JointType::kContinuous;
        break;
      case urdf::Joint::PRISMATIC:
        j.type = JointType::kPrismatic;
        break;
      case urdf::Joint::FLOATING:
        throw KinematicsError("joint '" + joint->name +
                              "' is floating: only revolute, continuous, prismatic and fixed "
                              "joints are supported");
      case urdf::Joint::PLANAR:
        throw KinematicsError("joint '" + joint->name +
                              "' is planar: only revolute, continuous, prismatic and fixed "
                              "joints are supported");
      default:
        throw KinematicsError("joint '" + joint->name + "' has an unknown type");
    }
    if (joint->mimic) {
      throw KinematicsError("joint '" + joint->name + "' mimics joint '" +
                            joint->mimic->joint_name + "': mimic joints are not supported");
    }
    if (!finite(joint->axis)) {
      throw KinematicsError("joint '" + joint->name + "' has a non-finite <axis>");
    }
    const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
    if (axis.norm() < 1e-12) {
      throw KinematicsError("joint '" + joint->name + "' has a zero <axis>");
    }
    // |axis|^2 overflows above ~1e154: normalized() would give the zero vector (then a
    // rotation about z).
    if (!std::isfinite(axis.squaredNorm())) {
      throw KinematicsError("joint '" + joint->name +
                            "' has an <axis> too large to normalise (|axis|^2 overflows)");
    }
    j.axis = axis.normalized();
    j.origin = pending * origin;
    pending.setIdentity();

    if (j.type == JointType::kContinuous) {
      j.lower = -kInf;
      j.upper = kInf;
    } else if (joint->limits) {
      j.lower = joint->limits->lower;
      j.upper = joint->limits->upper;
    } else {
      j.lower = -kInf;
      j.upper = kInf;
    }
    if (std::isnan(j.lower) || std::isnan(j.upper) || j.lower > j.upper) {
      throw KinematicsError("joint '" + joint->name + "' has invalid position limits [" +
                            std::to_string(j.lower) + ", " + std::to_string(j.upper) + "]");
    }
    j.velocity = kInf;
    if (joint->limits) {
      const double v = joint->limits->velocity;
      if (std::isnan(v) || v < 0.0) {
        throw KinematicsError("joint '" + joint->name + "' has an invalid velocity limit " +
                              std::to_string(v));
      }
      if (v > 0.0) j.velocity = v;
    }
    const auto ext = extensions.find(joint->name);
    const detail::ExtensionLimits limits =
        ext != extensions.end() ? ext->second : detail::ExtensionLimits{};
    j.acceleration = limits.acceleration;
    j.jerk = limits.jerk;
    j.effort = kInf;
    if (joint->limits && joint->limits->effort > 0.0 && std::isfinite(joint->limits->effort)) {
      j.effort = joint->limits->effort;
    }
    j.link = joint->child_link_name;
    add_inertial(*model->getLink(joint->child_link_name), Eigen::Isometry3d::Identity(), j);
    chain.joints_.push_back(std::move(j));
  }
  if (chain.joints_.empty()) {
    throw KinematicsError("the chain from '" + base_link + "' to '" + tip_link +
                          "' has no moving joint");
  }
  chain.tip_offset_ = pending;

  const Eigen::Index n = chain.num_joints();
  chain.q_min_.resize(n);
  chain.q_max_.resize(n);
  chain.qd_max_.resize(n);
  chain.qdd_max_.resize(n);
  chain.qdj_max_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Joint& j = chain.joints_[static_cast<std::size_t>(i)];
    chain.q_min_[i] = j.lower;
    chain.q_max_[i] = j.upper;
    chain.qd_max_[i] = j.velocity;
    chain.qdd_max_[i] = j.acceleration;
    chain.qdj_max_[i] = j.jerk;
  }
  chain.rebuild_canonical();
  return chain;
}

std::vector<std::string> Chain::joint_names() const {
  std::vector<std::string> names;
  names.reserve(joints_.size());
  for (const Joint& j : joints_) names.push_back(j.name);
  return names;
}

void Chain::set_tool(const Eigen::Isometry3d& tip_to_tool) {
  if (!finite(tip_to_tool)) {
    throw KinematicsError("tool transform is not finite");
  }
  const Eigen::Matrix3d r = tip_to_tool.linear();
  if (!(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-9) || r.determinant() < 0.0) {
    throw KinematicsError("tool transform rotation is not a proper rotation matrix");
  }
  tool_ = tip_to_tool;
  rebuild_canonical();
}

void Chain::set_tool(double x, double y, double z, double roll, double pitch, double yaw) {
  set_tool(transform_from_xyz_rpy(x, y, z, roll, pitch, yaw));
}

void Chain::set_acceleration_limits(const Eigen::VectorXd& qdd_max) {
  if (qdd_max.size() != num_joints()) {
    throw KinematicsError("expected " + std::to_string(num_joints()) +
                          " acceleration limits, got " + std::to_string(qdd_max.size()));
  }
  for (Eigen::Index i = 0; i < qdd_max.size(); ++i) {
    if (std::isnan(qdd_max[i]) || qdd_max[i] <= 0.0) {
      throw KinematicsError("acceleration limit of joint '" +
                            joints_[static_cast<std::size_t>(i)].name + "' must be positive, got " +
                            std::to_string(qdd_max[i]));
    }
  }
  qdd_max_ = qdd_max;
}

void Chain::set_position_limits(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  if (lower.size() != num_joints() || upper.size() != num_joints()) {
    throw KinematicsError("expected " + std::to_string(num_joints()) + " position limits, got " +
                          std::to_string(lower.size()) + " lower and " +
                          std::to_string(upper.size()) + " upper");
  }
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    const Joint& j = joints_[static_cast<std::size_t>(i)];
    if (!(lower[i] < upper[i]) || lower[i] < j.lower || upper[i] > j.upper) {
      throw KinematicsError("position limits of joint '" + j.name + "': [" +
                            std::to_string(lower[i]) + ", " + std::to_string(upper[i]) +
                            "] must be an interval inside the URDF's [" + std::to_string(j.lower) +
                            ", " + std::to_string(j.upper) + "]");
    }
  }
  q_min_ = lower;
  q_max_ = upper;
}

// Canonical form: joint j moves about (revolute) or along (prismatic) the z axis of a
// frame rotated by A_j, where A_j e_z = axis_j. Then
//   child_j = joint_j * Rot(axis_j, q) = (origin_j A_j) Rz(q) A_j^T,
// and A_j^T is folded into the next fixed transform.
void Chain::rebuild_canonical() {
  canonical_.clear();
  canonical_.reserve(joints_.size());
  Eigen::Matrix3d previous_at = Eigen::Matrix3d::Identity();  // A_{j-1}^T
  for (const Joint& j : joints_) {
    Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
    if (j.axis != Eigen::Vector3d::UnitZ()) {
      a = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), j.axis).toRotationMatrix();
    }
    Canonical c;
    c.rotation = previous_at * j.origin.linear() * a;
    c.translation = previous_at * j.origin.translation();
    c.identity_rotation = c.rotation == Eigen::Matrix3d::Identity();
    c.prismatic = j.type == JointType::kPrismatic;
    canonical_.push_back(c);
    previous_at = a.transpose();
  }
  const Eigen::Isometry3d end = tip_offset_ * tool_;
  end_rotation_ = previous_at * end.linear();
  end_translation_ = previous_at * end.translation();
}

}  // namespace ppfc::kinematics
