#pragma once
// Fault injection in the closed loop (docs/simulation.md "Faults"): a scenario's
// `faults` section lists time windows during which one thing goes wrong. The closed
// loop applies them each control period and the controller has to cope; the log
// (`fault` and `event` columns) and the summary (`faults`) say what was injected and
// how the controller responded.
//
//   solver_failure     the solve's status is overwritten with a numerical failure
//   budget_overrun     the solve is reported to take `magnitude` seconds (default: 3 dt)
//                      with status time_budget; with a controller.solve_deadline it is late
//   nan_cost           the first cost term returns NaN residuals: a real NaN into the solver
//   sensor_dropout     the distance reading is invalid
//   sensor_outlier     the distance reading is off by `magnitude` metres (default 2 mm)
//   stale_measurement  the distance reading stops updating (the last sample, its old time)
#include <memory>
#include <string>
#include <vector>

#include "ppfc/problems/ocp.hpp"
#include "ppfc/problems/stage.hpp"

namespace ppfc::sim {

enum class FaultKind {
  kSolverFailure,
  kBudgetOverrun,
  kNanCost,
  kSensorDropout,
  kSensorOutlier,
  kStaleMeasurement,
};
inline constexpr int kNumFaultKinds = 6;
const char* to_string(FaultKind kind);
// Throws std::invalid_argument listing the known names.
FaultKind fault_kind_from_string(const std::string& name);

struct FaultWindow {
  FaultKind kind = FaultKind::kSolverFailure;
  double start = 0.0, end = 0.0;  // [s], active for start <= t < end
  double magnitude = 0.0;         // kind-specific (see above); 0: the default
};

// The windows active at time t (bit i set: FaultKind i).
unsigned active_faults(const std::vector<FaultWindow>& windows, double t);
inline bool has_fault(unsigned active, FaultKind kind) {
  return (active >> static_cast<unsigned>(kind)) & 1u;
}
// "solver_failure+sensor_outlier" (empty when none).
std::string fault_names(unsigned active);

// A stage residual that forwards to another one and, while `armed`, returns NaN: the
// fault a buggy or badly conditioned cost term produces.
class NanInjectingResidual final : public problems::StageResidual {
 public:
  NanInjectingResidual(std::shared_ptr<const problems::StageResidual> inner,
                       std::shared_ptr<const bool> armed);
  std::string name() const override { return inner_->name(); }
  int dimension(int n) const override { return inner_->dimension(n); }
  unsigned reads() const override { return inner_->reads(); }
  kinematics::Level kinematics_level() const override { return inner_->kinematics_level(); }
  bool is_affine() const override { return inner_->is_affine(); }
  bool diagonal_partials() const override { return inner_->diagonal_partials(); }
  void calc(const problems::StageContext& ctx, const problems::StageData& d,
            Eigen::Ref<Eigen::VectorXd> r) const override;
  void calc_diff(const problems::StageContext& ctx, const problems::StageData& d,
                 problems::StagePartials& J) const override;

 private:
  std::shared_ptr<const problems::StageResidual> inner_;
  std::shared_ptr<const bool> armed_;
};

}  // namespace ppfc::sim
