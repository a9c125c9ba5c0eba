#include "io/rtk.h"

#include <cctype>
#include <cerrno>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/atomic_file.h"
#include "common/input_file.h"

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
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  // NaN / Inf are numbers here (the row is dropped and counted); 1e400 is not.
  return end != text.c_str() && *end == '\0' && !(errno == ERANGE && std::isinf(value));
}

bool finite(const RtkSample& s) {
  return std::isfinite(s.t_s) && std::isfinite(s.position.lat_deg) &&
         std::isfinite(s.position.lon_deg) && std::isfinite(s.position.alt_m) &&
         std::isfinite(s.sigma_h_m) && std::isfinite(s.sigma_v_m);
}

bool knownFix(FixType fix) {
  switch (fix) {
    case FixType::Invalid:
    case FixType::Single:
    case FixType::Dgnss:
    case FixType::RtkFixed:
    case FixType::RtkFloat:
      return true;
  }
  return false;
}

}  // namespace

bool admitRtkSample(RtkSample& s, RtkReadResult& result) {
  if (!knownFix(s.fix)) {
    ++result.dropped_unknown_fix;
    return false;
  }
  if (s.fix == FixType::Invalid || !finite(s)) {
    ++result.dropped_invalid;
    return false;
  }
  if (std::abs(s.position.lat_deg) > 90.0 || std::abs(s.position.lon_deg) > 180.0 ||
      std::abs(s.position.alt_m) > kMaxRtkHeightM) {
    ++result.dropped_out_of_range;
    return false;
  }
  if (s.sigma_h_m < kMinRtkSigmaM || s.sigma_v_m < kMinRtkSigmaM) {
    s.sigma_h_m = std::max(s.sigma_h_m, kMinRtkSigmaM);
    s.sigma_v_m = std::max(s.sigma_v_m, kMinRtkSigmaM);
    ++result.sigma_floored;
  }
  return true;
}

void warnRtkDrops(const std::string& path, RtkReadResult& result) {
  auto warn = [&](int count, const std::string& what) {
    if (count > 0) result.warnings.push_back(path + ": " + std::to_string(count) + " " + what);
  };
  warn(result.dropped_invalid, "fixes without a valid position (quality 0 or NaN) dropped");
  warn(result.dropped_unknown_fix,
       "fixes with a quality outside 1, 2, 4, 5 (dead reckoning, manual, simulator) dropped");
  warn(result.dropped_out_of_range,
       "fixes outside the Earth (|lat| > 90, |lon| > 180 or |h| > 10 km) dropped");
  warn(result.dropped_time_glitch, "epochs out of time order with their neighbours dropped");
  warn(result.sigma_floored, "sigmas below 5 mm raised to 5 mm");
}

void dropTimeGlitches(RtkReadResult& result) {
  auto& samples = result.samples;
  const size_t n = samples.size();
  if (n < 2) return;
  // Longest strictly increasing subsequence (patience sorting), then keep only its members.
  std::vector<size_t> tail_index, previous(n, SIZE_MAX);
  for (size_t i = 0; i < n; ++i) {
    auto it = std::lower_bound(tail_index.begin(), tail_index.end(), samples[i].t_s,
                               [&](size_t k, double t) { return samples[k].t_s < t; });
    if (it != tail_index.begin()) previous[i] = *std::prev(it);
    if (it == tail_index.end())
      tail_index.push_back(i);
    else
      *it = i;
  }
  std::vector<bool> keep(n, false);
  for (size_t k = tail_index.back(); k != SIZE_MAX; k = previous[k]) keep[k] = true;
  std::vector<RtkSample> kept;
  kept.reserve(tail_index.size());
  for (size_t i = 0; i < n; ++i)
    if (keep[i]) kept.push_back(samples[i]);
  result.dropped_time_glitch += int(n - kept.size());
  samples = std::move(kept);
}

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
  if (auto file = checkInputFile(path); !file) return tl::unexpected(file.error());
  std::ifstream in(path);
  if (!in) return fail(ErrorCode::CannotOpen, "cannot open for reading", path);
  LineReader reader(in);
  std::string line;
  if (!reader.next(line)) {
    if (reader.tooLong()) return tl::unexpected(reader.tooLongError(path));
    return fail(ErrorCode::BadHeader, "empty file: no header row", path, 1);
  }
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
  while (reader.next(line)) {
    const int64_t line_number = reader.lineNumber();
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
    // A fix code that is not a small integer cannot be cast safely; it is "unknown".
    s.fix = (fix >= 0 && fix <= 255 && fix == std::floor(fix)) ? FixType(int(fix)) : FixType(-1);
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
    if (!admitRtkSample(s, result)) continue;
    if (!result.samples.empty() && s.t_s <= result.samples.back().t_s) {
      char buffer[96];
      std::snprintf(buffer, sizeof buffer, "RTK time %.3f is not after the previous %.3f", s.t_s,
                    result.samples.back().t_s);
      return fail(ErrorCode::NonIncreasingTime, buffer, path, reader.lineNumber());
    }
    result.samples.push_back(s);
  }
  if (reader.tooLong()) return tl::unexpected(reader.tooLongError(path));
  warnRtkDrops(path, result);
  if (!result.samples.empty()) {
    std::string assumed;
    result.time_base = detectCsvTimeBase(result.samples.front().t_s, assumed);
    if (!assumed.empty()) result.time_base_assumed = path + ": " + assumed;
  }
  if (!has_sigma)
    result.warnings.push_back(path + ": no sigma_h/sigma_v columns, sigma from the fix-type table");
  return result;
}

FixShares fixShares(const std::vector<RtkSample>& samples) {
  FixShares shares;
  shares.epochs = samples.size();
  for (const auto& x : samples) {
    shares.fixed += x.fix == FixType::RtkFixed;
    shares.floating += x.fix == FixType::RtkFloat;
    shares.single += x.fix == FixType::Single || x.fix == FixType::Dgnss;
  }
  if (!samples.empty()) {
    const double n = double(samples.size());
    shares.fixed /= n, shares.floating /= n, shares.single /= n;
  }
  return shares;
}

Expected<void> writeRtkCsv(const std::string& path, const std::vector<RtkSample>& samples) {
  auto atomic = AtomicFile::create(path);
  if (!atomic) return tl::unexpected(atomic.error());
  std::FILE* file = (*atomic)->stream();
  std::fprintf(file, "t,lat,lon,alt,sigma_h,sigma_v,fix\n");
  for (const auto& s : samples)
    std::fprintf(file, "%.3f,%.10f,%.10f,%.4f,%.4f,%.4f,%d\n", s.t_s, s.position.lat_deg,
                 s.position.lon_deg, s.position.alt_m, s.sigma_h_m, s.sigma_v_m, int(s.fix));
  return (*atomic)->commit();
}

bool nmeaChecksumOk(const std::string& sentence) {
  const auto star = sentence.rfind('*');
  if (sentence.empty() || sentence[0] != '$' || star == std::string::npos ||
      star + 3 > sentence.size())
    return false;
  uint8_t sum = 0;
  for (size_t i = 1; i < star; ++i) sum ^= uint8_t(sentence[i]);
  // Exactly two hex digits: sscanf("%2x") alone would take "0Z" as 0.
  if (!std::isxdigit(static_cast<unsigned char>(sentence[star + 1])) ||
      !std::isxdigit(static_cast<unsigned char>(sentence[star + 2])))
    return false;
  unsigned expected = 0;
  if (std::sscanf(sentence.c_str() + star + 1, "%2x", &expected) != 1) return false;
  return sum == expected;
}

}  // namespace umf::io
