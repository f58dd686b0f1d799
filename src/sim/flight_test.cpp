// Simulator tests: exact increments close through the mechanization (docs/simulator.md "Tests").
#include "dgpos/sim/flight.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"
#include "dgpos/ins/mechanization.hpp"

namespace dgpos::sim {
namespace {


// issue 3: simulate(ideal) -> mechanize closes on the default flight within a few mm and 0.01".
TEST(SimulateFlight, IdealDefaultFlightClosesThroughMechanization) {
  Scenario sc = DefaultScenario();
  sc.imu = *GradeModel("ideal");
  const FlightSimulation sim = SimulateFlight(sc);
  ASSERT_EQ(sim.truth.records.size(), sim.imu_ideal.size() + 1);
  const double minutes = SecondsBetween(sim.end, sim.static_start) / 60.0;
  EXPECT_GT(minutes, 45.0);
  EXPECT_LT(minutes, 62.0);
  ASSERT_EQ(sim.strips.size(), 8u);
  ins::Mechanizer m(ins::NavStateFromRecord(sim.truth.records[0]));
  double max_pos = 0.0, max_att = 0.0, max_vel = 0.0;
  double max_h = 0.0;
  for (size_t i = 0; i < sim.imu_ideal.size(); ++i) {
    ASSERT_EQ(m.Step(sim.imu_ideal.samples[i]), ins::StepStatus::kOk);
    const TrajectoryRecord& r = sim.truth.records[i + 1];
    const Eigen::Vector3d d = geodesy::EnuOffset({r.lat_rad, r.lon_rad, r.h_m}, {m.state().lat, m.state().lon, m.state().h});
    max_pos = std::max(max_pos, std::hypot(d.x(), d.y()));
    max_h = std::max(max_h, std::abs(d.z()));
    max_vel = std::max(max_vel, (m.state().v_eb_l - r.v_eb_l).norm());
    max_att = std::max(max_att, LogSO3(m.state().C_l_b * r.C_l_b.transpose()).norm());
    if (std::getenv("DGPOS_DEBUG") && i % 640 == 0)
      std::printf("%8.1f  dE %9.5f dN %9.5f dU %9.5f dv %9.6f %9.6f %9.6f  h %8.2f V %6.2f\n", SecondsBetween(r.t, sim.static_start), d.x(), d.y(), d.z(),
                  (m.state().v_eb_l - r.v_eb_l).x(), (m.state().v_eb_l - r.v_eb_l).y(), (m.state().v_eb_l - r.v_eb_l).z(), r.h_m, r.v_eb_l.norm());
  }
  RecordProperty("max_horizontal_m", std::to_string(max_pos));
  std::printf("closure: horiz %.4f m, vert %.4f m, vel %.5f m/s, att %.5f arcsec\n", max_pos, max_h, max_vel,
              max_att / kArcsec);
  EXPECT_LT(max_pos, 0.010);  // measured 6.5 mm after 57 min (third-order sculling, docs/ins.md)
  EXPECT_LT(max_h, 0.005);
  EXPECT_LT(max_att, 0.01 * kArcsec);
}

}  // namespace
}  // namespace dgpos::sim

namespace dgpos::sim {
namespace {

Scenario ShortFlight() {
  Scenario sc = DefaultScenario();
  sc.imu = *GradeModel("ideal");
  sc.plan.static_s = 30.0;
  sc.plan.figure_eights = 0;
  sc.plan.strip_order = {4};
  return sc;
}

// A delay of exactly k samples is the ideal series shifted by k samples (docs/simulator.md "Delay").
TEST(SimulateFlight, OutputDelayShiftsTheIncrements) {
  Scenario sc = ShortFlight();
  sc.imu.delay_s = 2.0 / sc.imu_rate_hz;
  const FlightSimulation sim = SimulateFlight(sc);
  ASSERT_EQ(sim.imu.size(), sim.imu_ideal.size());
  double worst = 0.0;
  for (size_t i = 2; i < sim.imu.size(); ++i) {
    worst = std::max(worst, (sim.imu.samples[i].dtheta_b - sim.imu_ideal.samples[i - 2].dtheta_b).norm());
    worst = std::max(worst, 1e-3 * (sim.imu.samples[i].dv_b - sim.imu_ideal.samples[i - 2].dv_b).norm());
    EXPECT_EQ(sim.imu.samples[i].t, sim.imu_ideal.samples[i].t);
  }
  EXPECT_LT(worst, 1e-12);
}

// Strips fly where planned: straight, level, at the planned height, heading and line offset.
TEST(SimulateFlight, StripsAreStraightLevelAndOnTheirLines) {
  const Scenario sc = DefaultScenario();
  Scenario ideal = sc;
  ideal.imu = *GradeModel("ideal");
  const FlightSimulation sim = SimulateFlight(ideal);
  const double h_strip = sc.plan.ground_h_m + sc.plan.strip_height_agl_m;
  for (const StripWindow& w : sim.strips) {
    auto a = InterpolateTrajectory(sim.truth, w.start), b = InterpolateTrajectory(sim.truth, w.end);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_NEAR(a.value().h_m, h_strip, 0.5);
    EXPECT_NEAR(b.value().h_m, h_strip, 0.5);
    EXPECT_NEAR(std::abs(RollPitchHeadingFromC_l_b(a.value().C_l_b).roll), 0.0, 1e-9);
    const Eigen::Vector3d d = geodesy::EnuOffset({sc.plan.site_lat, sc.plan.site_lon, h_strip},
                                                 {a.value().lat_rad, a.value().lon_rad, h_strip});
    const double cross = d.x() * std::cos(sc.plan.strip_heading) - d.y() * std::sin(sc.plan.strip_heading);
    const double planned = (w.line - 2.0) * sc.plan.strip_spacing_m;
    EXPECT_NEAR(cross, planned, 10.0) << "line " << w.line;
    const double len = SecondsBetween(w.end, w.start) * sc.plan.strip_speed_mps;
    EXPECT_NEAR(len, sc.plan.line_lengths_m[static_cast<size_t>(w.line)], 1.0);
  }
}

}  // namespace
}  // namespace dgpos::sim
