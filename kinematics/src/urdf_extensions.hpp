// Joint limits that URDF itself does not carry, read from extension attributes of a
// joint's <limit> (urdf_extensions.cpp; docs/scenario.md "Acceleration and jerk limits
// from the URDF"):
//   <limit ... drake:acceleration="8.57"/>                  Drake's form [rad/s^2 or m/s^2]
//   <limit ... ppfc:acceleration="15" ppfc:jerk="7500"/>    ppfc's (jerk [rad/s^3, m/s^3])
// ppfc:acceleration wins over drake:acceleration on the same joint. urdfdom drops both,
// so they are read from the document itself.
#pragma once

#include <limits>
#include <map>
#include <string>

namespace ppfc::kinematics::detail {

struct ExtensionLimits {
  double acceleration = std::numeric_limits<double>::infinity();
  double jerk = std::numeric_limits<double>::infinity();
};

// Per joint name, the joints with at least one extension limit. Throws KinematicsError
// naming the joint and attribute on a value that is not a positive finite number. Only
// for text that passed check_xml_text.
std::map<std::string, ExtensionLimits> read_extension_limits(const std::string& xml);

}  // namespace ppfc::kinematics::detail
