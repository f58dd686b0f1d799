// Tightly coupled INS/GNSS filter (docs/fusion.md "Tight coupling"): the DD model's Jacobian
// against central differences, and on a simulated mission (sim module: the thesis flight cut
// to a 2-min static start and the first 6 min of flight, GNSS L1/L2 on the real 2010-07-01
// broadcast orbits, a few-km baseline): errors against the truth, NEES, 3 satellites for 60 s
// against loose coupling, ambiguity fixing after a total loss of lock against GPS-only RTK,
// and an INS-detected slip the receiver tests cannot see.
#include "dgpos/fusion/tight_coupling.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"
#include "dgpos/io/rinex.hpp"
#include "dgpos/sim/flight.hpp"
#include "dgpos/sim/gnss_sim.hpp"
#include "dgpos/sim/scenario.hpp"

namespace dgpos::fusion {
namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;

const std::string kNav = std::string(DGPOS_SHARED_DIR) + "/data/brdc-2010-182/brdc1820.10n";

struct Mission {
  bool ok = false;
  std::string why;
  Trajectory truth;  // IMU centre
  ImuSeries imu;     // navigation-grade errors the filter models
  ImuSeries imu_ideal;
  gnss::NavData nav;
  gnss::ObsData rover, base;
  Vector3d r_base_e = Vector3d::Zero();
  Vector3d l_ba_b{0.0, 0.5, 1.6};
  GpsTime takeoff;
};

Options NavOptions(const Mission& m) {
  Options o;
  o.imu.gyro_arw = 0.002 * kDegPerSqrtHour;
  o.imu.accel_vrw = 0.03 * kMpsPerSqrtHour;
  o.imu.gyro_bias_sd = 0.005 * kDegPerHour;
  o.imu.accel_bias_sd = 25 * kMicroG;
  o.initial.heading_rad = 1.0 * kDeg;
  o.initial.roll_pitch_rad = 0.1 * kDeg;
  o.l_ba_b = m.l_ba_b;
  return o;
}

/// The DD model's sigmas matched to the simulator's (code 0.6 m, phase 3 mm at zenith).
TightOptions TcOptions() {
  TightOptions t;
  t.rtk.dd.code_sigma_m = 0.6;
  return t;
}

const Mission& Sim() {
  static Mission s = [] {
    Mission m;
    sim::Scenario sc = sim::DefaultScenario();
    sc.plan.static_s = 120.0;
    sc.plan.strip_order.resize(1);
    sc.imu = *sim::GradeModel("ideal");
    const sim::FlightSimulation f = sim::SimulateFlight(sc);
    m.takeoff = f.takeoff;
    const GpsTime end = f.takeoff + SecondsToNs(360.0);
    for (const TrajectoryRecord& r : f.truth.records)
      if (r.t <= end) m.truth.records.push_back(r);
    // Constant biases drawn from the filter's prior, white noise at its ARW / VRW.
    Options o = NavOptions(m);
    std::mt19937_64 rng(11);
    std::normal_distribution<double> n01(0.0, 1.0);
    auto rv = [&] { return Vector3d(n01(rng), n01(rng), n01(rng)); };
    const Vector3d bg = rv() * o.imu.gyro_bias_sd, ba = rv() * o.imu.accel_bias_sd;
    m.imu.nominal_rate_hz = f.imu_ideal.nominal_rate_hz;
    m.imu_ideal.nominal_rate_hz = f.imu_ideal.nominal_rate_hz;
    for (const ImuSample& x : f.imu_ideal.samples)
      if (x.t <= end) m.imu_ideal.samples.push_back(x);
    for (size_t k = 1; k < f.imu_ideal.samples.size() && f.imu_ideal.samples[k].t <= end; ++k) {
      ImuSample x = f.imu_ideal.samples[k];
      const double dt = SecondsBetween(x.t, f.imu_ideal.samples[k - 1].t);
      x.dtheta_b += bg * dt + rv() * (o.imu.gyro_arw * std::sqrt(dt));
      x.dv_b += ba * dt + rv() * (o.imu.accel_vrw * std::sqrt(dt));
      m.imu.samples.push_back(x);
    }
    auto nav = io::ReadRinexNav(kNav);
    if (!nav) {
      m.why = nav.error().Message();
      return m;
    }
    m.nav = nav.value();
    // The base on the ground below the aircraft's position 3 min after take-off (baselines up
    // to ~7 km). Only errors the filter models: white code/phase noise with the DD model's
    // elevation dependence (no multipath, no residual atmosphere: docs/gnss.md §10 shows the
    // default 1 ppm ionosphere preventing fixes beyond a few km without ionosphere states).
    sim::GnssSimOptions g;
    g.l_ba_b_frd = C_rfu_frd().transpose() * m.l_ba_b;
    g.iono_ppm = 0.0;
    g.tropo_ppm = 0.0;
    g.multipath_code_m = 0.0;
    g.multipath_phase_m = 0.0;
    const TrajectoryRecord& p0 = m.truth.records.front();
    const TrajectoryRecord p1 = InterpolateTrajectory(m.truth, f.takeoff + SecondsToNs(180.0)).value();
    const geodesy::Geodetic base{p1.lat_rad, p1.lon_rad, p0.h_m + 2.0};
    auto obs = sim::SimulateGnssObservations(m.truth, m.nav, base, g, 1011);
    if (!obs) {
      m.why = obs.error().Message();
      return m;
    }
    m.rover = obs.value().rover;
    m.base = obs.value().base;
    m.r_base_e = obs.value().r_base_e;
    m.ok = true;
    return m;
  }();
  return s;
}

#define REQUIRE_SIM()                                \
  const Mission& M = Sim();                          \
  if (!M.ok) GTEST_SKIP() << "no simulated mission: " << M.why

/// E N U position error of a record against the truth.
Vector3d PosError(const Mission& m, const TrajectoryRecord& r) {
  const TrajectoryRecord t = InterpolateTrajectory(m.truth, r.t).value();
  return geodesy::EnuOffset({t.lat_rad, t.lon_rad, t.h_m}, {r.lat_rad, r.lon_rad, r.h_m});
}

FilterState StateFromRecord(const TrajectoryRecord& r) {
  FilterState x;
  static_cast<ins::NavState&>(x) = ins::NavStateFromRecord(r);
  return x;
}

// H_ins of the DD model against central differences of the computed DD (= -residual) for
// every INS error column (position, velocity, attitude, biases, lever arm, time offset).
TEST(TightCoupling, DdJacobianMatchesCentralDifferences) {
  REQUIRE_SIM();
  StateOptions so;
  so.lever_arm = true;
  so.time_offset = true;
  const StateLayout L = StateLayout::From(so);
  // An airborne epoch with both receivers.
  size_t ie = 0;
  while (ie + 1 < M.rover.epochs.size() && M.rover.epochs[ie].t < M.takeoff + SecondsToNs(200.0)) ++ie;
  const gnss::ObsEpoch& re = M.rover.epochs[ie];
  const gnss::ObsEpoch* be = nullptr;
  for (const auto& e : M.base.epochs)
    if (e.t == re.t) be = &e;
  ASSERT_NE(be, nullptr);
  const gnss::DdEpoch dd = gnss::DdEpoch::Build(re, *be, M.nav, M.r_base_e, gnss::DdOptions{});
  ASSERT_GE(dd.sats().size(), 5u);
  FilterState truth = StateFromRecord(InterpolateTrajectory(M.truth, re.t).value());
  truth.l_ba_b = M.l_ba_b;
  truth.time_offset_s = 0.01;
  const double dtx = 0.004;
  const TcLinearization lin = LinearizeDd(L, truth, dd, dtx);
  const int m = static_cast<int>(lin.dd.rows.size());
  ASSERT_GT(m, 8);
  ASSERT_EQ(lin.H_ins.cols(), L.n);
  double worst_chain = 0.0, worst_full = 0.0;
  for (int c = 0; c < L.n; ++c) {
    const double h = (c >= StateLayout::kAtt && c < StateLayout::kAtt + 3) ? 1e-3 : (c == L.toff ? 1e-4 : 1e-2);
    VectorXd dx = VectorXd::Zero(L.n);
    dx(c) = h;
    const TcLinearization lp = LinearizeDd(L, InjectError(L, truth, dx), dd, dtx);
    const TcLinearization lm = LinearizeDd(L, InjectError(L, truth, -dx), dd, dtx);
    // (a) The fusion part exactly: H_ins = H_r_e d(r_antenna_e)/d(dx), the antenna position by
    // central differences.
    const Vector3d dr = (lp.r_antenna_e - lm.r_antenna_e) / (2.0 * h);
    const VectorXd chain = lin.dd.H_r_e * dr;
    // (b) The whole DD model: computed DD = -residual. It includes the troposphere height
    // gradient that H_r_e leaves out (dd_model.hpp: < 5e-4 m/m per satellite; measured here up
    // to 4.3e-3 m/m in a DD row, in the vertical columns only).
    const VectorXd full = -(lp.dd.residual_m - lm.dd.residual_m) / (2.0 * h);
    for (int k = 0; k < m; ++k) {
      EXPECT_NEAR(lin.H_ins(k, c), chain(k), 1e-5 * std::max(1.0, std::abs(chain(k)))) << "row " << k << " col " << c;
      EXPECT_NEAR(lin.H_ins(k, c), full(k), 1e-2 * std::max(1.0, std::abs(full(k)))) << "row " << k << " col " << c;
      worst_chain = std::max(worst_chain, std::abs(lin.H_ins(k, c) - chain(k)));
      worst_full = std::max(worst_full, std::abs(lin.H_ins(k, c) - full(k)));
    }
  }
  // The columns that must be non-zero are.
  EXPECT_GT(lin.H_ins.col(StateLayout::kPos).norm(), 0.1);
  EXPECT_GT(lin.H_ins.col(StateLayout::kAtt + 2).norm(), 0.1);
  EXPECT_GT(lin.H_ins.col(L.lever).norm(), 0.1);
  EXPECT_GT(lin.H_ins.col(L.toff).norm(), 1.0);
  RecordProperty("worst_abs_difference_chain", std::to_string(worst_chain));
  RecordProperty("worst_abs_difference_full_model", std::to_string(worst_full));
  std::printf("DD Jacobian: worst |H - numeric| %.2e (antenna chain), %.2e (full DD model)\n", worst_chain, worst_full);
}

struct Stats {
  double h_rms = 0, u_rms = 0, max_3d = 0, nees = 0;
  int n = 0;
};
Stats ErrorsBetween(const Mission& m, const Trajectory& t, GpsTime from, GpsTime to) {
  Stats s;
  for (size_t i = 0; i < t.records.size(); i += 16) {
    const TrajectoryRecord& r = t.records[i];
    if (r.t < from || r.t > to) continue;
    const Vector3d e = PosError(m, r);
    s.h_rms += e.head<2>().squaredNorm();
    s.u_rms += e.z() * e.z();
    s.max_3d = std::max(s.max_3d, e.norm());
    for (int k = 0; k < 3; ++k) s.nees += e(k) * e(k) / ((*r.sd)(k) * (*r.sd)(k));
    ++s.n;
  }
  if (s.n) {
    s.h_rms = std::sqrt(s.h_rms / s.n);
    s.u_rms = std::sqrt(s.u_rms / s.n);
    s.nees /= 3.0 * s.n;
  }
  return s;
}

TEST(TightCoupling, SimulatedFlightFixedCentimetreAndConsistent) {
  REQUIRE_SIM();
  const Options o = NavOptions(M);
  auto res = IntegrateTightlyCoupled(M.imu, M.rover, M.base, M.nav, M.r_base_e, o, TcOptions());
  ASSERT_TRUE(res.ok()) << res.error().Message();
  const auto& r = res.value();
  ASSERT_FALSE(r.tc_epochs.empty());
  // The static start found from the RTK velocities, no window given.
  EXPECT_EQ(r.alignment.method, "static levelling + gyrocompassing");
  EXPECT_GT(SecondsBetween(r.alignment.static_to, r.alignment.static_from), 100.0);
  int fixed = 0, in_flight = 0;
  for (const auto& e : r.tc_epochs)
    if (e.t > M.takeoff) {
      ++in_flight;
      fixed += e.fixed ? 1 : 0;
    }
  const Stats f = ErrorsBetween(M, r.forward, M.takeoff, M.truth.records.back().t);
  const Stats s = ErrorsBetween(M, r.smoothed, M.takeoff, M.truth.records.back().t);
  RecordProperty("fixed_fraction_in_flight", std::to_string(double(fixed) / in_flight));
  RecordProperty("forward_h_rms_m", std::to_string(f.h_rms));
  RecordProperty("forward_u_rms_m", std::to_string(f.u_rms));
  RecordProperty("forward_nees_pos", std::to_string(f.nees));
  RecordProperty("smoothed_h_rms_m", std::to_string(s.h_rms));
  RecordProperty("smoothed_nees_pos", std::to_string(s.nees));
  std::printf("TC: fixed %.3f forward h %.4f u %.4f max %.4f nees %.2f | smoothed h %.4f u %.4f nees %.2f\n",
              double(fixed) / in_flight, f.h_rms, f.u_rms, f.max_3d, f.nees, s.h_rms, s.u_rms, s.nees);
  EXPECT_GT(fixed, 0.95 * in_flight);
  EXPECT_LT(f.h_rms, 0.02);
  EXPECT_LT(f.u_rms, 0.02);
  EXPECT_LT(s.h_rms, 0.02);
  // Position NEES per component (1 = consistent). The simulator puts the Klobuchar delay at
  // both receivers, the DD model has no ionosphere: a few mm of differential delay at the
  // 4-9 km baselines are the unmodelled part (measured: 1.6 forward, 3.4 smoothed; 0.9 in the
  // static part when the base is 300 m away).
  EXPECT_GT(f.nees, 0.3);
  EXPECT_LT(f.nees, 3.0);
}

/// Remove every satellite but `keep` from the rover epochs in [from, to].
gnss::ObsData KeepOnly(const gnss::ObsData& in, const std::vector<gnss::SatId>& keep, GpsTime from, GpsTime to) {
  gnss::ObsData out = in;
  for (gnss::ObsEpoch& e : out.epochs) {
    if (e.t < from || e.t > to) continue;
    std::vector<gnss::SatObservation> s;
    for (const auto& o : e.sats)
      if (std::find(keep.begin(), keep.end(), o.sat) != keep.end()) s.push_back(o);
    e.sats = s;
  }
  return out;
}

/// The three satellites highest above the base at `t` (any with phase at both receivers).
std::vector<gnss::SatId> HighestThree(const Mission& m, GpsTime t) {
  const gnss::ObsEpoch* re = nullptr;
  const gnss::ObsEpoch* be = nullptr;
  for (const auto& e : m.rover.epochs)
    if (e.t == t) re = &e;
  for (const auto& e : m.base.epochs)
    if (e.t == t) be = &e;
  if (!re || !be) return {};
  const gnss::DdEpoch dd = gnss::DdEpoch::Build(*re, *be, m.nav, m.r_base_e, gnss::DdOptions{});
  std::vector<std::pair<double, gnss::SatId>> el;
  for (const auto& s : dd.sats()) el.push_back({s.elevation_rad, s.sat});
  std::sort(el.rbegin(), el.rend());
  std::vector<gnss::SatId> out;
  for (size_t i = 0; i < el.size() && i < 3; ++i) out.push_back(el[i].second);
  return out;
}

GpsTime WholeSecond(GpsTime t) { return GpsTime::FromWeekSow(t.Week(), std::round(t.Sow())); }

// Table 2.7 / thesis ch. 5: with only 3 satellites (2 DDs per frequency) for 60 s in flight,
// the tightly coupled filter keeps updating and stays at the cm-dm level, while the loosely
// coupled filter gets no GNSS position (a receiver needs 4 satellites: epochs with fewer
// are dropped from its RTK solution) and coasts on the INS.
TEST(TightCoupling, ThreeSatellitesFor60sTcHoldsLcDrifts) {
  REQUIRE_SIM();
  const GpsTime from = WholeSecond(M.takeoff + SecondsToNs(150.0)), to = from + SecondsToNs(60.0);
  const std::vector<gnss::SatId> keep = HighestThree(M, from);
  ASSERT_EQ(keep.size(), 3u);
  const gnss::ObsData rover3 = KeepOnly(M.rover, keep, from, to);
  const Options o = NavOptions(M);
  auto tc = IntegrateTightlyCoupled(M.imu, rover3, M.base, M.nav, M.r_base_e, o, TcOptions());
  ASSERT_TRUE(tc.ok()) << tc.error().Message();
  int dd_updates = 0;
  for (const auto& e : tc.value().tc_epochs)
    if (e.t >= from && e.t <= to && e.accepted) {
      ++dd_updates;
      EXPECT_EQ(e.num_sats, 3);
    }
  // LC on the GPS-only RTK solution of the same data, epochs with < 4 satellites removed.
  gnss::RtkOptions ro = TcOptions().rtk;
  ro.direction = gnss::RtkDirection::kForward;
  GnssSolution sol = gnss::ToGnssSolution(gnss::ProcessRtk(rover3, M.base, M.nav, M.r_base_e, ro));
  GnssSolution sol4;
  for (const GnssFix& f : sol.fixes)
    if (f.num_sats >= 4) sol4.fixes.push_back(f);
  Options ol = o;
  ol.smooth = false;
  auto lc = IntegrateLooselyCoupled(M.imu, sol4, ol);
  ASSERT_TRUE(lc.ok()) << lc.error().Message();
  const Stats st = ErrorsBetween(M, tc.value().forward, from, to);
  const Stats sl = ErrorsBetween(M, lc.value().forward, from, to);
  RecordProperty("tc_dd_updates_in_window", std::to_string(dd_updates));
  RecordProperty("tc_max_3d_error_m", std::to_string(st.max_3d));
  RecordProperty("lc_max_3d_error_m", std::to_string(sl.max_3d));
  std::printf("3 sats 60 s: TC %d DD updates, max 3D %.3f m, h rms %.3f | LC max 3D %.3f m, h rms %.3f\n", dd_updates,
              st.max_3d, st.h_rms, sl.max_3d, sl.h_rms);
  EXPECT_GE(dd_updates, 55);
  EXPECT_LT(st.max_3d, 0.1);
  EXPECT_GT(sl.max_3d, 2.0 * st.max_3d);
}

// Two satellites (one DD per frequency) for 30 s: still updated every epoch, position held
// at the cm-dm level (with the fixed ambiguities carried over, the DD phase is a range
// difference known to mm).
TEST(TightCoupling, TwoSatellitesStillUpdate) {
  REQUIRE_SIM();
  const GpsTime from = WholeSecond(M.takeoff + SecondsToNs(240.0)), to = from + SecondsToNs(30.0);
  std::vector<gnss::SatId> keep = HighestThree(M, from);
  ASSERT_EQ(keep.size(), 3u);
  keep.pop_back();
  const gnss::ObsData rover2 = KeepOnly(M.rover, keep, from, to);
  auto tc = IntegrateTightlyCoupled(M.imu, rover2, M.base, M.nav, M.r_base_e, NavOptions(M), TcOptions());
  ASSERT_TRUE(tc.ok()) << tc.error().Message();
  int updates = 0;
  for (const auto& e : tc.value().tc_epochs)
    if (e.t >= from && e.t <= to) {
      EXPECT_EQ(e.num_sats, 2);
      EXPECT_EQ(e.num_phase_dd, 2);
      updates += e.accepted ? 1 : 0;
    }
  const Stats st = ErrorsBetween(M, tc.value().forward, from, to);
  std::printf("2 sats 30 s: %d DD updates, max 3D %.3f m\n", updates, st.max_3d);
  RecordProperty("max_3d_error_m", std::to_string(st.max_3d));
  EXPECT_GE(updates, 28);
  EXPECT_LT(st.max_3d, 0.1);
}

/// Loss of lock of every satellite at the rover at each of `ts` (LLI bit 0 on both frequencies).
gnss::ObsData LossOfLockAll(const gnss::ObsData& in, const std::vector<GpsTime>& ts) {
  gnss::ObsData out = in;
  for (gnss::ObsEpoch& e : out.epochs) {
    if (std::find(ts.begin(), ts.end(), e.t) == ts.end()) continue;
    for (auto& s : e.sats) s.lli = {1, 1};
  }
  return out;
}

/// Epochs from `t` (inclusive) to the first with `fixed(i)`; -1 when never.
template <class V, class F>
int EpochsToFix(const V& epochs, GpsTime t, GpsTime until, F fixed) {
  int k = 0;
  for (const auto& e : epochs) {
    if (e.t < t) continue;
    if (e.t >= until) break;
    ++k;
    if (fixed(e)) return k;
  }
  return -1;
}

// Thesis ch. 5: INS aiding shortens the ambiguity resolution. Five losses of lock of every
// satellite in flight, 60 s apart, L1 only (single frequency: the case where aiding matters):
// epochs until the ratio test passes again, TC (position from the INS) against GPS-only RTK
// on the same observations.
TEST(TightCoupling, RefixesInFewerEpochsThanGpsOnlyRtk) {
  REQUIRE_SIM();
  std::vector<GpsTime> losses;
  for (int j = 0; j < 5; ++j) losses.push_back(WholeSecond(M.takeoff + SecondsToNs(60.0 + 60.0 * j)));
  const gnss::ObsData rover = LossOfLockAll(M.rover, losses);
  TightOptions t = TcOptions();
  t.rtk.dd.use_l2 = false;
  auto tc = IntegrateTightlyCoupled(M.imu, rover, M.base, M.nav, M.r_base_e, NavOptions(M), t);
  ASSERT_TRUE(tc.ok()) << tc.error().Message();
  gnss::RtkOptions ro = t.rtk;
  ro.direction = gnss::RtkDirection::kForward;
  const auto rtk = gnss::ProcessRtk(rover, M.base, M.nav, M.r_base_e, ro);
  int sum_tc = 0, sum_rtk = 0;
  std::string list;
  for (size_t j = 0; j < losses.size(); ++j) {
    const GpsTime until = losses[j] + SecondsToNs(59.0);
    for (const auto& e : tc.value().tc_epochs) {
      if (e.t == losses[j]) {
        EXPECT_GE(e.receiver_slips, 4);
      }
    }
    int a = EpochsToFix(tc.value().tc_epochs, losses[j], until, [](const TcEpochInfo& e) { return e.fixed; });
    int b = EpochsToFix(rtk, losses[j], until, [](const gnss::RtkEpochResult& e) { return e.quality == 1; });
    if (a < 0) a = 60;  // never within the 59 s: counted as 60
    if (b < 0) b = 60;
    EXPECT_LE(a, b) << "loss " << j;
    sum_tc += a;
    sum_rtk += b;
    list += " " + std::to_string(a) + "/" + std::to_string(b);
  }
  RecordProperty("tc_epochs_to_fix_sum", std::to_string(sum_tc));
  RecordProperty("rtk_epochs_to_fix_sum", std::to_string(sum_rtk));
  std::printf("epochs to fix after 5 total losses of lock (TC/RTK, L1 only):%s; sums %d / %d\n", list.c_str(), sum_tc,
              sum_rtk);
  EXPECT_LT(sum_tc, sum_rtk);
}

// A slip of 9 L1 and 7 L2 cycles (1.713 vs 1.709 m: geometry-free jump 4 mm, wide-lane jump
// 2 cycles, 9 cycles of Doppler mismatch) passes every receiver test (thresholds 5 cm, 4 and
// 10 cycles) but not the INS-predicted DD phase test: that ambiguity is reset and the
// trajectory stays at the cm level.
TEST(TightCoupling, InsPredictionDetectsSlipReceiverTestsMiss) {
  REQUIRE_SIM();
  const GpsTime t_slip = WholeSecond(M.takeoff + SecondsToNs(200.0));
  gnss::ObsData rover = M.rover;
  gnss::SatId victim{};
  for (gnss::ObsEpoch& e : rover.epochs) {
    if (e.t < t_slip) continue;
    if (victim.prn == 0) victim = e.sats.back().sat;
    for (auto& s : e.sats)
      if (s.sat == victim && s.phase_cyc[0] != 0.0 && s.phase_cyc[1] != 0.0) {
        s.phase_cyc[0] += 9.0;
        s.phase_cyc[1] += 7.0;
      }
  }
  ASSERT_NE(victim.prn, 0);
  auto tc = IntegrateTightlyCoupled(M.imu, rover, M.base, M.nav, M.r_base_e, NavOptions(M), TcOptions());
  ASSERT_TRUE(tc.ok()) << tc.error().Message();
  int ins = 0, rcv = 0;
  for (const auto& e : tc.value().tc_epochs)
    if (e.t == t_slip) {
      ins = e.ins_slips;
      rcv = e.receiver_slips;
    }
  const Stats st = ErrorsBetween(M, tc.value().forward, t_slip, t_slip + SecondsToNs(60.0));
  std::printf("slip on %s: INS test %d, receiver tests %d; max 3D error after %.3f m\n", victim.ToString().c_str(), ins,
              rcv, st.max_3d);
  EXPECT_EQ(rcv, 0);
  EXPECT_GE(ins, 1);
  EXPECT_LT(st.max_3d, 0.05);
}

// NEES over a Monte Carlo of seeds (IMU biases and noise, GNSS noise): static start and the
// first minute of flight with the base 300 m from the parking position (baselines < 3 km, where
// the differential Klobuchar delay the DD model leaves out is < 1 mm), white GNSS noise.
// 8 seeds x 5 epochs 20-40 s apart = 40 draws per component: 99 % bounds of chi2(40)/40 are
// [0.55, 1.59], widened to [0.4, 2.0] for the correlation between a run's epochs.
TEST(TightCoupling, MonteCarloNeesWithinChiSquareBounds) {
  REQUIRE_SIM();
  const GpsTime end = M.takeoff + SecondsToNs(70.0);
  Trajectory truth;
  for (const TrajectoryRecord& r : M.truth.records)
    if (r.t <= end) truth.records.push_back(r);
  const TrajectoryRecord& p = truth.records.front();
  const geodesy::Geodetic base = geodesy::FromEnuOffset({p.lat_rad, p.lon_rad, p.h_m}, Vector3d(300.0, 0.0, 2.0));
  const Options o = NavOptions(M);
  const GpsTime t0 = truth.records.front().t;
  const std::vector<GpsTime> at = {t0 + SecondsToNs(40.0), t0 + SecondsToNs(70.0), t0 + SecondsToNs(100.0),
                                   M.takeoff + SecondsToNs(30.0), M.takeoff + SecondsToNs(60.0)};
  double nees[3] = {0, 0, 0};
  int n = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    std::mt19937_64 rng(100 + seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    auto rv = [&] { return Vector3d(n01(rng), n01(rng), n01(rng)); };
    const Vector3d bg = rv() * o.imu.gyro_bias_sd, ba = rv() * o.imu.accel_bias_sd;
    ImuSeries imu;
    imu.nominal_rate_hz = M.imu_ideal.nominal_rate_hz;
    for (size_t k = 1; k < M.imu_ideal.samples.size() && M.imu_ideal.samples[k].t <= end; ++k) {
      ImuSample x = M.imu_ideal.samples[k];
      const double dt = SecondsBetween(x.t, M.imu_ideal.samples[k - 1].t);
      x.dtheta_b += bg * dt + rv() * (o.imu.gyro_arw * std::sqrt(dt));
      x.dv_b += ba * dt + rv() * (o.imu.accel_vrw * std::sqrt(dt));
      imu.samples.push_back(x);
    }
    sim::GnssSimOptions g;
    g.l_ba_b_frd = C_rfu_frd().transpose() * M.l_ba_b;
    g.iono_ppm = g.tropo_ppm = g.multipath_code_m = g.multipath_phase_m = 0.0;
    auto obs = sim::SimulateGnssObservations(truth, M.nav, base, g, 5000 + seed);
    ASSERT_TRUE(obs.ok()) << obs.error().Message();
    auto res = IntegrateTightlyCoupled(imu, obs.value().rover, obs.value().base, M.nav, obs.value().r_base_e, o,
                                       TcOptions());
    ASSERT_TRUE(res.ok()) << res.error().Message();
    const auto& fw = res.value().forward.records;
    for (const GpsTime t : at) {
      size_t i = 0;
      while (i + 1 < fw.size() && fw[i].t < t) ++i;
      const Vector3d e = PosError(M, fw[i]);
      for (int k = 0; k < 3; ++k) nees[k] += e(k) * e(k) / ((*fw[i].sd)(k) * (*fw[i].sd)(k));
      ++n;
    }
  }
  const char* names[3] = {"E", "N", "U"};
  std::printf("TC Monte Carlo NEES (8 seeds x 5 epochs):");
  for (int k = 0; k < 3; ++k) {
    nees[k] /= n;
    std::printf(" %s %.2f", names[k], nees[k]);
    RecordProperty(std::string("nees_") + names[k], std::to_string(nees[k]));
    EXPECT_GT(nees[k], 0.4) << names[k];
    EXPECT_LT(nees[k], 2.0) << names[k];
  }
  std::printf("\n");
}

}  // namespace
}  // namespace dgpos::fusion
