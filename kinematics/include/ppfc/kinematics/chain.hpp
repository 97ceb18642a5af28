#pragma once
// ppfc::kinematics::Chain: the immutable model of a serial kinematic chain between a
// base link and a tip link of a URDF, plus a tool (TCP) transform after the tip.
// Evaluation lives in evaluate.hpp and works on a preallocated ChainData.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

namespace ppfc::kinematics {

enum class JointType { kRevolute, kContinuous, kPrismatic };

const char* to_string(JointType type);

// The rigid body a moving joint carries (its child link, with the links fixed to it
// further along the chain folded in): what a dynamics model needs. ppfc's own
// kinematics never read it.
struct Inertial {
  double mass = 0.0;                                  // [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // centre of mass, link frame [m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the com, link axes [kg m^2]
};

// One moving joint of the chain, as described by the URDF.
struct Joint {
  std::string name;
  JointType type = JointType::kRevolute;
  // Pose of the joint frame in the frame of the previous moving joint's child link (or of
  // the base link for the first joint), with the fixed joints in between folded in.
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  // Unit joint axis in the joint frame.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double lower = 0.0;  // position limits (rad or m); +-infinity for continuous joints
  double upper = 0.0;
  double velocity = 0.0;  // velocity limit (rad/s or m/s); infinity if the URDF gives none
  // From URDF extensions of <limit> (drake:acceleration, ppfc:acceleration, ppfc:jerk;
  // docs/scenario.md); infinity where the URDF gives none.
  double acceleration = 0.0;  // rad/s^2 or m/s^2
  double jerk = 0.0;          // rad/s^3 or m/s^3
  double effort = 0.0;        // <limit effort> [N m or N]; infinity if the URDF gives none
  // The child link's <inertial> (with the fixed links up to the next moving joint, or
  // the tip link after the last one, folded in); false: none of them has one.
  bool has_inertial = false;
  Inertial inertial;
  std::string link;  // the child link's name (errors name it)
};

// URDF rpy: fixed-axis roll-pitch-yaw, R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw);
Eigen::Isometry3d transform_from_xyz_rpy(double x, double y, double z, double roll, double pitch,
                                         double yaw);

class Chain {
 public:
  // Parse a URDF document (string or file) and extract the chain base_link -> tip_link.
  // Throws KinematicsError naming the culprit on any bad input.
  static Chain from_urdf_string(const std::string& urdf_xml, const std::string& base_link,
                                const std::string& tip_link);
  static Chain from_urdf_file(const std::filesystem::path& urdf_file, const std::string& base_link,
                              const std::string& tip_link);

  int num_joints() const { return static_cast<int>(joints_.size()); }
  const std::vector<Joint>& joints() const { return joints_; }
  std::vector<std::string> joint_names() const;
  const std::string& robot_name() const { return robot_name_; }
  const std::string& base_link() const { return base_link_; }
  const std::string& tip_link() const { return tip_link_; }

  // Fixed transform from the last moving joint's child link to the tip link (the fixed
  // joints after the last moving joint, folded).
  const Eigen::Isometry3d& tip_offset() const { return tip_offset_; }

  // Tool (TCP) frame in the tip link frame; identity by default. The tool axis n is the
  // tool frame's z axis.
  const Eigen::Isometry3d& tool() const { return tool_; }
  void set_tool(const Eigen::Isometry3d& tip_to_tool);
  void set_tool(double x, double y, double z, double roll, double pitch, double yaw);

  // Limits, in chain order. Accelerations and jerks are not standard URDF data: the
  // URDF's extension attributes (Joint::acceleration, Joint::jerk), +infinity where
  // there are none; set_acceleration_limits replaces them (a scenario's own values).
  const Eigen::VectorXd& position_lower() const { return q_min_; }
  const Eigen::VectorXd& position_upper() const { return q_max_; }
  const Eigen::VectorXd& velocity_limits() const { return qd_max_; }
  const Eigen::VectorXd& acceleration_limits() const { return qdd_max_; }
  const Eigen::VectorXd& jerk_limits() const { return qdj_max_; }
  // Positive (possibly infinite) values, one per joint.
  void set_acceleration_limits(const Eigen::VectorXd& qdd_max);
  // Narrower position limits than the URDF's (a cell's own limits, or a test that makes
  // one bind): one pair per joint, lower < upper, inside the URDF range; throws
  // KinematicsError naming the joint otherwise.
  void set_position_limits(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);

  // Internal, canonical form used by the evaluation (see evaluate.cpp): every joint is
  // re-expressed so that it moves about / along its local z axis.
  struct Canonical {
    Eigen::Matrix3d rotation;     // fixed rotation before the joint motion
    Eigen::Vector3d translation;  // fixed translation before the joint motion
    bool identity_rotation = false;
    bool prismatic = false;
  };
  const std::vector<Canonical>& canonical() const { return canonical_; }
  const Eigen::Matrix3d& end_rotation() const { return end_rotation_; }
  const Eigen::Vector3d& end_translation() const { return end_translation_; }

 private:
  Chain() = default;
  void rebuild_canonical();

  std::string robot_name_;
  std::string base_link_;
  std::string tip_link_;
  std::vector<Joint> joints_;
  Eigen::Isometry3d tip_offset_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d tool_ = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q_min_, q_max_, qd_max_, qdd_max_, qdj_max_;

  std::vector<Canonical> canonical_;
  Eigen::Matrix3d end_rotation_ = Eigen::Matrix3d::Identity();  // canonical last frame -> tool
  Eigen::Vector3d end_translation_ = Eigen::Vector3d::Zero();
};

}  // namespace ppfc::kinematics
