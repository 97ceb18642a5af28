// `ppfc fk`: forward kinematics and geometric Jacobian of a URDF chain at one
// configuration, printed as JSON.
#include <nlohmann/json.hpp>

#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "ppfc/kinematics/kinematics.hpp"

namespace {

namespace kin = ppfc::kinematics;

struct FkOptions {
  std::string urdf;
  std::string base;
  std::string tip;
  std::vector<double> tool;
  std::vector<double> q;
};

nlohmann::json to_json(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

int run_fk(const FkOptions& options) {
  const bool embedded = options.urdf.empty();
  if (!embedded && (options.base.empty() || options.tip.empty())) {
    throw ppfc::app::UsageError("--base and --tip are required with --urdf");
  }
  const std::string base = options.base.empty() ? kin::kPandaBaseLink : options.base;
  const std::string tip = options.tip.empty() ? kin::kPandaFlangeLink : options.tip;
  kin::Chain chain = embedded
                         ? kin::Chain::from_urdf_string(std::string(kin::panda_urdf()), base, tip)
                         : kin::Chain::from_urdf_file(options.urdf, base, tip);
  if (!options.tool.empty()) {
    if (options.tool.size() != 6) {
      throw ppfc::app::UsageError("--tool expects 6 numbers: x y z roll pitch yaw");
    }
    chain.set_tool(options.tool[0], options.tool[1], options.tool[2], options.tool[3],
                   options.tool[4], options.tool[5]);
  }
  if (static_cast<int>(options.q.size()) != chain.num_joints()) {
    throw ppfc::app::UsageError("--q has " + std::to_string(options.q.size()) +
                                " values but the chain from '" + base + "' to '" + tip + "' has " +
                                std::to_string(chain.num_joints()) + " joints");
  }
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(
      options.q.data(), static_cast<Eigen::Index>(options.q.size()));
  kin::ChainData data(chain);
  kin::compute_jacobian(chain, data, q);

  nlohmann::json out;
  out["urdf"] = embedded ? std::string("<embedded panda>") : options.urdf;
  out["robot"] = chain.robot_name();
  out["base"] = base;
  out["tip"] = tip;
  out["joints"] = chain.joint_names();
  out["q"] = options.q;
  out["position"] = to_json(data.position);
  nlohmann::json rotation = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) {
    rotation.push_back(to_json(data.rotation.row(r).transpose()));
  }
  out["rotation"] = rotation;
  out["axis"] = to_json(data.axis);
  nlohmann::json jacobian = nlohmann::json::array();
  for (int r = 0; r < 6; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < data.jacobian.cols(); ++c) row.push_back(data.jacobian(r, c));
    jacobian.push_back(row);
  }
  out["jacobian"] = jacobian;
  std::cout << out.dump(2) << "\n";
  return 0;
}

const ppfc::app::CommandRegistration kFkCommand{ppfc::app::Command{
    "fk", "Forward kinematics: tool pose, axis and geometric Jacobian of a URDF chain, as JSON",
    [](CLI::App& sub) -> std::function<int()> {
      auto options = std::make_shared<FkOptions>();
      sub.add_option("--urdf", options->urdf,
                     "URDF file; default: the embedded Franka Emika Panda (robots/panda.urdf), "
                     "base panda_link0, tip panda_link8");
      sub.add_option("--base", options->base,
                     "Base link (default with the embedded Panda: "
                     "panda_link0)");
      sub.add_option("--tip", options->tip,
                     "Tip link (default with the embedded Panda: panda_link8, the flange)");
      sub.add_option("--tool", options->tool,
                     "Tool (TCP) frame in the tip frame: x y z roll pitch yaw (m, rad; URDF "
                     "rpy convention); the tool axis is its z axis")
          ->expected(6);
      sub.add_option("--q", options->q, "Joint positions, comma separated: v1,...,vn")
          ->delimiter(',')
          ->required();
      return [options] { return run_fk(*options); };
    }}};

}  // namespace
