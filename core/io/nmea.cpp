// NMEA 0183 reader: GGA (position, quality), GST (accuracy), ZDA / RMC (date).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "io/rtk.h"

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

// ddmm.mmmm / dddmm.mmmm with hemisphere letter to signed degrees.
double toDegrees(const std::string& value, const std::string& hemisphere) {
  const double raw = toNumber(value);
  if (!std::isfinite(raw)) return NAN;
  const double degrees = std::floor(raw / 100.0);
  const double result = degrees + (raw - 100.0 * degrees) / 60.0;
  return (hemisphere == "S" || hemisphere == "W") ? -result : result;
}

// hhmmss.sss to seconds of the day.
double toSecondsOfDay(const std::string& s) {
  const double raw = toNumber(s);
  if (!std::isfinite(raw)) return NAN;
  const int hh = int(raw / 10000), mm = int(raw / 100) % 100;
  return hh * 3600.0 + mm * 60.0 + (raw - hh * 10000 - mm * 100);
}

double unixDay(int year, int month, int day) {
  std::tm t{};
  t.tm_year = year - 1900, t.tm_mon = month - 1, t.tm_mday = day;
  return double(timegm(&t));
}

struct PendingFix {
  double seconds_of_day;
  RtkSample sample;
  std::string time_key;
};

}  // namespace

Expected<RtkReadResult> readNmea(const std::string& path, const RtkSigmaTable& table) {
  if (!std::filesystem::exists(path)) return fail(ErrorCode::FileNotFound, "no such file", path);
  std::ifstream in(path);
  if (!in) return fail(ErrorCode::CannotOpen, "cannot open for reading", path);
  RtkReadResult result;
  std::vector<PendingFix> fixes;
  std::map<std::string, std::pair<double, double>> gst;  // time -> (sigma_h, sigma_v)
  double day_start = NAN;
  std::string line;
  while (std::getline(in, line)) {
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
    const std::string type = f[0].size() >= 5 ? f[0].substr(f[0].size() - 3) : f[0];
    if (type == "GGA" && f.size() >= 12) {
      PendingFix fix;
      fix.time_key = f[1];
      fix.seconds_of_day = toSecondsOfDay(f[1]);
      fix.sample.fix = FixType(std::atoi(f[6].c_str()));
      const double geoid_separation = std::isfinite(toNumber(f[11])) ? toNumber(f[11]) : 0.0;
      fix.sample.position = {toDegrees(f[2], f[3]), toDegrees(f[4], f[5]),
                             toNumber(f[9]) + geoid_separation};
      fixes.push_back(fix);
    } else if (type == "GST" && f.size() >= 9) {
      const double lat = toNumber(f[6]), lon = toNumber(f[7]), alt = toNumber(f[8]);
      if (std::isfinite(lat) && std::isfinite(lon) && std::isfinite(alt))
        gst[f[1]] = {std::sqrt(0.5 * (lat * lat + lon * lon)), alt};
    } else if (type == "ZDA" && f.size() >= 5 && std::isnan(day_start)) {
      if (!f[2].empty() && !f[3].empty() && !f[4].empty())
        day_start =
            unixDay(std::atoi(f[4].c_str()), std::atoi(f[3].c_str()), std::atoi(f[2].c_str()));
    } else if (type == "RMC" && f.size() >= 10 && std::isnan(day_start) && f[9].size() == 6) {
      const int dd = std::stoi(f[9].substr(0, 2)), mo = std::stoi(f[9].substr(2, 2));
      const int yy = std::stoi(f[9].substr(4, 2));
      day_start = unixDay(2000 + yy, mo, dd);
    }
  }
  if (std::isnan(day_start)) {
    day_start = 0.0;
    result.warnings.push_back(path + ": no ZDA or RMC date; times are seconds of the UTC day");
  }
  double day_offset = 0.0, previous = -1.0;
  int without_gst = 0;
  for (auto& fix : fixes) {
    if (previous >= 0 && fix.seconds_of_day + 43200.0 < previous)
      day_offset += 86400.0;  // midnight
    previous = fix.seconds_of_day;
    RtkSample s = fix.sample;
    s.t_s = day_start + day_offset + fix.seconds_of_day;
    if (auto it = gst.find(fix.time_key); it != gst.end()) {
      s.sigma_h_m = it->second.first, s.sigma_v_m = it->second.second;
    } else {
      table.apply(s);
      ++without_gst;
    }
    const bool finite = std::isfinite(s.t_s) && std::isfinite(s.position.lat_deg) &&
                        std::isfinite(s.position.lon_deg) && std::isfinite(s.position.alt_m);
    if (s.fix == FixType::Invalid || !finite) {
      ++result.dropped_invalid;
      continue;
    }
    if (!result.samples.empty() && s.t_s <= result.samples.back().t_s) continue;  // repeated epoch
    result.samples.push_back(s);
  }
  if (result.bad_checksums)
    result.warnings.push_back(path + ": " + std::to_string(result.bad_checksums) +
                              " sentences with a bad checksum skipped");
  if (result.dropped_invalid)
    result.warnings.push_back(path + ": " + std::to_string(result.dropped_invalid) +
                              " GGA fixes without a valid position dropped");
  if (without_gst)
    result.warnings.push_back(path + ": " + std::to_string(without_gst) +
                              " fixes without GST, sigma from the fix-type table");
  return result;
}

}  // namespace umf::io
