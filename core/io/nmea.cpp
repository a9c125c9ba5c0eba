// NMEA 0183 reader: GGA (position, quality), GST (accuracy), ZDA / RMC (date).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/input_file.h"
#include "io/rtk.h"
#include "io/time_base.h"

namespace umf::io {
namespace {

std::vector<std::string> fieldsOf(const std::string& sentence) {
  const auto star = sentence.rfind('*');
  const std::string body =
      sentence.substr(1, star == std::string::npos ? std::string::npos : star - 1);
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(body);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!body.empty() && body.back() == ',') fields.emplace_back();
  return fields;
}

double toNumber(const std::string& s) {
  if (s.empty()) return NAN;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end == s.c_str() ? NAN : v;
}

// ddmm.mmmm / dddmm.mmmm with hemisphere letter to signed degrees; NaN when malformed.
double toDegrees(const std::string& value, const std::string& hemisphere) {
  const double raw = toNumber(value);
  if (!std::isfinite(raw) || raw < 0) return NAN;
  const double degrees = std::floor(raw / 100.0);
  const double minutes = raw - 100.0 * degrees;
  if (minutes >= 60.0) return NAN;
  const double result = degrees + minutes / 60.0;
  if (hemisphere == "S" || hemisphere == "W") return -result;
  return (hemisphere == "N" || hemisphere == "E") ? result : NAN;
}

// hhmmss.sss to seconds of the day; NaN for an impossible time (25:00, 12:61, ...).
double toSecondsOfDay(const std::string& s) {
  const double raw = toNumber(s);
  if (!std::isfinite(raw) || raw < 0 || raw >= 240000.0) return NAN;
  const int hh = int(raw / 10000), mm = int(raw / 100) % 100;
  const double ss = raw - hh * 10000 - mm * 100;
  if (hh > 23 || mm > 59 || ss >= 61.0) return NAN;  // 60.x: a leap second
  return hh * 3600.0 + mm * 60.0 + ss;
}

// Digits only, as an integer; -1 otherwise (std::stoi would throw).
int toDigits(const std::string& s) {
  if (s.empty() || s.size() > 9 || !std::all_of(s.begin(), s.end(), ::isdigit)) return -1;
  return std::atoi(s.c_str());
}

bool plausibleDate(int year, int month, int day) {
  return year >= 1980 && year <= 2200 && month >= 1 && month <= 12 && day >= 1 && day <= 31;
}

struct PendingFix {
  double seconds_of_day;
  RtkSample sample;
  std::string time_key;
};

}  // namespace

Expected<RtkReadResult> readNmea(const std::string& path, const RtkSigmaTable& table) {
  if (auto file = checkInputFile(path); !file) return tl::unexpected(file.error());
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::CannotOpen, "cannot open for reading", path);
  LineReader reader(in);
  RtkReadResult result;
  int bad_dates = 0;
  std::vector<PendingFix> fixes;
  std::map<std::string, std::pair<double, double>> gst;  // time -> (sigma_h, sigma_v)
  double day_start = NAN;
  std::string line;
  while (reader.next(line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.pop_back();
    const auto dollar = line.find('$');
    if (dollar == std::string::npos) continue;
    line = line.substr(dollar);
    if (line.size() < 7) continue;
    if (!nmeaChecksumOk(line)) {
      ++result.bad_checksums;
      continue;
    }
    const auto f = fieldsOf(line);
    if (f.empty()) {  // "$*00": a valid checksum over nothing (found by fuzz_nmea)
      ++result.bad_checksums;
      continue;
    }
    const std::string type = f[0].size() >= 5 ? f[0].substr(f[0].size() - 3) : f[0];
    if (type == "GGA" && f.size() >= 12) {
      PendingFix fix;
      fix.time_key = f[1];
      fix.seconds_of_day = toSecondsOfDay(f[1]);
      const int quality = toDigits(f[6]);
      fix.sample.fix = quality < 0 ? FixType::Invalid : FixType(std::min(quality, 255));
      const double geoid_separation = std::isfinite(toNumber(f[11])) ? toNumber(f[11]) : 0.0;
      fix.sample.position = {toDegrees(f[2], f[3]), toDegrees(f[4], f[5]),
                             toNumber(f[9]) + geoid_separation};
      fixes.push_back(fix);
    } else if (type == "GST" && f.size() >= 9) {
      const double lat = toNumber(f[6]), lon = toNumber(f[7]), alt = toNumber(f[8]);
      if (std::isfinite(lat) && std::isfinite(lon) && std::isfinite(alt))
        gst[f[1]] = {std::sqrt(0.5 * (lat * lat + lon * lon)), alt};
    } else if (type == "ZDA" && f.size() >= 5 && std::isnan(day_start)) {
      const int dd = toDigits(f[2]), mo = toDigits(f[3]), yyyy = toDigits(f[4]);
      if (plausibleDate(yyyy, mo, dd))
        day_start = unixOfDate(yyyy, mo, dd);
      else
        ++bad_dates;
    } else if (type == "RMC" && f.size() >= 10 && std::isnan(day_start)) {
      const int ddmmyy = f[9].size() == 6 ? toDigits(f[9]) : -1;
      const int dd = ddmmyy / 10000, mo = ddmmyy / 100 % 100, yy = ddmmyy % 100;
      if (ddmmyy >= 0 && plausibleDate(2000 + yy, mo, dd))
        day_start = unixOfDate(2000 + yy, mo, dd);
      else if (!f[9].empty())
        ++bad_dates;
    }
  }
  if (reader.tooLong()) return tl::unexpected(reader.tooLongError(path));
  if (bad_dates)
    result.warnings.push_back(path + ": " + std::to_string(bad_dates) +
                              " ZDA / RMC sentences with an impossible date ignored");
  if (std::isnan(day_start)) {
    day_start = 0.0;
    result.time_base.kind = TimeBaseKind::UtcSecondsOfDay;
    result.time_base_assumed = path +
                               ": no ZDA or RMC date; times are seconds of the UTC day (declare "
                               "\"rtk_date\" in session.json for GPS time in the LAS)";
  }
  double day_offset = 0.0, previous = -1.0;
  int without_gst = 0;
  for (auto& fix : fixes) {
    // Midnight: the clock wraps from the day's last hour into the next day's first hour. A
    // glitching epoch elsewhere must not add a day to every later fix.
    if (previous >= 82800.0 && fix.seconds_of_day < 3600.0) day_offset += 86400.0;
    if (std::isfinite(fix.seconds_of_day)) previous = fix.seconds_of_day;
    RtkSample s = fix.sample;
    s.t_s = day_start + day_offset + fix.seconds_of_day;
    if (auto it = gst.find(fix.time_key); it != gst.end()) {
      s.sigma_h_m = it->second.first, s.sigma_v_m = it->second.second;
    } else {
      table.apply(s);
      ++without_gst;
    }
    if (!admitRtkSample(s, result)) continue;
    // The same epoch twice (two talkers, GP and GN) is one fix, not a glitch.
    if (!result.samples.empty() && s.t_s == result.samples.back().t_s) continue;
    result.samples.push_back(s);
  }
  dropTimeGlitches(result);
  if (result.bad_checksums)
    result.warnings.push_back(path + ": " + std::to_string(result.bad_checksums) +
                              " sentences with a bad checksum skipped");
  warnRtkDrops(path, result);
  if (without_gst)
    result.warnings.push_back(path + ": " + std::to_string(without_gst) +
                              " fixes without GST, sigma from the fix-type table");
  return result;
}

}  // namespace umf::io
