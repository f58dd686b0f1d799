#include "dgpos/core/time.hpp"

#include <gtest/gtest.h>

namespace dgpos {
namespace {

TEST(GpsTime, WeekSowRoundTrip) {
  const GpsTime t = GpsTime::FromWeekSow(2374, 243261.729003);
  EXPECT_EQ(t.Week(), 2374);
  EXPECT_NEAR(t.Sow(), 243261.729003, 1e-9);
  EXPECT_EQ(t.ns % 1000, 0);  // exact microseconds survive
  EXPECT_EQ(GpsTime::FromWeekSow(0, 0.0).ns, 0);
  EXPECT_EQ(GpsTime::FromWeekSow(1, 0.0).ns, kSecPerWeek * kNsPerSec);
}

TEST(GpsTime, NegativeAndBoundary) {
  const GpsTime t{-1};
  EXPECT_EQ(t.Week(), -1);
  EXPECT_NEAR(t.Sow(), 604800.0 - 1e-9, 1e-9);
  const GpsTime e = GpsTime::FromWeekSow(1590, 604799.999999999);
  EXPECT_EQ(e.Week(), 1590);
}

// Known epochs: GPS week 1590 started 2010-06-27 00:00:00 GPST (Sunday); the RINEX GEONET file
// starts 2005-04-02 00:00:00 GPST = week 1316, sow 518400 (Saturday 00:00).
TEST(GpsTime, CalendarKnownEpochs) {
  const GpsTime w1590 = FromGpsCalendar({2010, 6, 27, 0, 0, 0.0});
  EXPECT_EQ(w1590.Week(), 1590);
  EXPECT_DOUBLE_EQ(w1590.Sow(), 0.0);
  const GpsTime g = FromGpsCalendar({2005, 4, 2, 0, 0, 0.0});
  EXPECT_EQ(g.Week(), 1316);
  EXPECT_DOUBLE_EQ(g.Sow(), 518400.0);
  const CalendarTime c = ToGpsCalendar(GpsTime::FromWeekSow(2374, 243258.499));
  EXPECT_EQ(c.year, 2025);
  EXPECT_EQ(c.month, 7);
  EXPECT_EQ(c.day, 8);
  EXPECT_EQ(c.hour, 19);
  EXPECT_EQ(c.minute, 34);
  EXPECT_NEAR(c.second, 18.499, 1e-9);
}

TEST(GpsTime, LeapSeconds) {
  EXPECT_EQ(LeapSecondsAtUtc({1980, 1, 6, 0, 0, 0}), 0);
  EXPECT_EQ(LeapSecondsAtUtc({2005, 4, 2, 0, 0, 0}), 13);
  EXPECT_EQ(LeapSecondsAtUtc({2010, 7, 1, 0, 0, 0}), 15);  // brdc1820.10n header: 15
  EXPECT_EQ(LeapSecondsAtUtc({2016, 12, 31, 23, 59, 59}), 17);
  EXPECT_EQ(LeapSecondsAtUtc({2017, 1, 1, 0, 0, 0}), 18);
  EXPECT_EQ(LeapSecondsAtUtc({2026, 12, 14, 0, 0, 0}), 18);
  // UTC 2010-07-01 12:00:00 = GPST 12:00:15.
  const GpsTime t = FromUtc({2010, 7, 1, 12, 0, 0.0});
  const CalendarTime g = ToGpsCalendar(t);
  EXPECT_EQ(g.hour, 12);
  EXPECT_EQ(g.minute, 0);
  EXPECT_NEAR(g.second, 15.0, 1e-12);
  const CalendarTime u = ToUtc(t);
  EXPECT_EQ(u.hour, 12);
  EXPECT_NEAR(u.second, 0.0, 1e-12);
}

TEST(GpsTime, Format) {
  EXPECT_EQ(FormatGpsCalendar(FromGpsCalendar({2025, 7, 8, 19, 34, 18.499})), "2025/07/08 19:34:18.499");
  // Rounds at the printed resolution across a minute boundary.
  EXPECT_EQ(FormatGpsCalendar(FromGpsCalendar({2025, 7, 8, 19, 34, 59.9996})), "2025/07/08 19:35:00.000");
}

TEST(GpsTime, SecondsBetweenIsExact) {
  const GpsTime a = GpsTime::FromWeekSow(1590, 100.0), b = GpsTime::FromWeekSow(1590, 100.01);
  EXPECT_EQ(b - a, 10'000'000);
  EXPECT_DOUBLE_EQ(SecondsBetween(b, a), 0.01);
}

}  // namespace
}  // namespace dgpos
