// Block simulation and the issue-7 acceptance: calibrate a simulated block with an 85 ms
// delay and a 0.1 deg boresight, then georeference the check points without ground control.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"
#include "dgpos/photo/calibration.hpp"
#include "dgpos/photo/georef.hpp"
#include "dgpos/sim/block_sim.hpp"

namespace dgpos::sim {
namespace {

photo::Camera TrueCamera() {
  photo::Camera c;  // RMK A 15/23-like
  c.focal_length_m = 0.1532;
  c.principal_point_m = {0.005e-3, -0.010e-3};
  c.distortion.k1 = -2.0e-9 * 1e6;
  c.distortion.p1 = 1e-7 * 1e3;
  c.l_bc_b = {0.10, -0.52, -0.35};
  c.boresight = {0.1 * kDeg, 0.1 * kDeg, 0.1 * kDeg};
  c.delay_s = 0.085;
  return c;
}

const Trajectory& Flight() {
  static const Trajectory t = DemoBlockFlight();
  return t;
}

TEST(BlockSim, DemoFlightHasEightStrips) {
  const auto strips = FindStrips(Flight(), 100.0);
  ASSERT_EQ(strips.size(), 8u);
  for (const auto& s : strips) {
    const double d = SecondsBetween(s.end, s.start);
    EXPECT_NEAR(d, 4600.0 / 70.0, 2.5);  // the whole straight line minus the turn entry/exit
  }
  // Level at altitude: no strip found when the ground is too close.
  EXPECT_TRUE(FindStrips(Flight(), 900.0).empty());
}

TEST(BlockSim, BlockGeometryAndExactMeasurements) {
  BlockSimOptions o;
  o.pixel_noise_px = 0.0;
  o.eo_sigma_pos_m.setZero();
  o.eo_sigma_att_rad.setZero();
  const photo::Camera cam = TrueCamera();
  const Block b = SimulateBlock(Flight(), cam, o).value();
  EXPECT_NEAR(b.ground_height_m, 100.0, 1.0);
  EXPECT_EQ(b.strips.size(), 8u);
  int n_check = 0;
  for (const auto& p : b.points) n_check += p.is_check;
  EXPECT_EQ(n_check, 50);
  EXPECT_EQ(b.points.size(), 97u);
  // Forward overlap 80 %: base = 0.2 * 230 mm * H / f.
  const double base = (b.eo_exact[1].r_ec_e - b.eo_exact[0].r_ec_e).norm();
  EXPECT_NEAR(base, 0.2 * 0.23 * 900.0 / 0.1532, 5.0);
  // Events carry the delay.
  EXPECT_EQ(b.eo_exact[0].t_exposure - b.events[0].t, SecondsToNs(0.085));
  // Exact measurements intersect back onto the points (collinearity round trip).
  std::map<std::string, const photo::ControlPoint*> pts;
  for (const auto& p : b.points) pts[p.point_id] = &p;
  const auto sum = photo::IntersectImagePoints(b.eo_exact, cam, b.image_points);
  ASSERT_EQ(sum.points.size(), 97u);
  for (const auto& g : sum.points) {
    const auto* p = pts.at(g.point_id);
    const Eigen::Vector3d r = geodesy::EcefFromGeodetic({p->lat_rad, p->lon_rad, p->h_m});
    EXPECT_LT((g.r_e - r).norm(), 1e-6) << g.point_id;
    EXPECT_GE(g.images.size(), 2u);
  }
  // The field fits 4 x 2 km.
  double emin = 1e9, emax = -1e9, nmin = 1e9, nmax = -1e9;
  const geodesy::Geodetic o0{b.points[0].lat_rad, b.points[0].lon_rad, 0};
  for (const auto& p : b.points) {
    const Eigen::Vector3d d = geodesy::EnuOffset(o0, {p.lat_rad, p.lon_rad, 0});
    emin = std::min(emin, d.x()), emax = std::max(emax, d.x()), nmin = std::min(nmin, d.y()), nmax = std::max(nmax, d.y());
  }
  EXPECT_LE(emax - emin, 4000.0 + 1);
  EXPECT_LE(nmax - nmin, 2000.0 + 1);
  EXPECT_GT(emax - emin, 2500.0);
}

TEST(BlockSim, DeterministicForASeed) {
  BlockSimOptions o;
  const Block a = SimulateBlock(Flight(), TrueCamera(), o).value();
  const Block b = SimulateBlock(Flight(), TrueCamera(), o).value();
  ASSERT_EQ(a.image_points.size(), b.image_points.size());
  EXPECT_EQ(a.image_points[10].xy_m, b.image_points[10].xy_m);
  o.seed = 2;
  const Block c = SimulateBlock(Flight(), TrueCamera(), o).value();
  EXPECT_NE(a.points[0].lat_rad, c.points[0].lat_rad);
}

// Issue 7 "done when": delay 85 ms, boresight 0.1 deg; reference EO with the thesis' bundle
// adjustment accuracy; calibrate finds both; georeferencing the 50 check points with fixed
// EO and no ground control gives errors at the level the EO accuracy predicts.
TEST(BlockSim, CalibrateThenGeoreferenceCheckPoints) {
  const photo::Camera truth = TrueCamera();
  BlockSimOptions o;
  o.seed = 42;
  const Block b = SimulateBlock(Flight(), truth, o).value();
  const auto ref = photo::MatchReference(b.events, b.eo_reference).value();
  const photo::DelayResult d = photo::CalibrateDelay(Flight(), ref).value();
  EXPECT_NEAR(d.delay_s, 0.085, 1e-3);
  EXPECT_LT(std::abs(d.delay_s - 0.085), 4 * d.sigma_s + 1e-4);
  const Eigen::Vector3d err = LogSO3(d.boresight.C_b_c * photo::C_b_c(truth).transpose());
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(std::abs(err(k)), 4 * d.boresight.sigma_mean_rad(k) + 0.2 * kArcsec) << k;
    EXPECT_LT(std::abs(err(k)), 3.0 * kArcsec) << k;
  }
  // EO with the calibrated camera; then per-image EO errors as an INS/DGPS would have them
  // (5 cm, 10"), declared in the EO sd.
  photo::Camera cal = truth;
  cal.boresight = d.boresight.boresight;
  cal.delay_s = d.delay_s;
  const photo::MappingFrame frame = photo::MappingFrame::FromDefinition(b.crs).value();
  auto eo = photo::ComputeExteriorOrientation(Flight(), b.events, cal, frame).value();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> nd(0.0, 1.0);
  Eigen::Matrix<double, 6, 1> sd;
  sd << 0.05, 0.05, 0.05, 10 * kArcsec, 10 * kArcsec, 10 * kArcsec;
  for (auto& e : eo) {
    e.easting_m += sd(0) * nd(rng), e.northing_m += sd(1) * nd(rng), e.h_m += sd(2) * nd(rng);
    e.opk_m.omega += sd(3) * nd(rng), e.opk_m.phi += sd(4) * nd(rng), e.opk_m.kappa += sd(5) * nd(rng);
    photo::CompleteEoFromMap(&e, frame);
    e.sd = sd;
  }
  std::vector<photo::ImagePoint> check_obs;
  std::map<std::string, const photo::ControlPoint*> pts;
  for (const auto& p : b.points)
    if (p.is_check) pts[p.point_id] = &p;
  for (const auto& m : b.image_points)
    if (pts.count(m.point_id)) check_obs.push_back(m);
  photo::IntersectOptions io;
  io.image_sigma_m = o.pixel_noise_px * truth.pixel_size_m;
  const auto sum = photo::IntersectImagePoints(eo, cal, check_obs, io);
  ASSERT_EQ(sum.points.size(), 50u);
  std::vector<Eigen::Vector3d> comp, refp;
  Eigen::Vector3d z2 = Eigen::Vector3d::Zero(), pred2 = Eigen::Vector3d::Zero();
  for (const auto& g : sum.points) {
    const auto* p = pts.at(g.point_id);
    const Eigen::Vector3d r = geodesy::EcefFromGeodetic({p->lat_rad, p->lon_rad, p->h_m});
    comp.push_back(g.r_e), refp.push_back(r);
    const Eigen::Vector3d d_enu = geodesy::C_e_l(p->lat_rad, p->lon_rad).transpose() * (g.r_e - r);
    z2 += d_enu.cwiseQuotient(g.sd_enu_m).cwiseAbs2();
    pred2 += g.sd_enu_m.cwiseAbs2();
  }
  const photo::CheckPointStats st = photo::CheckPointStatistics(comp, refp);
  const Eigen::Vector3d z = (z2 / 50.0).cwiseSqrt(), pred_rms = (pred2 / 50.0).cwiseSqrt();
  for (int k = 0; k < 3; ++k) {
    // Normalised errors: sqrt(chi2_50 / 50) lies in [0.79, 1.19] at 95 %; a little wider
    // because neighbouring points share images (correlated errors).
    EXPECT_GT(z(k), 0.7) << k;
    EXPECT_LT(z(k), 1.3) << k;
    EXPECT_NEAR(st.rms(k) / pred_rms(k), 1.0, 0.35) << k;
    EXPECT_LT(std::abs(st.mean(k)), 3.0 * pred_rms(k)) << k;
  }
  // Order of magnitude as the EO errors dictate: decimetre or better.
  EXPECT_LT(st.rms.head<2>().norm(), 0.1);
  RecordProperty("rms_e_m", std::to_string(st.rms.x()));
  RecordProperty("rms_n_m", std::to_string(st.rms.y()));
  RecordProperty("rms_h_m", std::to_string(st.rms.z()));
  std::printf("check points: RMS E %.3f N %.3f H %.3f m (predicted %.3f %.3f %.3f); delay %.4f ms +- %.4f; "
              "boresight err %.2f %.2f %.2f arcsec\n",
              st.rms.x(), st.rms.y(), st.rms.z(), pred_rms.x(), pred_rms.y(), pred_rms.z(), d.delay_s * 1e3,
              d.sigma_s * 1e3, err.x() / kArcsec, err.y() / kArcsec, err.z() / kArcsec);
}

TEST(BlockSim, InvalidOptionsAreReported) {
  BlockSimOptions o;
  o.forward_overlap = 1.2;
  auto r = SimulateBlock(Flight(), TrueCamera(), o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().what.find("forward_overlap"), std::string::npos);
  Trajectory tiny;
  tiny.records.resize(1);
  EXPECT_FALSE(SimulateBlock(tiny, TrueCamera(), BlockSimOptions{}).ok());
}

}  // namespace
}  // namespace dgpos::sim
