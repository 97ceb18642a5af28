// The layer-height distance sensor: geometry, noise, rate, range, faults, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "ppfc/sim/sensor.hpp"

namespace {

using Eigen::Vector3d;
using ppfc::sim::DistanceSensor;
using ppfc::sim::ReadingStatus;
using ppfc::sim::SensorOptions;

const ppfc::sim::Plane kFloor(Vector3d::Zero(), Vector3d::UnitZ());
const Vector3d kDown(0, 0, -1);

SensorOptions noiseless() {
  SensorOptions o;
  o.noise_std = 0.0;
  return o;
}

TEST(Sensor, MeasuresAlongTheToolAxis) {
  DistanceSensor s(kFloor, noiseless());
  auto r = s.measure(0.0, Vector3d(0.1, 0.2, 0.0008), kDown);
  EXPECT_TRUE(r.valid);
  EXPECT_FALSE(r.stale);
  EXPECT_EQ(r.status, ReadingStatus::kOk);
  EXPECT_DOUBLE_EQ(r.value, 0.0008);
  // Tilted by 30 degrees: the distance along the axis, not the height.
  const Vector3d tilted(std::sin(M_PI / 6), 0, -std::cos(M_PI / 6));
  r = s.measure(0.01, Vector3d(0, 0, 0.001), tilted);
  EXPECT_NEAR(r.value, 0.001 / std::cos(M_PI / 6), 1e-15);
  EXPECT_NEAR(r.hit_point.z(), 0.0, 1e-15);
}

TEST(Sensor, OnTheCalibratedCylinderSeesTheError) {
  auto nominal =
      std::make_shared<ppfc::sim::Cylinder>(0.04, Vector3d(0.45, 0, 0.36), Vector3d(0, 1, 0));
  const ppfc::sim::TransformedSurface truth(
      nominal, ppfc::sim::calibration_error(2.0, 1.0, Vector3d(0, 0, -1), Vector3d(1, 0, 0),
                                            Vector3d(0.45, 0, 0.40)));
  DistanceSensor s(truth, noiseless());
  const auto r = s.measure(0.0, Vector3d(0.45, 0, 0.4008), kDown);
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.value, 0.0028, 1e-12);  // 0.8 mm + the 2 mm the skin lies lower
}

TEST(Sensor, GaussianNoiseIsSeededAndDeterministic) {
  SensorOptions o;
  o.noise_std = 1e-5;
  o.seed = 123;
  DistanceSensor a(kFloor, o), b(kFloor, o);
  o.seed = 124;
  DistanceSensor c(kFloor, o);
  double sum = 0, sum2 = 0;
  const int n = 4000;
  bool differs = false;
  for (int i = 0; i < n; ++i) {
    const auto ra = a.measure(i * 0.01, Vector3d(0, 0, 0.001), kDown);
    const auto rb = b.measure(i * 0.01, Vector3d(0, 0, 0.001), kDown);
    const auto rc = c.measure(i * 0.01, Vector3d(0, 0, 0.001), kDown);
    ASSERT_EQ(ra.value, rb.value);
    differs = differs || ra.value != rc.value;
    EXPECT_DOUBLE_EQ(ra.true_distance, 0.001);
    sum += ra.value - 0.001;
    sum2 += (ra.value - 0.001) * (ra.value - 0.001);
  }
  EXPECT_TRUE(differs);
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 5 * 1e-5 / std::sqrt(n));
  EXPECT_NEAR(sd, 1e-5, 0.1e-5);
  a.reset();
  DistanceSensor fresh(kFloor, [] {
    SensorOptions x;
    x.seed = 123;
    return x;
  }());
  EXPECT_EQ(a.measure(0, Vector3d(0, 0, 0.001), kDown).value,
            fresh.measure(0, Vector3d(0, 0, 0.001), kDown).value);
}

TEST(Sensor, DecimationAndRateGiveStaleReadings) {
  SensorOptions o = noiseless();
  o.decimation = 3;
  DistanceSensor s(kFloor, o);
  for (int i = 0; i < 9; ++i) {
    const auto r = s.measure(i * 0.01, Vector3d(0, 0, 0.001 + 0.0001 * i), kDown);
    const int fresh = i - i % 3;
    EXPECT_EQ(r.stale, i % 3 != 0) << i;
    EXPECT_TRUE(r.valid);
    EXPECT_NEAR(r.value, 0.001 + 0.0001 * fresh, 1e-15) << i;
    EXPECT_DOUBLE_EQ(r.time, fresh * 0.01);
  }
  EXPECT_EQ(s.samples(), 3);
  o = noiseless();
  o.rate_hz = 50.0;  // every other 100 Hz call
  DistanceSensor t(kFloor, o);
  int fresh = 0;
  for (int i = 0; i < 10; ++i) {
    if (!t.measure(i * 0.01, Vector3d(0, 0, 0.001), kDown).stale) ++fresh;
  }
  EXPECT_EQ(fresh, 5);
  o.rate_hz = 100.0;  // equal to the call rate: every call
  DistanceSensor u(kFloor, o);
  for (int i = 0; i < 10; ++i)
    EXPECT_FALSE(u.measure(i * 0.01, Vector3d(0, 0, 0.001), kDown).stale);
}

