// libFuzzer target: the scenario reader (sim/src/scenario.cpp, docs/scenario.md) and the
// `ocp eval` problem reader on the same text. Bad input must throw
// ppfc::sim::ScenarioError; anything else escaping (nlohmann::json exceptions included),
// a crash or a sanitizer report is a finding. An accepted scenario must be written by
// to_json and read back; when its path is cheap to build (a raster of at most a few
// thousand points, or a CSV file), the world (chain, surfaces, path, start IK) is built
// too, which may refuse it with a std::runtime_error (the start IK, the path).
//
// Relative file names resolve against a folder that does not exist; names under /dev,
// /proc and /sys are skipped (reading /dev/zero never ends: not what is fuzzed here).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"

namespace {

bool names_a_device(std::string_view text) {
  return text.find("/dev") != std::string_view::npos ||
         text.find("/proc") != std::string_view::npos ||
         text.find("/sys") != std::string_view::npos;
}

// Number of raster points, roughly (lines x points per line), or a large number.
double raster_points(const ppfc::sim::Scenario& s) {
  const auto& r = s.path.raster;
  const double lines = std::ceil(r.area_length / r.line_spacing) + 1.0;
  const double per_line = std::ceil(r.area_width / r.point_spacing) + 1.0;
  const double n = lines * per_line;
  return std::isfinite(n) ? n : 1e300;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (names_a_device(text)) return 0;
  const std::filesystem::path base = "/nonexistent-ppfc-fuzz";
  try {
    const ppfc::sim::Scenario s = ppfc::sim::parse_scenario(text, "fuzz.json", base);
    const std::string written = ppfc::sim::to_json(s);
    const ppfc::sim::Scenario again = ppfc::sim::parse_scenario(written, "written.json", base);
    if (ppfc::sim::to_json(again) != written) std::abort();
    const bool cheap =
        (s.path.source == ppfc::sim::PathSource::kRaster && raster_points(s) <= 5000) ||
        s.path.source == ppfc::sim::PathSource::kCsv ||
        (s.path.source == ppfc::sim::PathSource::kFillet &&
         s.path.fillet.length / s.path.fillet.point_spacing <= 5000);
    if (cheap) {
      try {
        (void)ppfc::sim::build_world(s);
      } catch (const std::runtime_error&) {
        // start IK failure (ScenarioError), a path the generator refuses
      } catch (const std::invalid_argument&) {
      }
    }
  } catch (const ppfc::sim::ScenarioError&) {
    // the documented refusal
  }
  try {
    (void)ppfc::sim::parse_ocp_problem(text, "fuzz_problem.json", base);
  } catch (const ppfc::sim::ScenarioError&) {
  }
  return 0;
}
