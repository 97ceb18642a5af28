#pragma once
// Scenario sections read outside scenario_reader.cpp (which reads the rest and calls
// these in its order): the closed loop's own sections, scenario_reader_loop.cpp.
#include <nlohmann/json.hpp>

#include <vector>

#include "ppfc/sim/scenario.hpp"
#include "scenario_json.hpp"

namespace ppfc::sim::detail {

void read_external(Reader r, ExternalControllerConfig& c);
void read_controller(Reader r, ControllerConfig& c);
void read_faults(Reader& r, const nlohmann::json& v, std::vector<FaultWindow>& out);
void read_sensor(Reader r, SensorOptions& o);
void read_plant(Reader r, PlantConfig& c);

}  // namespace ppfc::sim::detail
