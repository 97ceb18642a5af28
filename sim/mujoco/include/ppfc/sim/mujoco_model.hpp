#pragma once
// The MuJoCo model of a ppfc chain (docs/simulation.md "The MuJoCo plant"): MJCF text
// generated from the same kinematics::Chain the controller uses (joint origins, axes,
// limits, the links' inertials, the tool), so that both always agree. Loaded from
// memory (a MuJoCo virtual file); the models are owned by MujocoModel.
#include <memory>
#include <string>

#include "ppfc/kinematics/chain.hpp"

struct mjModel_;
struct mjData_;

namespace ppfc::sim {

struct MujocoModelOptions {
  double timestep = 1e-3;     // [s] MuJoCo's integration step (the joint controller's period)
  double tool_mass = 0.0;     // [kg] rigid tool, at the middle of flange -> TCP
  double payload_mass = 0.0;  // [kg] a point mass at the TCP
};

/// The MJCF document: one body per moving joint (bodies named after the child links),
/// a body "tool" at the TCP with the site "tcp". Throws std::invalid_argument naming
/// the link when a moving body has no inertial data (MuJoCo needs mass and inertia of
/// every moving body), or its mass or inertia is not positive.
[[nodiscard]] std::string mjcf_from_chain(const kinematics::Chain& chain,
                                          const MujocoModelOptions& options);

/// A compiled model and its data.
class MujocoModel {
 public:
  /// Compiles mjcf_from_chain(chain, options); throws std::runtime_error with MuJoCo's
  /// message if MuJoCo refuses it.
  MujocoModel(const kinematics::Chain& chain, const MujocoModelOptions& options);
  ~MujocoModel();
  MujocoModel(const MujocoModel&) = delete;
  MujocoModel& operator=(const MujocoModel&) = delete;

  [[nodiscard]] const mjModel_* model() const { return model_; }
  [[nodiscard]] mjData_* data() const { return data_; }
  [[nodiscard]] int tcp_site() const { return tcp_site_; }

 private:
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  int tcp_site_ = -1;
};

}  // namespace ppfc::sim
