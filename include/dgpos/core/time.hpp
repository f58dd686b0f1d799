#pragma once
/// @file
/// GPS time tags as integers. Inside dgpos every epoch is a `GpsTime`: int64 nanoseconds since
/// the GPS epoch 1980-01-06 00:00:00 GPST. Week + seconds-of-week and UTC appear only at I/O.
/// Durations are int64 ns too; doubles only for a step dt, never accumulated.
#include <cstdint>
#include <string>

namespace dgpos {

/// Nanoseconds per second.
inline constexpr int64_t kNsPerSec = 1'000'000'000;
/// Seconds in one GPS week.
inline constexpr int64_t kSecPerWeek = 604'800;

/// A GPS-time epoch: nanoseconds since 1980-01-06 00:00:00 GPST (no leap seconds in GPST).
struct GpsTime {
  int64_t ns = 0;

  static constexpr GpsTime FromNs(int64_t n) { return GpsTime{n}; }
  /// From GPS week and seconds of week [s]. The seconds are rounded to the nearest ns.
  static GpsTime FromWeekSow(int week, double sow_s);
  /// From seconds since the GPS epoch [s], rounded to the nearest ns.
  static GpsTime FromSeconds(double s);

  /// GPS week number (full, not modulo 1024).
  int Week() const;
  /// Seconds of week [s] in [0, 604800).
  double Sow() const;
  /// Seconds since the GPS epoch [s] (loses sub-µs precision beyond ~100 years; for output only).
  double Seconds() const { return static_cast<double>(ns) * 1e-9; }

  friend constexpr bool operator<(GpsTime a, GpsTime b) { return a.ns < b.ns; }
  friend constexpr bool operator>(GpsTime a, GpsTime b) { return a.ns > b.ns; }
  friend constexpr bool operator<=(GpsTime a, GpsTime b) { return a.ns <= b.ns; }
  friend constexpr bool operator>=(GpsTime a, GpsTime b) { return a.ns >= b.ns; }
  friend constexpr bool operator==(GpsTime a, GpsTime b) { return a.ns == b.ns; }
  friend constexpr bool operator!=(GpsTime a, GpsTime b) { return a.ns != b.ns; }
  friend constexpr GpsTime operator+(GpsTime a, int64_t d_ns) { return GpsTime{a.ns + d_ns}; }
  friend constexpr GpsTime operator-(GpsTime a, int64_t d_ns) { return GpsTime{a.ns - d_ns}; }
  /// Difference a - b in ns.
  friend constexpr int64_t operator-(GpsTime a, GpsTime b) { return a.ns - b.ns; }
};

/// Difference a - b in seconds (exact to 1 ns for spans below ~100 days).
inline double SecondsBetween(GpsTime a, GpsTime b) { return static_cast<double>(a.ns - b.ns) * 1e-9; }
/// Seconds [s] -> ns, rounded to nearest.
int64_t SecondsToNs(double s);

/// Calendar date-time (civil, proleptic Gregorian). `second` may hold fractions.
struct CalendarTime {
  int year = 1980, month = 1, day = 6, hour = 0, minute = 0;
  double second = 0.0;
};

/// GPST calendar date-time -> GpsTime (no leap seconds: the calendar is read in the GPS scale,
/// as RINEX observation epochs and RTKLIB "GPST" .pos files are).
GpsTime FromGpsCalendar(const CalendarTime& c);
/// GpsTime -> calendar in the GPS scale.
CalendarTime ToGpsCalendar(GpsTime t);

/// GPS - UTC leap seconds [s] in force at the UTC instant `utc` (table from IERS Bulletin C,
/// 1981-07-01 .. 2017-01-01 = 18 s; valid until a new leap second is announced).
int LeapSecondsAtUtc(const CalendarTime& utc);
/// UTC calendar -> GpsTime (adds the leap seconds in force).
GpsTime FromUtc(const CalendarTime& utc);
/// GpsTime -> UTC calendar.
CalendarTime ToUtc(GpsTime t);

/// "YYYY/MM/DD hh:mm:ss.sss" in the GPS scale (RTKLIB style), `decimals` digits of seconds.
std::string FormatGpsCalendar(GpsTime t, int decimals = 3);

}  // namespace dgpos
