// The mission geometry figures against the synthetic-geometry ADOP and the DOP function.
#include "dgpos/pipeline/gnss_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dgpos/core/units.hpp"

namespace dgpos::pipeline {
namespace {

// RTK epochs at 1 Hz whose DD set is `los` (satellites G01.. in this order).
std::vector<gnss::RtkEpochResult> Epochs(const std::vector<Eigen::Vector3d>& los, int n, double dt = 1.0) {
  std::vector<gnss::RtkEpochResult> r(n);
  for (int i = 0; i < n; ++i) {
    r[i].t = GpsTime::FromWeekSow(2000, 1000.0 + i * dt);
    r[i].quality = 2;
    r[i].num_sats = static_cast<int>(los.size());
    for (size_t s = 0; s < los.size(); ++s)
      r[i].sat_geometry.push_back({gnss::SatId{gnss::System::kGps, static_cast<int>(s) + 1},
                                   std::atan2(los[s].x(), los[s].y()), std::asin(los[s].z())});
  }
  return r;
}

TEST(GnssGeometry, ConstantSyntheticGeometryGivesTheSyntheticAdop) {
  for (bool good : {true, false}) {
    const auto los = gnss::AdopGeometry(5, good);
    GnssGeometryOptions o;
    o.imus = {gnss::ImuGrade::kNavigation, gnss::ImuGrade::kTactical};
    o.max_windows = 10;
    const auto g = ComputeGnssGeometry(Epochs(los, 40), o);
    gnss::AdopOptions ao;
    ao.num_sats = 5;
    ao.good_geometry = good;
    ao.epochs = o.max_epochs;
    ao.imu = gnss::ImuGrade::kNavigation;
    const auto nav = gnss::ComputeAdop(ao);
    ASSERT_FALSE(g.w_t_s.empty());
    // The first window has the full 30 epochs ahead of it.
    EXPECT_NEAR(g.w_adop_gps[0], nav[o.window_epochs - 1].adop_gps, 1e-9);
    EXPECT_NEAR(g.w_adop_ins[0][0], nav[o.window_epochs - 1].adop, 1e-9);
    EXPECT_EQ(g.w_epochs_gps[0], 12);            // thesis: 12 epochs GPS only
    EXPECT_EQ(g.w_epochs_ins[0][0], good ? 3 : 6);  // thesis: 3 s / 6 s navigation grade
    EXPECT_GE(g.w_epochs_ins[1][0], 11);         // tactical: no gain
    // DOP per epoch equals the gnss function on the same vectors.
    const auto d = gnss::ComputeDop(los);
    ASSERT_TRUE(d);
    EXPECT_NEAR(g.pdop[7], d->pdop, 1e-9);
    EXPECT_NEAR(g.hdop[7], d->hdop, 1e-9);
    // The last window start has fewer epochs ahead than needed: threshold not reached.
    EXPECT_TRUE(std::isnan(g.w_epochs_gps.back()));
    const auto f = GnssGeometryFigures(g);
    EXPECT_NEAR(f["pdop_median"].get<double>(), d->pdop, 1e-9);
    EXPECT_EQ(f["epochs_below_5_sats"].get<int>(), 0);
  }
}

TEST(GnssGeometry, WindowEndsWhenASatelliteIsLostAndCountsWeakEpochs) {
  const auto los6 = gnss::AdopGeometry(6, true);
  auto r = Epochs(los6, 20);
  // From epoch 4 on, satellite G06 is gone.
  for (int i = 4; i < 20; ++i) {
    r[i].sat_geometry.pop_back();
    r[i].num_sats = 5;
  }
  for (int i = 15; i < 20; ++i) {
    r[i].sat_geometry.resize(4);
    r[i].num_sats = 4;
  }
  GnssGeometryOptions o;
  o.max_windows = 100;
  const auto g = ComputeGnssGeometry(r, o);
  // Window at epoch 0 keeps 6 satellites for 4 epochs only: no ADOP after 6 epochs.
  ASSERT_EQ(g.w_t_s.size(), 20u);
  EXPECT_EQ(g.w_num_sats[0], 6);
  EXPECT_TRUE(std::isnan(g.w_adop_gps[0]));
  EXPECT_EQ(g.w_num_sats[4], 5);
  EXPECT_FALSE(std::isnan(g.w_adop_gps[4]));
  const auto f = GnssGeometryFigures(g);
  EXPECT_EQ(f["epochs_below_5_sats"].get<int>(), 5);
  EXPECT_EQ(f["epochs"].get<int>(), 20);
  EXPECT_GE(f["pdop_max"].get<double>(), f["pdop_median"].get<double>());
}

}  // namespace
}  // namespace dgpos::pipeline
