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

// Joint friction identified by Gaz, Cognetti, Oliva, Robuffo Giordano, De Luca (RA-L
// 2019, "Dynamic Identification of the Franka Emika Panda Robot With Retrieval of
// Feasible Parameters Using Penalty-Based Optimization"), their sigmoid model
//   tau_f,i(q'_i) = phi1_i / (1 + exp(-phi2_i (q'_i + phi3_i))) - phi1_i / (1 + exp(-phi2_i
//   phi3_i))
// [N m]; the link inertials of the same paper are in robots/panda.urdf.
struct PandaFriction {
  std::array<double, kPandaJoints> phi1, phi2, phi3;
};
inline constexpr PandaFriction kPandaFriction = {
    {0.54615, 0.87224, 0.64068, 1.2794, 0.83904, 0.30301, 0.56489},
    {5.1181, 9.0657, 10.136, 5.5903, 8.3469, 17.133, 10.336},
    {0.039533, 0.025882, -0.04607, 0.036194, 0.026226, -0.021047, 0.0035526}};

// The text of robots/panda.urdf as it was at build time.
std::string_view panda_urdf();

// The chain panda_link0 -> panda_link8 (flange) with the acceleration limits set and an
// identity tool.
Chain panda_chain();

}  // namespace ppfc::kinematics
