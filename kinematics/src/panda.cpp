#include "ppfc/kinematics/panda.hpp"

#include "panda_urdf_text.hpp"

namespace ppfc::kinematics {

std::string_view panda_urdf() {
  return detail::kPandaUrdfText;
}

Chain panda_chain() {
  Chain chain =
      Chain::from_urdf_string(std::string(panda_urdf()), kPandaBaseLink, kPandaFlangeLink);
  chain.set_acceleration_limits(
      Eigen::Map<const Eigen::VectorXd>(kPandaAccelerationLimits.data(), kPandaJoints));
  return chain;
}

}  // namespace ppfc::kinematics
