#include "ppfc/sim/faults.hpp"

#include <limits>
#include <stdexcept>

namespace ppfc::sim {

const char* to_string(FaultKind kind) {
  switch (kind) {
    case FaultKind::kSolverFailure:
      return "solver_failure";
    case FaultKind::kBudgetOverrun:
      return "budget_overrun";
    case FaultKind::kNanCost:
      return "nan_cost";
    case FaultKind::kSensorDropout:
      return "sensor_dropout";
    case FaultKind::kSensorOutlier:
      return "sensor_outlier";
    case FaultKind::kStaleMeasurement:
      return "stale_measurement";
  }
  return "?";
}

FaultKind fault_kind_from_string(const std::string& name) {
  std::string known;
  for (int i = 0; i < kNumFaultKinds; ++i) {
    const auto kind = static_cast<FaultKind>(i);
    if (name == to_string(kind)) return kind;
    known += (i ? ", " : "") + std::string(to_string(kind));
  }
  throw std::invalid_argument("unknown fault kind \"" + name + "\" (known: " + known + ")");
}

unsigned active_faults(const std::vector<FaultWindow>& windows, double t) {
  unsigned active = 0;
  for (const FaultWindow& w : windows) {
    if (t >= w.start && t < w.end) active |= 1u << static_cast<unsigned>(w.kind);
  }
  return active;
}

std::string fault_names(unsigned active) {
  std::string out;
  for (int i = 0; i < kNumFaultKinds; ++i) {
    if (has_fault(active, static_cast<FaultKind>(i))) {
      if (!out.empty()) out += '+';
      out += to_string(static_cast<FaultKind>(i));
    }
  }
  return out;
}

NanInjectingResidual::NanInjectingResidual(std::shared_ptr<const problems::StageResidual> inner,
                                           std::shared_ptr<const bool> armed)
    : inner_(std::move(inner)), armed_(std::move(armed)) {
  if (!inner_ || !armed_) throw std::invalid_argument("NanInjectingResidual: null argument");
}

void NanInjectingResidual::calc(const problems::StageContext& ctx, const problems::StageData& d,
                                Eigen::Ref<Eigen::VectorXd> r) const {
  inner_->calc(ctx, d, r);
  if (*armed_) r.setConstant(std::numeric_limits<double>::quiet_NaN());
}

void NanInjectingResidual::calc_diff(const problems::StageContext& ctx,
                                     const problems::StageData& d,
                                     problems::StagePartials& J) const {
  inner_->calc_diff(ctx, d, J);
  if (*armed_) J.dq.setConstant(std::numeric_limits<double>::quiet_NaN());
}

}  // namespace ppfc::sim
