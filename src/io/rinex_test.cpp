// RINEX 2/3 observation and navigation parsing, writer round trip, error reporting.
#include "dgpos/io/rinex.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "dgpos/io/inspect.hpp"
#include "dgpos/io/text.hpp"

namespace dgpos::io {
namespace {

const std::string kGeonet = std::string(DGPOS_SHARED_DIR) + "/data/geonet-0759-3040/";
const std::string kBrdc = std::string(DGPOS_SHARED_DIR) + "/data/brdc-2010-182/brdc1820.10n";
const std::string kMixed = std::string(DGPOS_SOURCE_DIR) + "/data/golden/gnss/mixed_v304.rnx";

bool HaveShared() { return std::filesystem::exists(kGeonet + "07590920.05o"); }

TEST(RinexObs, Version3MixedHandMade) {
  auto r = ReadRinexObs(kMixed);
  ASSERT_TRUE(r.ok()) << r.error().Message();
  const auto& d = r.value();
  EXPECT_DOUBLE_EQ(d.header.version, 3.04);
  EXPECT_EQ(d.header.file_system, 'M');
  EXPECT_EQ(d.header.marker_name, "TEST");
  EXPECT_DOUBLE_EQ(d.header.approx_r_e.y(), -2345678.9012);
  EXPECT_DOUBLE_EQ(d.header.antenna_delta_hen.x(), 0.1);
  EXPECT_DOUBLE_EQ(d.header.interval_s, 1.0);
  ASSERT_EQ(d.header.codes.at('C').size(), 14u);
  EXPECT_EQ(d.header.codes.at('C')[13], "L1P");
  ASSERT_EQ(d.epochs.size(), 2u);  // the event epoch (flag 4) is skipped
  const auto& e0 = d.epochs[0];
  ASSERT_EQ(e0.sats.size(), 4u);
  EXPECT_EQ(e0.sats[0].sat.ToString(), "G05");
  EXPECT_DOUBLE_EQ(e0.sats[0].code_m[0], 22000000.123);
  EXPECT_DOUBLE_EQ(e0.sats[0].phase_cyc[0], 115610000.456);
  EXPECT_EQ(e0.sats[0].values[1].ssi, 7);
  EXPECT_DOUBLE_EQ(e0.sats[0].doppler_hz[0], -1234.567);
  EXPECT_DOUBLE_EQ(e0.sats[0].snr_dbhz[1], 40.0);
  EXPECT_DOUBLE_EQ(e0.sats[0].phase_cyc[1], 90085000.25);
  EXPECT_EQ(e0.sats[0].lli[1], 1);
  EXPECT_EQ(e0.sats[0].values[5].ssi, 6);
  // Galileo: E1 and E5a in the processing view.
  EXPECT_EQ(e0.sats[1].sat.ToString(), "E11");
  EXPECT_DOUBLE_EQ(e0.sats[1].code_m[1], 23000001.0);
  EXPECT_DOUBLE_EQ(e0.sats[1].phase_cyc[1], 89600000.125);
  // GLONASS: missing phase is absent.
  EXPECT_FALSE(e0.sats[2].values[1].present);
  EXPECT_EQ(e0.sats[2].phase_cyc[0], 0.0);
  // BeiDou B1I.
  EXPECT_DOUBLE_EQ(e0.sats[3].code_m[0], 36000000.0);
  // Time tag.
  EXPECT_EQ(d.epochs[1].t - e0.t, kNsPerSec);
  EXPECT_EQ(e0.t.Week(), 1590);
  EXPECT_EQ(d.epochs[1].sats[1].lli[0], 1);
}

TEST(RinexObs, WriterRoundTrip) {
  auto r = ReadRinexObs(kMixed);
  ASSERT_TRUE(r.ok());
  const std::string text = FormatRinex3Obs(r.value(), "test");
  auto back = ParseRinexObs(text, "roundtrip");
  ASSERT_TRUE(back.ok()) << back.error().Message();
  ASSERT_EQ(back.value().epochs.size(), r.value().epochs.size());
  for (size_t i = 0; i < r.value().epochs.size(); ++i) {
    const auto& a = r.value().epochs[i];
    const auto& b = back.value().epochs[i];
    EXPECT_EQ(a.t, b.t);
    ASSERT_EQ(a.sats.size(), b.sats.size());
    for (size_t k = 0; k < a.sats.size(); ++k) {
      EXPECT_EQ(a.sats[k].sat, b.sats[k].sat);
      ASSERT_EQ(a.sats[k].values.size(), b.sats[k].values.size());
      for (size_t j = 0; j < a.sats[k].values.size(); ++j) {
        EXPECT_EQ(a.sats[k].values[j].present, b.sats[k].values[j].present);
        EXPECT_NEAR(a.sats[k].values[j].value, b.sats[k].values[j].value, 5e-4);  // F14.3
        EXPECT_EQ(a.sats[k].values[j].lli, b.sats[k].values[j].lli);
        EXPECT_EQ(a.sats[k].values[j].ssi, b.sats[k].values[j].ssi);
      }
    }
  }
  EXPECT_EQ(back.value().header.codes, r.value().header.codes);
}

TEST(RinexObs, Version2Geonet) {
  if (!HaveShared()) GTEST_SKIP() << "../shared/data absent";
  auto r = ReadRinexObs(kGeonet + "07590920.05o");
  ASSERT_TRUE(r.ok()) << r.error().Message();
  const auto& d = r.value();
  EXPECT_DOUBLE_EQ(d.header.version, 2.10);
  EXPECT_EQ(d.epochs.size(), 120u);
  EXPECT_EQ(d.header.codes.at('G'), (std::vector<std::string>{"L1C", "C1C", "L2W", "C2W"}));
  // First epoch, first satellite G03: L1 55923622.160, C1 24767686.375, L2 43647388.242 (LLI 4 = AS), P2 24767684.822.
  const auto& s = d.epochs[0].sats[0];
  EXPECT_EQ(s.sat.ToString(), "G03");
  EXPECT_DOUBLE_EQ(s.phase_cyc[0], 55923622.160);
  EXPECT_DOUBLE_EQ(s.code_m[0], 24767686.375);
  EXPECT_DOUBLE_EQ(s.phase_cyc[1], 43647388.242);
  EXPECT_EQ(s.values[2].lli, 4);  // anti-spoofing bit, not a slip
  EXPECT_DOUBLE_EQ(s.code_m[1], 24767684.822);
  EXPECT_EQ(d.epochs[0].sats.size(), 8u);
  // Receiver clock steering: the last epoch is tagged 00:59:30.005.
  EXPECT_EQ(d.epochs.back().t - d.epochs.front().t, 3570 * kNsPerSec + 5'000'000);
}

TEST(RinexObs, InspectReports120Epochs) {
  if (!HaveShared()) GTEST_SKIP() << "../shared/data absent";
  auto r = Inspect(kGeonet + "07590920.05o", "");
  ASSERT_TRUE(r.ok()) << r.error().Message();
  EXPECT_NE(r.value().find("epochs: 120"), std::string::npos);
  EXPECT_NE(r.value().find("interval: 30 s"), std::string::npos);
  EXPECT_NE(r.value().find("satellites: 11"), std::string::npos);
  EXPECT_NE(r.value().find("L2W"), std::string::npos);
}

TEST(RinexObs, TruncatedAndMalformedNameTheLine) {
  std::string text = ReadWholeFile(kMixed).value();
  // Cut inside the last observation line.
  auto r = ParseRinexObs(text.substr(0, text.size() - 10), "cut.rnx");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().line, 23);
  // Cut after a whole epoch header line: the satellite records are missing.
  const size_t p = text.rfind("> 2010");
  const size_t eol = text.find('\n', p);
  r = ParseRinexObs(text.substr(0, eol + 1), "cut2.rnx");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().what.find("truncated"), std::string::npos);
  // Header only, no END OF HEADER.
  r = ParseRinexObs(text.substr(0, 300), "hdr.rnx");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().what.find("END OF HEADER"), std::string::npos);
  // A letter inside a number.
  std::string bad = text;
  const size_t q = bad.find("22000000.123");
  bad[q + 3] = 'x';
  r = ParseRinexObs(bad, "bad.rnx");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().line, 15);
  EXPECT_EQ(r.error().field, "observation");
  // Time going backwards.
  std::string back = text;
  const size_t e2 = back.rfind("00  1.0000000  0");
  back.replace(e2, 16, "00  0.0000000  0");
  r = ParseRinexObs(back, "back.rnx");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().what.find("duplicated"), std::string::npos);
  // Not an observation file.
  EXPECT_FALSE(ParseRinexObs("     2.10           N: GPS NAV DATA                         RINEX VERSION / TYPE\n", "n").ok());
}

