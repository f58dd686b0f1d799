// End-to-end GNSS on real data: GEONET 0759 (rover) - 3040 (base), 3.3 km, 1 h at 30 s,
// processed kinematically. Reference: the README's static coordinate of 0759 (RTKLIB static
// fixed solution) and 3040's ECEF from RTKLIB's test makefile.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "dgpos/geodesy/wgs84.hpp"
#include "dgpos/gnss/rtk.hpp"
#include "dgpos/gnss/spp.hpp"
#include "dgpos/io/rinex.hpp"

namespace dgpos {
namespace {

const std::string kDir = std::string(DGPOS_SHARED_DIR) + "/data/geonet-0759-3040/";
const Eigen::Vector3d kBase(-3978241.958, 3382840.234, 3649900.853);
const Eigen::Vector3d kRover(-3976219.1879, 3382371.6059, 3652511.1426);

struct Data {
  gnss::ObsData rover, base;
  gnss::NavData nav;
};

bool Load(Data* d) {
  if (!std::filesystem::exists(kDir + "07590920.05o")) return false;
  d->rover = io::ReadRinexObs(kDir + "07590920.05o").value();
  d->base = io::ReadRinexObs(kDir + "30400920.05o").value();
  d->nav = io::ReadRinexNav(kDir + "07590920.05n").value();
  return true;
}

TEST(GeonetSpp, BaseWithinMetresOfItsCoordinate) {
  Data d;
  if (!Load(&d)) GTEST_SKIP() << "../shared/data absent";
  gnss::SppOptions o;
  double worst = 0.0;
  for (const auto& e : d.base.epochs) {
    const auto s = gnss::SinglePointPosition(e, d.nav, o);
    ASSERT_TRUE(s.ok);
    worst = std::max(worst, (s.r_e - kBase).norm());
  }
  // Broadcast orbits/clocks + Klobuchar + Saastamoinen, L1 C/A code: a few metres.
  EXPECT_LT(worst, 10.0);
}

TEST(GeonetRtk, KinematicFixRateAndAccuracy) {
  Data d;
  if (!Load(&d)) GTEST_SKIP() << "../shared/data absent";
  for (auto dir : {gnss::RtkDirection::kForward, gnss::RtkDirection::kCombined}) {
    gnss::RtkOptions opt;
    opt.direction = dir;
    const auto res = gnss::ProcessRtk(d.rover, d.base, d.nav, kBase, opt);
    ASSERT_EQ(res.size(), 120u);
    const geodesy::Geodetic g = geodesy::GeodeticFromEcef(kRover);
    const Eigen::Matrix3d C = geodesy::C_e_l(g.lat, g.lon);
    int nfix = 0;
    double sh = 0, su = 0;
    for (const auto& r : res) {
      if (r.quality != 1) continue;
      ++nfix;
      const Eigen::Vector3d e = C.transpose() * (r.r_e - kRover);
      sh += e.x() * e.x() + e.y() * e.y();
      su += e.z() * e.z();
    }
    EXPECT_GE(nfix, 114) << "fix rate >= 95 %";
    const double rms_h = std::sqrt(sh / nfix), rms_u = std::sqrt(su / nfix);
    EXPECT_LE(rms_h, 0.01);
    EXPECT_LE(rms_u, 0.02);
    RecordProperty("fixed", nfix);
    RecordProperty("rms_h_mm", static_cast<int>(rms_h * 1000));
    RecordProperty("rms_u_mm", static_cast<int>(rms_u * 1000));
  }
}

TEST(GeonetRtk, StaticModeConverges) {
  Data d;
  if (!Load(&d)) GTEST_SKIP() << "../shared/data absent";
  gnss::RtkOptions opt;
  opt.mode = gnss::RtkMode::kStatic;
  opt.direction = gnss::RtkDirection::kForward;
  const auto res = gnss::ProcessRtk(d.rover, d.base, d.nav, kBase, opt);
  ASSERT_FALSE(res.empty());
  EXPECT_EQ(res.back().quality, 1);
  EXPECT_LT((res.back().r_e - kRover).norm(), 0.01);
}

}  // namespace
}  // namespace dgpos
