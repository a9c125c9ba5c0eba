#include "io/rtk.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace umf::io {
namespace {

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  const auto first = s.find_first_not_of(" \t");
  return first == std::string::npos ? std::string() : s.substr(first);
}

bool parseDouble(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0';
}

bool finite(const RtkSample& s) {
  return std::isfinite(s.t_s) && std::isfinite(s.position.lat_deg) &&
         std::isfinite(s.position.lon_deg) && std::isfinite(s.position.alt_m) &&
         std::isfinite(s.sigma_h_m) && std::isfinite(s.sigma_v_m);
}

Expected<void> checkIncreasing(const std::vector<RtkSample>& samples, const std::string& path) {
  for (size_t i = 1; i < samples.size(); ++i)
    if (samples[i].t_s <= samples[i - 1].t_s) {
      char buffer[96];
      std::snprintf(buffer, sizeof buffer, "RTK time %.3f is not after the previous %.3f",
                    samples[i].t_s, samples[i - 1].t_s);
      return fail(ErrorCode::NonIncreasingTime, buffer, path);
    }
  return {};
}

}  // namespace

void RtkSigmaTable::apply(RtkSample& s) const {
  s.sigma_reported = false;
  switch (s.fix) {
    case FixType::RtkFixed:
      s.sigma_h_m = fixed_h_m, s.sigma_v_m = fixed_v_m;
      break;
    case FixType::RtkFloat:
      s.sigma_h_m = float_h_m, s.sigma_v_m = float_v_m;
      break;
    case FixType::Dgnss:
      s.sigma_h_m = dgnss_h_m, s.sigma_v_m = dgnss_v_m;
      break;
    default:
      s.sigma_h_m = single_h_m, s.sigma_v_m = single_v_m;
      break;
  }
}

Expected<RtkReadResult> readRtkCsv(const std::string& path,
                                   const std::optional<Geodetic>& enu_origin,
                                   const RtkSigmaTable& table) {
  if (!std::filesystem::exists(path)) return fail(ErrorCode::FileNotFound, "no such file", path);
  std::ifstream in(path);
  if (!in) return fail(ErrorCode::CannotOpen, "cannot open for reading", path);
  std::string line;
  if (!std::getline(in, line))
    return fail(ErrorCode::BadHeader, "empty file: no header row", path, 1);
  std::map<std::string, size_t> column;
  const auto names = split(trim(line), ',');
  for (size_t k = 0; k < names.size(); ++k) column[trim(names[k])] = k;
  const bool geodetic = column.count("lat") && column.count("lon") && column.count("alt");
  const bool local = column.count("e") && column.count("n") && column.count("u");
  if (!column.count("t")) return fail(ErrorCode::BadHeader, "no 't' column", path, 1);
  if (!geodetic && !local)
    return fail(ErrorCode::BadHeader, "needs lat,lon,alt or e,n,u columns", path, 1);
  if (!geodetic && !enu_origin)
    return fail(ErrorCode::BadHeader, "e,n,u columns need session.json's enu_origin", path, 1);
  const bool has_sigma = column.count("sigma_h") && column.count("sigma_v");
  std::optional<EnuFrame> frame;
  if (!geodetic) frame.emplace(*enu_origin);
  RtkReadResult result;
  int64_t line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    const auto cells = split(line, ',');
    auto number = [&](const std::string& name, double& value) -> Expected<void> {
      const size_t k = column.at(name);
      if (k >= cells.size())
        return fail(ErrorCode::BadValue, "row has no '" + name + "' value", path, line_number);
      const std::string cell = trim(cells[k]);
      if (!parseDouble(cell, value))
        return fail(ErrorCode::BadValue, "'" + name + "' value '" + cell + "' is not a number",
                    path, line_number);
      return {};
    };
    RtkSample s;
    double a = 0, b = 0, c = 0, fix = 4;
    for (auto r : {number("t", s.t_s), number(geodetic ? "lat" : "e", a),
                   number(geodetic ? "lon" : "n", b), number(geodetic ? "alt" : "u", c)})
      if (!r) return tl::unexpected(r.error());
    if (column.count("fix"))
      if (auto r = number("fix", fix); !r) return tl::unexpected(r.error());
    s.fix = FixType(int(fix));
    if (geodetic)
      s.position = {a, b, c};
    else
      s.position = frame->toGeodetic({a, b, c});
    if (has_sigma) {
      if (auto r = number("sigma_h", s.sigma_h_m); !r) return tl::unexpected(r.error());
      if (auto r = number("sigma_v", s.sigma_v_m); !r) return tl::unexpected(r.error());
    } else {
      table.apply(s);
    }
    if (s.fix == FixType::Invalid || !finite(s)) {
      ++result.dropped_invalid;
      continue;
    }
    result.samples.push_back(s);
  }
  if (auto ok = checkIncreasing(result.samples, path); !ok) return tl::unexpected(ok.error());
  if (result.dropped_invalid)
    result.warnings.push_back(path + ": " + std::to_string(result.dropped_invalid) +
                              " rows without a valid fix dropped");
  if (!has_sigma)
    result.warnings.push_back(path + ": no sigma_h/sigma_v columns, sigma from the fix-type table");
  return result;
}

Expected<void> writeRtkCsv(const std::string& path, const std::vector<RtkSample>& samples) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (!file) return fail(ErrorCode::WriteFailed, "cannot open for writing", path);
  std::fprintf(file, "t,lat,lon,alt,sigma_h,sigma_v,fix\n");
  for (const auto& s : samples)
    std::fprintf(file, "%.3f,%.10f,%.10f,%.4f,%.4f,%.4f,%d\n", s.t_s, s.position.lat_deg,
                 s.position.lon_deg, s.position.alt_m, s.sigma_h_m, s.sigma_v_m, int(s.fix));
  const bool ok = std::fflush(file) == 0 && !std::ferror(file);
  std::fclose(file);
  if (!ok) return fail(ErrorCode::WriteFailed, "write error (disk full?)", path);
  return {};
}

bool nmeaChecksumOk(const std::string& sentence) {
  const auto star = sentence.rfind('*');
  if (sentence.empty() || sentence[0] != '$' || star == std::string::npos ||
      star + 3 > sentence.size())
    return false;
  uint8_t sum = 0;
  for (size_t i = 1; i < star; ++i) sum ^= uint8_t(sentence[i]);
  unsigned expected = 0;
  if (std::sscanf(sentence.c_str() + star + 1, "%2x", &expected) != 1) return false;
  return sum == expected;
}

}  // namespace umf::io
