#pragma once
// The time base of an RTK clock, declared in session.json or detected from the data, and the
// conversion of its times to GPS time for the LAS point records. Receivers log Unix UTC, GPS
// seconds since 1980, GPS seconds of the week or UTC seconds of the day (NMEA without a date);
// treating them all as Unix UTC puts "adjusted standard GPS time" values of -1e9 in a LAS file.
#include <string>

#include "common/error.h"

namespace umf::io {

enum class TimeBaseKind {
  UnixUtc,           ///< seconds since 1970-01-01 UTC (ROS, NMEA with ZDA / RMC dates)
  GpsSeconds,        ///< seconds since the GPS epoch 1980-01-06, no leap seconds
  GpsSecondsOfWeek,  ///< seconds since the start of the GPS week (u-blox, Septentrio logs)
  UtcSecondsOfDay,   ///< seconds since 00:00 UTC (NMEA GGA without a date)
};

struct TimeBase {
  TimeBaseKind kind = TimeBaseKind::UnixUtc;
  int gps_week = -1;  ///< GpsSecondsOfWeek: the week number (full, not mod 1024); -1: unknown
  int year = 0, month = 0, day = 0;  ///< UtcSecondsOfDay: the date; 0: unknown
  bool declared = false;             ///< true: from session.json; false: detected from the data
  bool hasDate() const { return year > 0; }
};

/// "unix_utc", "gps", "gps_week", "utc_day" (the names session.json uses).
const char* timeBaseName(TimeBaseKind kind);
Expected<TimeBaseKind> timeBaseFromName(const std::string& name);

/// GPS - UTC in seconds at a Unix UTC time (leap seconds since 1980; 18 from 2017).
int gpsLeapSeconds(double unix_utc_s);
/// Unix seconds of 00:00 UTC on a date of the proleptic Gregorian calendar (year ≥ 1).
double unixOfDate(int year, int month, int day);

/// One RTK-clock time in GPS terms. `gps_s`: seconds since the GPS epoch, when the base pins
/// the absolute time; `seconds_of_week`: when at least the time in the GPS week is known.
struct GpsTime {
  bool absolute = false, of_week = false;
  double gps_s = 0.0, seconds_of_week = 0.0;
};
GpsTime toGpsTime(const TimeBase& base, double t_s);

/// What detection concludes from the times of a CSV log: under a week is taken as GPS seconds
/// of the week (week unknown), anything larger as Unix UTC. `warning` says what was assumed.
TimeBase detectCsvTimeBase(double first_t_s, std::string& warning);

}  // namespace umf::io
