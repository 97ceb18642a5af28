#include "ppfc/sim/sensor.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ppfc::sim {

const char* to_string(ReadingStatus status) {
  switch (status) {
    case ReadingStatus::kOk:
      return "ok";
    case ReadingStatus::kNoHit:
      return "no_hit";
    case ReadingStatus::kOutOfRange:
      return "out_of_range";
    case ReadingStatus::kInside:
      return "inside";
    case ReadingStatus::kDropout:
      return "dropout";
    case ReadingStatus::kNone:
      return "none";
  }
  return "?";
}

void SensorOptions::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (!std::isfinite(noise_std) || noise_std < 0.0) fail("noise_std must be finite and >= 0");
  if (!std::isfinite(rate_hz) || rate_hz < 0.0) fail("rate_hz must be finite and >= 0");
  if (decimation < 1) fail("decimation must be >= 1");
  if (!std::isfinite(min_range) || !std::isfinite(max_range)) fail("range limits must be finite");
  if (!(min_range < max_range)) fail("min_range must be < max_range");
  if (!(dropout_probability >= 0.0 && dropout_probability <= 1.0)) {
    fail("dropout_probability must be in [0, 1]");
  }
  if (!(outlier_probability >= 0.0 && outlier_probability <= 1.0)) {
    fail("outlier_probability must be in [0, 1]");
  }
  if (!std::isfinite(outlier_magnitude) || outlier_magnitude < 0.0) {
    fail("outlier_magnitude must be finite and >= 0");
  }
  for (std::size_t i = 0; i < dropout_windows.size(); ++i) {
    const auto& w = dropout_windows[i];
    if (!std::isfinite(w.first) || !std::isfinite(w.second) || w.second < w.first) {
      fail("dropout_windows[" + std::to_string(i) + "] must be finite with t0 <= t1");
    }
  }
}

DistanceSensor::DistanceSensor(const Surface& true_surface, const SensorOptions& options)
    : surface_(&true_surface), options_(options), rng_(options.seed) {
  options_.validate();
  last_.value = std::numeric_limits<double>::quiet_NaN();
}

void DistanceSensor::reset() {
  rng_.seed(options_.seed);
  last_ = SensorReading{};
  last_.value = std::numeric_limits<double>::quiet_NaN();
  has_sample_ = false;
  last_sample_time_ = 0.0;
  calls_ = 0;
  samples_ = 0;
}

SensorReading DistanceSensor::ideal(double time, const Eigen::Vector3d& tool_point,
                                    const Eigen::Vector3d& tool_axis) const {
  SensorReading r;
  r.time = time;
  r.value = std::numeric_limits<double>::quiet_NaN();
  r.true_distance = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d n = tool_axis.normalized();
  double t = 0.0;
  Eigen::Vector3d hit;
  Eigen::Vector3d normal;
  if (caster_ != nullptr) {
    if (!caster_->cast(tool_point, n, t, hit)) {
      r.status = ReadingStatus::kNoHit;
      return r;
    }
    if (t < 0.0 && !options_.report_penetration) {
      r.status = ReadingStatus::kInside;
      return r;
    }
  } else if (surface_->signed_distance(tool_point) < 0.0) {
    // Inside the true surface: the entry point lies behind, along -n.
    if (!options_.report_penetration) {
      r.status = ReadingStatus::kInside;
      return r;
    }
    if (!surface_->intersect_ray(tool_point, -n, t, hit, normal)) {
      r.status = ReadingStatus::kNoHit;
      return r;
    }
    t = -t;
  } else if (!surface_->intersect_ray(tool_point, n, t, hit, normal)) {
    r.status = ReadingStatus::kNoHit;
    return r;
  }
  r.true_distance = t;
  r.hit_point = hit;
  r.value = t;
  if (t < options_.min_range || t > options_.max_range) {
    r.status = ReadingStatus::kOutOfRange;
    r.value = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  r.status = ReadingStatus::kOk;
  r.valid = true;
  return r;
}

SensorReading DistanceSensor::measure(double time, const Eigen::Vector3d& tool_point,
                                      const Eigen::Vector3d& tool_axis) {
  const long call = calls_++;
  bool sample = (call % options_.decimation) == 0;
  if (sample && has_sample_ && options_.rate_hz > 0.0) {
    // Small tolerance so that a rate equal to the call frequency samples every call.
    sample = time - last_sample_time_ >= 1.0 / options_.rate_hz - 1e-9;
  }
  if (!sample) {
    SensorReading r = last_;
    r.stale = true;
    return r;
  }
  // The same four variates for every sample (see the header).
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double noise = gauss(rng_);
  const double u_dropout = uniform(rng_);
  const double u_outlier = uniform(rng_);
  const double u_sign = uniform(rng_);

  SensorReading r = ideal(time, tool_point, tool_axis);
  ++samples_;
  has_sample_ = true;
  last_sample_time_ = time;
  bool dropout = u_dropout < options_.dropout_probability;
  for (const auto& w : options_.dropout_windows)
    dropout = dropout || (time >= w.first && time <= w.second);
  if (dropout) {
    r.valid = false;
    r.status = ReadingStatus::kDropout;
    r.value = std::numeric_limits<double>::quiet_NaN();
  } else if (r.valid) {
    r.value = r.true_distance + options_.noise_std * noise;
    if (u_outlier < options_.outlier_probability) {
      r.outlier = true;
      r.value += (u_sign < 0.5 ? -1.0 : 1.0) * options_.outlier_magnitude;
    }
  }
  last_ = r;
  return r;
}

}  // namespace ppfc::sim