TEST(RinexNav, Version2Brdc) {
  if (!HaveShared()) GTEST_SKIP() << "../shared/data absent";
  auto r = ReadRinexNav(kBrdc);
  ASSERT_TRUE(r.ok()) << r.error().Message();
  const auto& n = r.value();
  EXPECT_EQ(n.eph.size(), 421u);
  EXPECT_TRUE(n.klobuchar.valid);
  EXPECT_DOUBLE_EQ(n.klobuchar.alpha[0], 0.4657e-08);
  EXPECT_DOUBLE_EQ(n.klobuchar.beta[3], -0.5243e+06);
  EXPECT_EQ(n.leap_seconds, 15);
  // First record: PRN 1, toc 2010-07-01 00:00:00, af0 -0.136290676892e-03, toe 345600 s of week 1590.
  const auto& e = n.eph[0];
  EXPECT_EQ(e.sat.ToString(), "G01");
  EXPECT_DOUBLE_EQ(e.af0, -0.136290676892e-03);
  EXPECT_DOUBLE_EQ(e.crs, -0.897500000000e+02);
  EXPECT_DOUBLE_EQ(e.sqrt_a, 0.515480139732e+04);
  EXPECT_EQ(e.toe.Week(), 1590);
  EXPECT_DOUBLE_EQ(e.toe.Sow(), 345600.0);
  EXPECT_EQ(e.toc, e.toe);
}

