// Fine alignment on simulated navigation-grade static data (issue 3, thesis 6.4).
#include <gtest/gtest.h>

#include "dgpos/core/units.hpp"
#include "dgpos/ins/alignment.hpp"
#include "dgpos/sim/flight.hpp"

namespace dgpos::sim {
namespace {

/// The static window of a scenario: its truth and the erroneous IMU data.
struct StaticData {
  FlightSimulation plan;
  Trajectory truth;
  ImuSeries imu;
  ins::AlignmentOptions opt;  ///< with the true site position
};
StaticData SimulateStatic(const Scenario& sc) {
  StaticData d;
  d.plan = PlanFlight(sc);
  const int64_t step = static_cast<int64_t>(std::llround(1e9 / sc.imu_rate_hz));
  const size_t n = static_cast<size_t>((d.plan.static_end - d.plan.static_start) / step);
  ImuSeries ideal;
  GenerateImu(d.plan.controls, sc, 0.0, step, n, &d.truth, &ideal);
  d.imu = ApplyImuErrors(ideal, sc.imu, sc.seed, d.plan.vibration);
  d.opt.lat = d.truth.records[0].lat_rad;
  d.opt.lon = d.truth.records[0].lon_rad;
  d.opt.h = d.truth.records[0].h_m;
  return d;
}

TEST(FineAlignment, NavigationGradeTwentyMinutesStatic) {
  const Scenario sc = DefaultScenario();  // navigation grade, 64 Hz, engines off, 20 min static
  const StaticData d = SimulateStatic(sc);
  const FlightSimulation& plan = d.plan;
  const Trajectory& truth = d.truth;
  const ImuSeries& imu = d.imu;
  ins::AlignmentOptions o = d.opt;
  o.gyro_bias_sd = 0.005 * kDegPerHour;  // the grade's specification
  o.accel_bias_sd = 30.0 * kMicroG;
  auto r = ins::Align(imu, plan.static_start, plan.static_end, o);
  ASSERT_TRUE(r.ok()) << r.error().Message();
  const ins::AlignmentReport& rep = r.value();
  ASSERT_TRUE(rep.heading_valid) << rep.message;
  ASSERT_TRUE(rep.fine_done);
  const Eigen::Matrix3d& C_true = truth.records.back().C_l_b;
  const RollPitchHeading t = RollPitchHeadingFromC_l_b(C_true), e = rep.fine.rph;
  const double droll = WrapPi(e.roll - t.roll), dpitch = WrapPi(e.pitch - t.pitch), dhead = WrapPi(e.heading - t.heading);
  std::printf("fine alignment errors: roll %.1f\" pitch %.1f\" heading %.2f' (sd %.1f\" %.1f\" %.2f')\n",
              droll / kArcsec, dpitch / kArcsec, dhead / kArcmin, rep.fine.sd.x() / kArcsec, rep.fine.sd.y() / kArcsec,
              rep.fine.sd.z() / kArcmin);
  // Thesis 6.4: 1'-3' in azimuth, 30"-60" in roll/pitch, "or better".
  EXPECT_LT(std::abs(dhead), 3.0 * kArcmin);
  EXPECT_LT(std::abs(droll), 60.0 * kArcsec);
  EXPECT_LT(std::abs(dpitch), 60.0 * kArcsec);
  // The reported 1-sigma is honest: errors within 3 sigma, and in the thesis' range.
  EXPECT_LT(std::abs(dhead), 3.0 * rep.fine.sd.z());
  EXPECT_LT(std::abs(droll), 3.0 * rep.fine.sd.x());
  EXPECT_LT(std::abs(dpitch), 3.0 * rep.fine.sd.y());
  EXPECT_LT(rep.fine.sd.z(), 3.0 * kArcmin);
}

TEST(FineAlignment, TacticalGradeIsRefused) {
  Scenario sc = DefaultScenario();
  sc.imu = *GradeModel("tactical");
  sc.imu_rate_hz = 100.0;
  const StaticData d = SimulateStatic(sc);
  ins::AlignmentOptions o = d.opt;
  o.gyro_bias_sd = 1.0 * kDegPerHour;
  auto r = ins::Align(d.imu, d.plan.static_start, d.plan.static_end, o);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.value().heading_valid);
  EXPECT_NE(r.value().message.find("too noisy"), std::string::npos);
}

}  // namespace
}  // namespace dgpos::sim
