// An external controller from a registry (a plugin's, ppfc/control/plugin.hpp) selected
// by the scenario's external_controller.kind: read, written back, refused when unknown
// or given bad params, and run by the closed loop.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "ppfc/control/external_registry.hpp"
#include "ppfc/sim/closed_loop.hpp"
#include "ppfc/sim/scenario.hpp"

namespace {

using namespace ppfc;
using ::testing::HasSubstr;

// Counts its calls and moves the tool along n at a constant `speed`.
class Constant final : public control::ExternalController {
 public:
  Constant(double speed, std::shared_ptr<long> calls) : speed_(speed), calls_(std::move(calls)) {}
  std::string name() const override { return "constant"; }
  double normal_velocity(const control::ExternalInput&) override {
    ++*calls_;
    return speed_;
  }

 private:
  double speed_;
  std::shared_ptr<long> calls_;
};

control::ExternalControllerRegistry registry(std::shared_ptr<long> calls) {
  control::ExternalControllerRegistry r;
  r.add("constant", [calls](const control::ExternalParameters& p) {
    control::ExternalControllerRegistry::check_parameters("constant", p, {"speed"});
    return std::make_unique<Constant>(p.count("speed") ? p.at("speed") : 0.0, calls);
  });
  return r;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const sim::ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RegisteredExternal, ReadAndWrittenBack) {
  const sim::Scenario s = sim::parse_scenario(
      R"({"external_controller": {"kind": "constant", "params": {"speed": 0.001}}})");
  EXPECT_EQ(s.external_controller.kind, sim::ExternalControllerKind::kRegistered);
  EXPECT_EQ(s.external_controller.registered, "constant");
  EXPECT_EQ(s.external_controller.params.at("speed"), 0.001);
  const sim::Scenario back = sim::parse_scenario(sim::to_json(s));
  EXPECT_EQ(back.external_controller.registered, "constant");
  EXPECT_EQ(back.external_controller.params, s.external_controller.params);
}

TEST(RegisteredExternal, ReaderRefusesParamsOfABuiltInKind) {
  EXPECT_THAT(error_of([] {
                (void)sim::parse_scenario(
                    R"({"external_controller": {"kind": "layer_height", "params": {"x": 1}}})");
              }),
              HasSubstr("external_controller.params: only for a registered (plugin) kind"));
  EXPECT_THAT(error_of([] {
                (void)sim::parse_scenario(R"({"external_controller": {"kind": "registered"}})");
              }),
              HasSubstr("external_controller.kind: unknown value \"registered\""));
}

TEST(RegisteredExternal, UnknownKindOrBadParamsRefusedWhenTheLoopIsBuilt) {
  const auto calls = std::make_shared<long>(0);
  sim::Scenario s = sim::parse_scenario(R"({"external_controller": {"kind": "constnat"}})");
  sim::RunOptions o;
  o.external_controllers = registry(calls);
  EXPECT_THAT(error_of([&] { sim::ClosedLoop loop(s, o); }),
              HasSubstr("external_controller.kind: unknown external controller \"constnat\" "
                        "(registered: constant)"));
  s = sim::parse_scenario(
      R"({"external_controller": {"kind": "constant", "params": {"sped": 1}}})");
  EXPECT_THAT(error_of([&] { sim::ClosedLoop loop(s, o); }),
              HasSubstr("external_controller.params: external controller 'constant': unknown "
                        "parameter 'sped'"));
}

TEST(RegisteredExternal, RunsInTheLoop) {
  const auto calls = std::make_shared<long>(0);
  sim::Scenario s = sim::parse_scenario(
      R"({"external_controller": {"kind": "constant", "params": {"speed": 0.0}}})");
  s.simulation.duration = 1.0;
  s.simulation.settling_time = 0.5;
  sim::RunOptions o;
  o.external_controllers = registry(calls);
  o.keep_records = false;
  const sim::RunSummary r = sim::ClosedLoop(s, o).run();
  EXPECT_GE(*calls, r.periods - 2);  // once per control period (a few end modes aside)
  EXPECT_GT(*calls, 50);
  EXPECT_EQ(r.nonfinite_commands, 0);
}

}  // namespace
