#pragma once
// The Franka Emika Panda shipped with ppfc (robots/panda.urdf, embedded at build time).
// Its numbers are Franka Emika's published modified-DH parameters and joint limits.
#include <array>
#include <string_view>

#include "ppfc/kinematics/chain.hpp"

namespace ppfc::kinematics {

inline constexpr int kPandaJoints = 7;
inline constexpr const char* kPandaBaseLink = "panda_link0";
inline constexpr const char* kPandaFlangeLink = "panda_link8";

// Published joint acceleration limits (rad/s^2); URDF cannot carry them.
inline constexpr std::array<double, kPandaJoints> kPandaAccelerationLimits = {
    15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0};

// Published joint jerk limits (rad/s^3): checked by the simulated robot (sim/robot.hpp).
inline constexpr std::array<double, kPandaJoints> kPandaJerkLimits = {
    7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0};

// The text of robots/panda.urdf as it was at build time.
std::string_view panda_urdf();

// The chain panda_link0 -> panda_link8 (flange) with the acceleration limits set and an
// identity tool.
Chain panda_chain();

}  // namespace ppfc::kinematics