TEST(Sensor, RangeLimitsAndNoHit) {
  SensorOptions o = noiseless();
  o.max_range = 0.01;
  o.min_range = -0.002;
  DistanceSensor s(kFloor, o);
  auto r = s.measure(0, Vector3d(0, 0, 0.001), Vector3d(0, 0, 1));  // pointing away
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.status, ReadingStatus::kNoHit);
  EXPECT_TRUE(std::isnan(r.value));
  r = s.measure(0, Vector3d(0, 0, 0.02), kDown);  // beyond range
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.status, ReadingStatus::kOutOfRange);
  r = s.measure(0, Vector3d(0, 0, -0.001), kDown);  // 1 mm inside: penetration
  EXPECT_TRUE(r.valid);
  EXPECT_NEAR(r.value, -0.001, 1e-15);
  r = s.measure(0, Vector3d(0, 0, -0.005), kDown);  // too deep
  EXPECT_EQ(r.status, ReadingStatus::kOutOfRange);
  o.report_penetration = false;
  DistanceSensor t(kFloor, o);
  EXPECT_EQ(t.measure(0, Vector3d(0, 0, -0.001), kDown).status, ReadingStatus::kInside);
  // Before any sample, a stale reading is invalid.
  o = noiseless();
  o.decimation = 2;
  DistanceSensor w(kFloor, o);
  EXPECT_TRUE(w.last().status == ReadingStatus::kNone && !w.last().valid);
}

TEST(Sensor, FaultInjection) {
  SensorOptions o;
  o.seed = 9;
  o.dropout_windows = {{0.1, 0.2}};
  SensorOptions plain;
  plain.seed = 9;
  DistanceSensor s(kFloor, o), ref(kFloor, plain);
  for (int i = 0; i < 40; ++i) {
    const double t = i * 0.01;
    const auto r = s.measure(t, Vector3d(0, 0, 0.001), kDown);
    const auto q = ref.measure(t, Vector3d(0, 0, 0.001), kDown);
    if (t >= 0.1 - 1e-12 && t <= 0.2 + 1e-12) {
      EXPECT_FALSE(r.valid) << t;
      EXPECT_EQ(r.status, ReadingStatus::kDropout);
    } else if (t > 0.1 && t < 0.2) {
    } else {
      // The noise sequence is not shifted by the dropouts.
      EXPECT_EQ(r.value, q.value) << t;
    }
  }
  o = noiseless();
  o.dropout_probability = 1.0;
  DistanceSensor d(kFloor, o);
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(d.measure(i, Vector3d(0, 0, 0.001), kDown).valid);
  o = noiseless();
  o.dropout_probability = 0.3;
  DistanceSensor d3(kFloor, o);
  int drops = 0;
  for (int i = 0; i < 2000; ++i) drops += !d3.measure(i, Vector3d(0, 0, 0.001), kDown).valid;
  EXPECT_NEAR(drops / 2000.0, 0.3, 0.05);
  o = noiseless();
  o.outlier_probability = 1.0;
  o.outlier_magnitude = 0.002;
  DistanceSensor out(kFloor, o);
  int up = 0;
  for (int i = 0; i < 200; ++i) {
    const auto r = out.measure(i, Vector3d(0, 0, 0.001), kDown);
    EXPECT_TRUE(r.outlier && r.valid);
    EXPECT_NEAR(std::abs(r.value - 0.001), 0.002, 1e-15);
    up += r.value > 0.001;
  }
  EXPECT_GT(up, 50);
  EXPECT_LT(up, 150);
}

TEST(Sensor, InvalidOptions) {
  SensorOptions o;
  o.noise_std = -1;
  EXPECT_THROW(DistanceSensor(kFloor, o), std::invalid_argument);
  o = SensorOptions{};
  o.min_range = 0.1;
  EXPECT_THROW(DistanceSensor(kFloor, o), std::invalid_argument);
  o = SensorOptions{};
  o.decimation = 0;
  EXPECT_THROW(DistanceSensor(kFloor, o), std::invalid_argument);
  o = SensorOptions{};
  o.dropout_windows = {{1.0, 0.5}};
  EXPECT_THROW(DistanceSensor(kFloor, o), std::invalid_argument);
  o = SensorOptions{};
  o.outlier_probability = 1.5;
  EXPECT_THROW(DistanceSensor(kFloor, o), std::invalid_argument);
}

}  // namespace
