// control::ExternalControllerRegistry (ppfc/control/external_registry.hpp): named
// external controllers a scenario selects by kind, as plugins register them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <stdexcept>

#include "ppfc/control/external_registry.hpp"

namespace ppfc::control {
namespace {

using ::testing::HasSubstr;

// v_n = gain * reading: enough to see that the factory's parameters arrive.
class Proportional final : public ExternalController {
 public:
  explicit Proportional(double gain) : gain_(gain) {}
  std::string name() const override { return "proportional"; }
  double normal_velocity(const ExternalInput& in) override { return gain_ * in.reading; }

 private:
  double gain_;
};

ExternalControllerRegistry registry_with_proportional() {
  ExternalControllerRegistry r;
  r.add(
      "proportional",
      [](const ExternalParameters& p) -> std::unique_ptr<ExternalController> {
        ExternalControllerRegistry::check_parameters("proportional", p, {"gain"});
        return std::make_unique<Proportional>(p.count("gain") ? p.at("gain") : 1.0);
      },
      "gain * reading");
  return r;
}

TEST(ExternalRegistry, CreatesByKindWithItsParameters) {
  const ExternalControllerRegistry r = registry_with_proportional();
  EXPECT_TRUE(r.contains("proportional"));
  EXPECT_EQ(r.names(), std::vector<std::string>{"proportional"});
  EXPECT_EQ(r.description("proportional"), "gain * reading");
  ExternalInput in;
  in.reading = 0.5;
  EXPECT_EQ(r.create("proportional", {{"gain", 3.0}})->normal_velocity(in), 1.5);
  EXPECT_EQ(r.create("proportional")->normal_velocity(in), 0.5);
}

TEST(ExternalRegistry, RefusesWhatAScenarioCouldNotSelect) {
  ExternalControllerRegistry r = registry_with_proportional();
  const auto factory = [](const ExternalParameters&) -> std::unique_ptr<ExternalController> {
    return std::make_unique<NoExternalController>();
  };
  for (const std::string taken : {"proportional", "layer_height", "contact_force", "none", ""}) {
    EXPECT_THROW(r.add(taken, factory), std::invalid_argument) << taken;
  }
  EXPECT_THROW(r.add("null_factory", ExternalControllerFactory{}), std::invalid_argument);
  try {
    (void)r.create("proportionl");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown external controller \"proportionl\""));
    EXPECT_THAT(e.what(), HasSubstr("registered: proportional"));
  }
  try {
    (void)r.create("proportional", {{"gian", 1.0}});
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown parameter 'gian' (known: gain)"));
  }
  EXPECT_THROW((void)r.create("proportional", {{"gain", std::numeric_limits<double>::quiet_NaN()}}),
               std::invalid_argument);
  r.add("returns_null",
        [](const ExternalParameters&) -> std::unique_ptr<ExternalController> { return nullptr; });
  EXPECT_THROW((void)r.create("returns_null"), std::invalid_argument);
}

}  // namespace
}  // namespace ppfc::control
