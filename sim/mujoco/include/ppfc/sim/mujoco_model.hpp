#pragma once
// The MuJoCo model of a ppfc chain (docs/simulation.md "The MuJoCo plant"): MJCF text
// generated from the same kinematics::Chain the controller uses (joint origins, axes,
// limits, the links' inertials, the tool), so that both always agree. Loaded from
// memory (a MuJoCo virtual file); the models are owned by MujocoModel.
#include <memory>
#include <string>

#include "ppfc/kinematics/chain.hpp"
#include "ppfc/sim/surface.hpp"

struct mjModel_;
struct mjData_;

namespace ppfc::sim {

// The tool's contact geometry (polishing): a frictionless sphere whose front point is
// the TCP (its centre `radius` behind it along the tool axis z), touching the
// true-surface geoms (ppfc/sim/mujoco_surface.hpp). MuJoCo's soft contact is set to
// the normal stiffness k_c and damping ratio zeta: at rest its force is
//   f = R^-1 a_ref = d / (1 - d) (K / d) pen / A,
// with R = (1 - d) A / d the constraint's regulariser, d the constant impedance
// (solimp), A MuJoCo's approximate inverse mass of the tool body (efc_diagApprox:
// body_invweight0), a_ref = (K / d) pen the reference acceleration of the direct solref
// (-K, -B) (MuJoCo 2.2 divides it by d: measured, tests/sim/test_mujoco_surface.cpp);
// so K = k_c A (1 - d) and B = 2 zeta sqrt(k_c / A) A (1 - d).
struct ToolContactOptions {
  double radius = 0.0;         // [m] 0: no tool geometry
  double stiffness = 5000.0;   // [N/m] k_c
  double damping_ratio = 1.0;  // zeta, with the tool body's effective mass 1 / A
  double impedance = 0.9;      // d in (0, 1)
};

struct MujocoModelOptions {
  double timestep = 1e-3;     // [s] MuJoCo's integration step (the joint controller's period)
  double tool_mass = 0.0;     // [kg] rigid tool, at the middle of flange -> TCP
  double payload_mass = 0.0;  // [kg] a point mass at the TCP
  // The true surface as static geoms (mujoco_surface.hpp; null or a surface without a
  // MuJoCo form: none). Only read while the model is built.
  const Surface* surface = nullptr;
  ToolContactOptions tool_contact;
};

/// The MJCF document: one body per moving joint (bodies named after the child links),
/// a body "tool" at the TCP with the site "tcp" (and the geom "tool" of the tool
/// contact), the true surface's geoms in the world body. Throws std::invalid_argument naming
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
  /// The tool's contact geom (-1: none) and whether the true surface has geoms.
  [[nodiscard]] int tool_geom() const { return tool_geom_; }
  [[nodiscard]] bool has_surface() const { return has_surface_; }

 private:
  void set_tool_contact(const ToolContactOptions& contact);  // solref from k_c, zeta

  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  int tcp_site_ = -1;
  int tool_geom_ = -1;
  bool has_surface_ = false;
};

}  // namespace ppfc::sim