TEST(RinexNav, Version3MixedAndErrors) {
  // Hand-made RINEX 3.04 mixed navigation: one GPS, one GLONASS record.
  const std::string h =
      "     3.04           N: GNSS NAV DATA    M: MIXED            RINEX VERSION / TYPE\n"
      "GPSA   0.4657D-08  0.1490D-07 -0.5960D-07 -0.1192D-06       IONOSPHERIC CORR\n"
      "GPSB   0.8192D+05  0.8192D+05 -0.6554D+05 -0.5243D+06       IONOSPHERIC CORR\n"
      "    18                                                      LEAP SECONDS\n"
      "                                                            END OF HEADER\n";
  const std::string g =
      "G01 2010 07 01 00 00 00-1.362906768920D-04-3.979039320260D-12 0.000000000000D+00\n"
      "     6.300000000000D+01-8.975000000000D+01 4.680552106640D-09-3.076746341780D+00\n"
      "    -4.760921001430D-06 4.835282918070D-03 5.459412932400D-06 5.154801397320D+03\n"
      "     3.456000000000D+05 5.587935447690D-09 2.926035187080D+00-9.313225746150D-08\n"
      "     9.617963324440D-01 2.368125000000D+02-1.586839093600D+00-8.025337441550D-09\n"
      "     1.428630937390D-11 1.000000000000D+00 1.590000000000D+03 0.000000000000D+00\n"
      "     2.000000000000D+00 0.000000000000D+00-1.117587089540D-08 6.300000000000D+01\n"
      "     3.384180000000D+05 4.000000000000D+00\n";
  const std::string r =
      "R07 2010 07 01 00 15 00 1.226100325580D-04 0.000000000000D+00 0.000000000000D+00\n"
      "     1.234567890000D+04 1.000000000000D+00 0.000000000000D+00 0.000000000000D+00\n"
      "    -2.000000000000D+04 2.000000000000D+00 0.000000000000D+00 5.000000000000D+00\n"
      "     1.000000000000D+04 3.000000000000D+00 0.000000000000D+00 0.000000000000D+00\n";
  auto n = ParseRinexNav(h + g + r, "mixed.nav");
  ASSERT_TRUE(n.ok()) << n.error().Message();
  ASSERT_EQ(n.value().eph.size(), 1u);
  ASSERT_EQ(n.value().glo.size(), 1u);
  EXPECT_EQ(n.value().leap_seconds, 18);
  EXPECT_TRUE(n.value().klobuchar.valid);
  EXPECT_DOUBLE_EQ(n.value().eph[0].omega_dot, -8.025337441550e-09);
  EXPECT_DOUBLE_EQ(n.value().glo[0].r_e.x(), 1.23456789e7);
  EXPECT_EQ(n.value().glo[0].freq_num, 5);
  // Truncated inside a record.
  auto t = ParseRinexNav(h + g.substr(0, g.size() - 40), "cut.nav");
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().line, 13);
  // Malformed number.
  std::string bad = h + g;
  bad[bad.find("5.154801397320D+03")] = 'Q';
  t = ParseRinexNav(bad, "bad.nav");
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().line, 8);
}

}  // namespace
}  // namespace dgpos::io
