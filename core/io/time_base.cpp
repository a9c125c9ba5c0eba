#include "io/time_base.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace umf::io {
namespace {

constexpr double kGpsEpochUnix = 315964800.0;  // 1980-01-06T00:00:00Z
constexpr double kWeek = 604800.0;

bool isLeapYear(int year) {
  return (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
}

// Leap years in [1, year].
long leapYearsThrough(int year) {
  return year / 4 - year / 100 + year / 400;
}

}  // namespace

double unixOfDate(int year, int month, int day) {
  // By arithmetic, not timegm(): the LAS export converts every point's time, and timegm()
  // consults the time zone each call (three quarters of the export's time, measured).
  static const int kDaysBeforeMonth[12] = {0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334};
  const int m = std::clamp(month, 1, 12);
  const long days = 365L * (year - 1970) + (leapYearsThrough(year - 1) - leapYearsThrough(1969)) +
                    kDaysBeforeMonth[m - 1] + (m > 2 && isLeapYear(year)) + (day - 1);
  return 86400.0 * double(days);
}

const char* timeBaseName(TimeBaseKind kind) {
  switch (kind) {
    case TimeBaseKind::UnixUtc:
      return "unix_utc";
    case TimeBaseKind::GpsSeconds:
      return "gps";
    case TimeBaseKind::GpsSecondsOfWeek:
      return "gps_week";
    case TimeBaseKind::UtcSecondsOfDay:
      return "utc_day";
  }
  return "unix_utc";
}

Expected<TimeBaseKind> timeBaseFromName(const std::string& name) {
  for (auto kind : {TimeBaseKind::UnixUtc, TimeBaseKind::GpsSeconds, TimeBaseKind::GpsSecondsOfWeek,
                    TimeBaseKind::UtcSecondsOfDay})
    if (name == timeBaseName(kind)) return kind;
  return fail(ErrorCode::BadValue,
              "'" + name + "' is not a time base (unix_utc, gps, gps_week or utc_day)");
}

int gpsLeapSeconds(double unix_utc_s) {
  // The UTC dates from which GPS - UTC grew by one second (IERS Bulletin C), 1981 to 2017.
  static const int kSteps[][3] = {
      {1981, 7, 1}, {1982, 7, 1}, {1983, 7, 1}, {1985, 7, 1}, {1988, 1, 1}, {1990, 1, 1},
      {1991, 1, 1}, {1992, 7, 1}, {1993, 7, 1}, {1994, 7, 1}, {1996, 1, 1}, {1997, 7, 1},
      {1999, 1, 1}, {2006, 1, 1}, {2009, 1, 1}, {2012, 7, 1}, {2015, 7, 1}, {2017, 1, 1}};
  static const std::vector<double> kStepsUnix = [] {
    std::vector<double> out;
    for (const auto& step : kSteps) out.push_back(unixOfDate(step[0], step[1], step[2]));
    return out;
  }();
  return int(std::upper_bound(kStepsUnix.begin(), kStepsUnix.end(), unix_utc_s) -
             kStepsUnix.begin());
}

GpsTime toGpsTime(const TimeBase& base, double t_s) {
  GpsTime out;
  auto fromUnix = [&](double unix_s) {
    out.absolute = out.of_week = true;
    out.gps_s = unix_s - kGpsEpochUnix + gpsLeapSeconds(unix_s);
  };
  switch (base.kind) {
    case TimeBaseKind::UnixUtc:
      fromUnix(t_s);
      break;
    case TimeBaseKind::GpsSeconds:
      out.absolute = out.of_week = true;
      out.gps_s = t_s;
      break;
    case TimeBaseKind::GpsSecondsOfWeek:
      out.of_week = true;
      out.seconds_of_week = t_s;
      if (base.gps_week >= 0) out.absolute = true, out.gps_s = base.gps_week * kWeek + t_s;
      break;
    case TimeBaseKind::UtcSecondsOfDay:
      if (base.hasDate()) fromUnix(unixOfDate(base.year, base.month, base.day) + t_s);
      break;
  }
  if (out.absolute) out.seconds_of_week = out.gps_s - std::floor(out.gps_s / kWeek) * kWeek;
  return out;
}

TimeBase detectCsvTimeBase(double first_t_s, std::string& warning) {
  TimeBase base;
  if (first_t_s >= 0 && first_t_s < kWeek) {
    base.kind = TimeBaseKind::GpsSecondsOfWeek;
    warning =
        "RTK times under one week: taken as GPS seconds of the week (week unknown, the LAS "
        "carries GPS week time); declare \"rtk_time_base\" in session.json to be sure";
  }
  return base;
}

}  // namespace umf::io
