#pragma once
// Private to sim/: the checks a scenario passes when it is read, beyond the per-key rules
// of the reader: consistency between sections, the surfaces, raster area and CSV path
// built once, and the chain (joint counts and limits of the start configuration).
#include <string>

#include "scenario_json.hpp"

namespace ppfc::sim::detail {

/// A written-for-information transform ("transform" keys) must match `expected`.
void check_transform_json(const Reader& r, const std::string& path, const json& given,
                          const Eigen::Isometry3d& expected);
/// A "csv" path is read while the file is parsed, so that a missing or invalid path
/// file is reported against path.csv_file (the path error names the CSV file and line).
void check_csv_path(const Reader& r, const PathConfig& path);
/// Cross-section checks that need the chain; fills the default start, seed and nominal
/// postures (the home posture, or the middle of the limits for another robot).
void check_with_chain(const std::string& source, Scenario& s);
/// Every cross-section check of a scenario file read into `s` from `root`; the optional
/// calibration.transform (`calibration_transform`, if given) is checked too.
void check_scenario(const Reader& r, const json& root, const std::string& source, Scenario& s,
                    const json* calibration_transform);

}  // namespace ppfc::sim::detail
