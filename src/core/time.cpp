#include "dgpos/core/time.hpp"

#include <cmath>
#include <cstdio>

namespace dgpos {
namespace {
// Days from 1970-01-01 to civil date y-m-d (H. Hinnant's days_from_civil algorithm).
int64_t DaysFromCivil(int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<int64_t>(doe) - 719468;
}
void CivilFromDays(int64_t z, int* y, int* m, int* d) {
  z += 719468;
  const int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const int64_t yy = static_cast<int64_t>(yoe) + era * 400;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  *d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  *m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  *y = static_cast<int>(yy + (*m <= 2));
}
constexpr int64_t kGpsEpochDaysFrom1970 = 3657;  // 1980-01-06

// UTC dates (y, m, d) from which GPS-UTC takes the value `leap`.
struct Leap { int y, m, d, leap; };
constexpr Leap kLeaps[] = {
    {1981, 7, 1, 1},  {1982, 7, 1, 2},  {1983, 7, 1, 3},  {1985, 7, 1, 4},  {1988, 1, 1, 5},
    {1990, 1, 1, 6},  {1991, 1, 1, 7},  {1992, 7, 1, 8},  {1993, 7, 1, 9},  {1994, 7, 1, 10},
    {1996, 1, 1, 11}, {1997, 7, 1, 12}, {1999, 1, 1, 13}, {2006, 1, 1, 14}, {2009, 1, 1, 15},
    {2012, 7, 1, 16}, {2015, 7, 1, 17}, {2017, 1, 1, 18}};

int64_t CalendarToNsSince1980(const CalendarTime& c) {
  const int64_t days = DaysFromCivil(c.year, static_cast<unsigned>(c.month), static_cast<unsigned>(c.day)) -
                       kGpsEpochDaysFrom1970;
  const int64_t whole = days * 86400 + c.hour * 3600 + c.minute * 60;
  return whole * kNsPerSec + SecondsToNs(c.second);
}
CalendarTime NsSince1980ToCalendar(int64_t ns) {
  int64_t sec = ns >= 0 ? ns / kNsPerSec : -((-ns + kNsPerSec - 1) / kNsPerSec);
  const int64_t frac_ns = ns - sec * kNsPerSec;
  int64_t days = sec >= 0 ? sec / 86400 : -((-sec + 86399) / 86400);
  int64_t sod = sec - days * 86400;
  CalendarTime c;
  CivilFromDays(days + kGpsEpochDaysFrom1970, &c.year, &c.month, &c.day);
  c.hour = static_cast<int>(sod / 3600);
  c.minute = static_cast<int>((sod % 3600) / 60);
  c.second = static_cast<double>(sod % 60) + static_cast<double>(frac_ns) * 1e-9;
  return c;
}
}  // namespace

int64_t SecondsToNs(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

GpsTime GpsTime::FromWeekSow(int week, double sow_s) {
  // Split the seconds so that large sow keep full ns resolution.
  const double whole = std::floor(sow_s);
  const int64_t frac = SecondsToNs(sow_s - whole);
  return GpsTime{(static_cast<int64_t>(week) * kSecPerWeek + static_cast<int64_t>(whole)) * kNsPerSec + frac};
}
GpsTime GpsTime::FromSeconds(double s) {
  const double whole = std::floor(s);
  return GpsTime{static_cast<int64_t>(whole) * kNsPerSec + SecondsToNs(s - whole)};
}
int GpsTime::Week() const {
  const int64_t w_ns = kSecPerWeek * kNsPerSec;
  return static_cast<int>(ns >= 0 ? ns / w_ns : -((-ns + w_ns - 1) / w_ns));
}
double GpsTime::Sow() const {
  const int64_t w_ns = kSecPerWeek * kNsPerSec;
  const int64_t rem = ns - static_cast<int64_t>(Week()) * w_ns;
  return static_cast<double>(rem / kNsPerSec) + static_cast<double>(rem % kNsPerSec) * 1e-9;
}

GpsTime FromGpsCalendar(const CalendarTime& c) { return GpsTime{CalendarToNsSince1980(c)}; }
CalendarTime ToGpsCalendar(GpsTime t) { return NsSince1980ToCalendar(t.ns); }

int LeapSecondsAtUtc(const CalendarTime& utc) {
  int leap = 0;
  for (const Leap& l : kLeaps) {
    if (utc.year > l.y || (utc.year == l.y && (utc.month > l.m || (utc.month == l.m && utc.day >= l.d))))
      leap = l.leap;
  }
  return leap;
}
GpsTime FromUtc(const CalendarTime& utc) {
  return GpsTime{CalendarToNsSince1980(utc) + static_cast<int64_t>(LeapSecondsAtUtc(utc)) * kNsPerSec};
}
CalendarTime ToUtc(GpsTime t) {
  // Find the leap count whose UTC date matches the result (iterate once for the boundary).
  CalendarTime c = NsSince1980ToCalendar(t.ns);
  int leap = LeapSecondsAtUtc(c);
  for (int i = 0; i < 2; ++i) {
    c = NsSince1980ToCalendar(t.ns - static_cast<int64_t>(leap) * kNsPerSec);
    leap = LeapSecondsAtUtc(c);
  }
  return NsSince1980ToCalendar(t.ns - static_cast<int64_t>(leap) * kNsPerSec);
}

std::string FormatGpsCalendar(GpsTime t, int decimals) {
  // Round at the requested resolution first so that 59.9996 s prints as the next minute.
  int64_t unit = kNsPerSec;
  for (int i = 0; i < decimals; ++i) unit /= 10;
  const int64_t r = (t.ns >= 0 ? (t.ns + unit / 2) / unit : -((-t.ns + unit / 2) / unit)) * unit;
  const CalendarTime c = ToGpsCalendar(GpsTime{r});
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d/%02d/%02d %02d:%02d:%0*.*f", c.year, c.month, c.day, c.hour, c.minute,
                decimals > 0 ? decimals + 3 : 2, decimals, c.second);
  return buf;
}

}  // namespace dgpos
