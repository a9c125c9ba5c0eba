#include "io/checkpoints.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "common/atomic_file.h"
#include "common/input_file.h"

namespace umf::io {
namespace {

constexpr double kMaxHeightM = 10000.0;
constexpr double kMaxSigmaM = 10.0;

std::vector<std::string> splitTrimmed(const std::string& line) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(line);
  while (std::getline(in, part, ',')) {
    const auto first = part.find_first_not_of(" \t");
    const auto last = part.find_last_not_of(" \t\r");
    parts.push_back(first == std::string::npos ? "" : part.substr(first, last - first + 1));
  }
  if (!line.empty() && line.back() == ',') parts.emplace_back();
  return parts;
}

// The CRS named by a "# crs: EPSG:NNNN" comment: 4979, or a WGS 84 / UTM zone.
struct Crs {
  bool geographic = true;
  UtmZone zone;
};

Expected<Crs> parseCrs(const std::string& text, const std::string& path, int64_t line) {
  int code = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), " EPSG:%d%c", &code, &tail) < 1)
    return fail(ErrorCode::BadHeader, "the CRS must be written EPSG:NNNN, not '" + text + "'", path,
                line);
  Crs crs;
  if (code == 4979 || code == 4326) return crs;
  const bool north = code > 32600 && code <= 32660, south = code > 32700 && code <= 32760;
  if (!north && !south)
    return fail(ErrorCode::BadHeader,
                "unsupported CRS EPSG:" + std::to_string(code) +
                    " (supported: EPSG:4979 and WGS 84 / UTM, EPSG:32601-32660 / 32701-32760)",
                path, line);
  crs.geographic = false;
  crs.zone = {code % 100, north};
  return crs;
}

Expected<Checkpoint> parseRow(const std::vector<std::string>& cells, const Crs& crs,
                              const std::string& path, int64_t line) {
  auto bad = [&](const std::string& what) { return fail(ErrorCode::BadValue, what, path, line); };
  if (cells.size() != 7)
    return bad("expected 7 columns (id, 3 coordinates, sigma_h, sigma_v, kind), found " +
               std::to_string(cells.size()));
  Checkpoint c;
  c.id = cells[0];
  if (c.id.empty()) return bad("empty checkpoint id");
  double v[5];
  const char* names[5] = {crs.geographic ? "lat" : "E", crs.geographic ? "lon" : "N", "h",
                          "sigma_h", "sigma_v"};
  for (int k = 0; k < 5; ++k)
    if (!parseFiniteDouble(cells[size_t(k + 1)], v[k]))
      return bad(c.id + ": " + names[k] + " '" + cells[size_t(k + 1)] + "' is not a finite number");
  if (std::abs(v[2]) > kMaxHeightM) return bad(c.id + ": height out of range");
  if (v[3] < 0 || v[4] < 0 || v[3] > kMaxSigmaM || v[4] > kMaxSigmaM)
    return bad(c.id + ": sigma_h / sigma_v must lie in [0, 10] m");
  c.sigma_h_m = v[3], c.sigma_v_m = v[4];
  if (crs.geographic) {
    if (std::abs(v[0]) > 90.0 || std::abs(v[1]) > 180.0)
      return bad(c.id + ": latitude / longitude out of range");
    c.position = {v[0], v[1], v[2]};
  } else {
    c.position = fromUtm({v[0], v[1], v[2]}, crs.zone);
    if (!std::isfinite(c.position.lat_deg))
      return bad(c.id + ": easting / northing outside UTM zone " + std::to_string(crs.zone.zone));
  }
  if (cells[6] == "ground")
    c.kind = CheckpointKind::Ground;
  else if (cells[6] == "corner")
    c.kind = CheckpointKind::Corner;
  else
    return bad(c.id + ": kind '" + cells[6] + "' is neither ground nor corner");
  return c;
}

}  // namespace

const char* toString(CheckpointKind kind) {
  return kind == CheckpointKind::Ground ? "ground" : "corner";
}

Expected<std::vector<Checkpoint>> readCheckpointsCsv(const std::string& path) {
  if (auto ok = checkInputFile(path); !ok) return tl::unexpected(ok.error());
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::CannotOpen, "cannot open the checkpoint file", path);
  LineReader reader(in);
  std::string line;
  std::optional<Crs> crs;
  bool header = false;
  std::set<std::string> ids;
  std::vector<Checkpoint> points;
  while (reader.next(line)) {
    const int64_t n = reader.lineNumber();
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (line[0] == '#') {
      const auto key = line.find("crs:");
      if (key == std::string::npos) continue;
      auto parsed = parseCrs(line.substr(key + 4), path, n);
      if (!parsed) return tl::unexpected(parsed.error());
      crs = *parsed;
      continue;
    }
    if (!crs)
      return fail(ErrorCode::BadHeader, "no '# crs: EPSG:NNNN' line before the data", path, n);
    const auto cells = splitTrimmed(line);
    if (!header) {
      const std::string expected =
          crs->geographic ? "id,lat,lon,h,sigma_h,sigma_v,kind" : "id,E,N,h,sigma_h,sigma_v,kind";
      std::string got;
      for (const auto& c : cells) got += (got.empty() ? "" : ",") + c;
      if (got != expected)
        return fail(ErrorCode::BadHeader, "header '" + got + "', expected '" + expected + "'", path,
                    n);
      header = true;
      continue;
    }
    auto point = parseRow(cells, *crs, path, n);
    if (!point) return tl::unexpected(point.error());
    if (!ids.insert(point->id).second)
      return fail(ErrorCode::BadValue, "checkpoint id '" + point->id + "' appears twice", path, n);
    points.push_back(std::move(*point));
  }
  if (reader.tooLong()) return tl::unexpected(reader.tooLongError(path));
  if (points.empty()) return fail(ErrorCode::Truncated, "no checkpoints in the file", path);
  return points;
}

Expected<void> writeCheckpointsCsv(const std::string& path, const std::vector<Checkpoint>& points) {
  auto atomic = AtomicFile::create(path);
  if (!atomic) return tl::unexpected(atomic.error());
  std::FILE* file = (*atomic)->stream();
  std::fprintf(file,
               "# UAV-MapFusion checkpoints\n# crs: EPSG:4979 (WGS 84: degrees, ellipsoidal "
               "height in metres)\nid,lat,lon,h,sigma_h,sigma_v,kind\n");
  for (const auto& c : points)
    std::fprintf(file, "%s,%.10f,%.10f,%.4f,%.4f,%.4f,%s\n", c.id.c_str(), c.position.lat_deg,
                 c.position.lon_deg, c.position.alt_m, c.sigma_h_m, c.sigma_v_m, toString(c.kind));
  return (*atomic)->commit();
}

}  // namespace umf::io
