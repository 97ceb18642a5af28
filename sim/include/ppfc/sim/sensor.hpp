#pragma once
// The layer-height distance sensor (docs/method.md sections 6-8; docs/scenario.md
// "sensor"): a laser distance sensor coaxial with the tool. A sample casts a ray from
// the tool point along the tool axis n onto the TRUE surface; the measured layer height
// h_m is the hit distance plus Gaussian noise. The sensor samples at its own rate; in
// between it returns its last reading marked stale. Faults can be injected: dropouts
// (random or in time windows: invalid readings) and outliers (random, +-magnitude).
//
// Determinism: one std::mt19937_64 seeded from SensorOptions::seed; every sample draws
// the same number of variates (noise, dropout, outlier, outlier sign) whatever happens,
// so a fault setting never shifts the noise sequence of later samples.
#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "ppfc/sim/surface.hpp"

namespace ppfc::sim {

struct SensorOptions {
  double noise_std = 1e-5;  // [m] standard deviation of the Gaussian noise (0.01 mm)
  // Sampling: a new sample when at least 1/rate_hz seconds passed since the last one
  // (rate_hz <= 0: no time limit) AND this is every `decimation`-th call (1: every call).
  double rate_hz = 0.0;
  int decimation = 1;
  double min_range = -0.005;  // [m] readings below are invalid (kOutOfRange)
  double max_range = 0.05;    // [m] readings beyond are invalid; no hit: kNoHit
  // Tool point inside the true surface: if true, the sensor reports the (negative)
  // penetration depth, measured by casting the ray backwards along -n; if false the
  // reading is invalid (kInside).
  bool report_penetration = true;
  std::uint64_t seed = 1;
  double dropout_probability = 0.0;                        // per sample, in [0, 1]
  std::vector<std::pair<double, double>> dropout_windows;  // [t0, t1] in seconds
  double outlier_probability = 0.0;                        // per sample, in [0, 1]
  double outlier_magnitude = 0.002;                        // [m] added with a random sign

  /// Throws std::invalid_argument naming the first bad value.
  void validate() const;
};

/// A physics plant's own ray cast onto its true-surface geometry (the MuJoCo plant's
/// mj_ray, ppfc/sim/mujoco_plant.hpp): the signed distance t along the unit axis n from
/// p to the surface (t < 0: p is inside, the entry point lies |t| behind along -n) and
/// the hit point p + t n; false: no hit. Replaces ppfc's own cast on the true surface.
class RayCaster {
 public:
  virtual ~RayCaster() = default;
  [[nodiscard]] virtual bool cast(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double& t,
                                  Eigen::Vector3d& hit) const = 0;
};

enum class ReadingStatus { kOk, kNoHit, kOutOfRange, kInside, kDropout, kNone };
const char* to_string(ReadingStatus status);

struct SensorReading {
  bool valid = false;  // value is usable
  bool stale = false;  // the last sample returned again (no new sample this call)
  double value = 0.0;  // [m] measured distance along n (h_m); NaN when invalid
  double time = 0.0;   // [s] time of the sample
  ReadingStatus status = ReadingStatus::kNone;
  bool outlier = false;                                // an outlier was injected
  double true_distance = 0.0;                          // [m] noise-free, NaN if no hit
  Eigen::Vector3d hit_point{Eigen::Vector3d::Zero()};  // on the true surface
};

class DistanceSensor {
 public:
  /// `true_surface` must outlive the sensor. Throws std::invalid_argument for bad options.
  DistanceSensor(const Surface& true_surface, const SensorOptions& options = {});

  /// Called by the loop (typically once per control period) with the tool point and
  /// the (unit) tool axis at time `time`. Takes a sample if the rate allows, otherwise
  /// returns the last reading with stale = true (invalid kNone before the first one).
  SensorReading measure(double time, const Eigen::Vector3d& tool_point,
                        const Eigen::Vector3d& tool_axis);
  /// A noise- and fault-free measurement (for logging / ground truth).
  [[nodiscard]] SensorReading ideal(double time, const Eigen::Vector3d& tool_point,
                                    const Eigen::Vector3d& tool_axis) const;

  /// Casts the rays with `caster` (a physics plant's; it must outlive the sensor)
  /// instead of on the true surface; null: the true surface again.
  void set_ray_caster(const RayCaster* caster) { caster_ = caster; }

  [[nodiscard]] const SensorReading& last() const { return last_; }
  [[nodiscard]] long samples() const { return samples_; }
  [[nodiscard]] long calls() const { return calls_; }
  [[nodiscard]] const SensorOptions& options() const { return options_; }
  /// Restarts the random sequence and the rate bookkeeping.
  void reset();

 private:
  const Surface* surface_;
  const RayCaster* caster_ = nullptr;
  SensorOptions options_;
  std::mt19937_64 rng_;
  SensorReading last_;
  bool has_sample_ = false;
  double last_sample_time_ = 0.0;
  long calls_ = 0;
  long samples_ = 0;
};

}  // namespace ppfc::sim
