#pragma once
// The one exception type of ppfc::kinematics: every bad input (unreadable or malformed
// URDF, unknown link, no path between base and tip, unsupported or degenerate joint,
// non-finite numbers, wrong vector sizes) is reported as a KinematicsError whose
// message names the culprit.
#include <stdexcept>
#include <string>

namespace ppfc::kinematics {

class KinematicsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ppfc::kinematics
