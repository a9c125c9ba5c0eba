#include "export/map_export.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "export/crs_converter.h"
#include "export/las.h"
#include "export/ply.h"
#include "io/session.h"

namespace umf::exporter {
namespace {

struct Sink {
  std::unique_ptr<LasWriter> las;
  std::unique_ptr<PlyWriter> ply;
};

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Visits every exported scan of `input`: visit(scan, its points placed in the output CRS, their
// indices in the scan, scan time). Reading and placing are timed into `result`.
template <class Visit>
Expected<void> forEachScan(const SessionMapInput& input, const CrsConverter& crs,
                           const MapExportOptions& options, ProgressSink& progress,
                           double progress_from, double progress_span, MapExportResult& result,
                           Visit visit) {
  const auto& session = *input.session;
  const size_t n = std::min(session.scan_paths.size(), input.poses_enu.size());
  std::vector<Eigen::Vector3d> placed;
  std::vector<size_t> index_in_scan;
  const double min_r2 = options.min_range_m * options.min_range_m;
  for (size_t i = 0; i < n; i += size_t(std::max(1, options.scan_stride))) {
    if (progress.cancelled()) return fail(ErrorCode::Cancelled, "export cancelled", session.folder);
    if (session.scan_paths[i].empty()) continue;
    const auto read0 = std::chrono::steady_clock::now();
    auto scan = io::loadScan(session, i);
    result.read_s += secondsSince(read0);
    if (!scan) return tl::unexpected(scan.error());
    const auto place0 = std::chrono::steady_clock::now();
    const Eigen::Isometry3d& T = input.poses_enu[i].T_world_body;  // once per scan
    placed.clear(), index_in_scan.clear();
    for (size_t k = 0; k < scan->size(); ++k) {
      const Eigen::Vector3d body = scan->points[k].cast<double>();
      if (body.squaredNorm() < min_r2) continue;
      placed.push_back(T * body), index_in_scan.push_back(k);
    }
    crs.convert(placed);
    result.place_s += secondsSince(place0);
    if (auto ok = visit(*scan, placed, index_in_scan, input.poses_enu[i].t_s); !ok) return ok;
    progress.report(progress_from + progress_span * double(i + 1) / double(n),
                    "exporting " + session.info.name);
  }
  return {};
}

// The LAS offset: below the flight paths, on whole metres. Points within ±2 000 km of it fit
// the millimetre int32 coordinates, so the scans need no pass of their own to find it.
Eigen::Vector3d lasOffset(const std::vector<const SessionMapInput*>& group,
                          const CrsConverter& crs) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY);
  for (const auto* in : group)
    for (const auto& pose : in->poses_enu) lo = lo.cwiseMin(crs(pose.T_world_body.translation()));
  return lo.allFinite() ? Eigen::Vector3d(lo.array().floor()) : Eigen::Vector3d::Zero();
}

// Adjusted Standard GPS time needs every session's absolute time; else the file carries GPS
// week time, which needs at least the time within the week.
bool allAbsolute(const std::vector<const SessionMapInput*>& group) {
  for (const auto* in : group) {
    const double t = in->poses_enu.empty() ? 0.0 : in->poses_enu.front().t_s;
    if (!io::toGpsTime(in->session->rtk_time_base, t - in->time_offset_s).absolute) return false;
  }
  return true;
}

}  // namespace

bool GroundTiles::contains(const Eigen::Vector3d& xyz) const {
  if (parts <= 1) return true;
  const auto column = int64_t(std::floor(xyz.x() / cell_m));
  const auto row = int64_t(std::floor(xyz.y() / cell_m));
  // splitmix64 of the cell: neighbouring cells land in unrelated parts.
  uint64_t h = uint64_t(column) * 0x9E3779B97F4A7C15ull ^ uint64_t(row);
  h = (h ^ (h >> 30)) * 0xBF58476D1CE4E5B9ull;
  h = (h ^ (h >> 27)) * 0x94D049BB133111EBull;
  h ^= h >> 31;
  return int(h % uint64_t(parts)) == part;
}

double lasTimeOf(const io::TimeBase& base, double t_odometry, double time_offset_s, bool adjusted) {
  const io::GpsTime g = io::toGpsTime(base, t_odometry - time_offset_s);
  if (adjusted) return g.absolute ? g.gps_s - 1e9 : NAN;
  return g.of_week ? g.seconds_of_week : NAN;
}

std::vector<SessionMapInput> mapInputs(const std::vector<io::Session>& sessions,
                                       const std::vector<Trajectory>& poses_enu,
                                       const std::vector<double>& time_offsets_s,
                                       const std::vector<int>& which) {
  std::vector<int> indices = which;
  if (indices.empty())
    for (size_t s = 0; s < sessions.size(); ++s) indices.push_back(int(s));
  std::vector<SessionMapInput> inputs;
  for (int s : indices) {
    SessionMapInput in;
    in.session = &sessions[size_t(s)];
    in.poses_enu = poses_enu[size_t(s)];
    in.time_offset_s = size_t(s) < time_offsets_s.size() ? time_offsets_s[size_t(s)] : 0.0;
    inputs.push_back(std::move(in));
  }
  return inputs;
}

Expected<MapExportResult> exportMap(const std::vector<SessionMapInput>& inputs,
                                    const io::EnuFrame& frame, const MapExportOptions& options,
                                    const std::string& out_stem, ProgressSink& progress) {
  const CrsConverter crs(frame, options.crs);
  MapExportResult result;
  result.crs_wkt = crs.wkt();
  result.crs_name = crs.name();
  // Groups: one merged file, or one per session.
  std::vector<std::vector<const SessionMapInput*>> groups;
  if (options.per_session)
    for (const auto& in : inputs) groups.push_back({&in});
  else {
    groups.emplace_back();
    for (const auto& in : inputs) groups.back().push_back(&in);
  }
  const double passes = double(inputs.size());
  double done = 0.0;
  for (const auto& group : groups) {
    const std::string stem =
        options.per_session ? out_stem + "_" + io::safeFileName(group.front()->session->info.name)
                            : out_stem;
    Sink sink;
    if (options.write_las) {
      LasOptions las;
      las.offset = lasOffset(group, crs);
      las.wkt = crs.wkt();
      las.file_source_id = options.per_session ? uint16_t(group.front()->session->info.id) : 0;
      las.system_identifier = options.per_session ? "UAV-MapFusion" : "MERGE";
      las.adjusted_standard_time = allAbsolute(group);
      result.adjusted_standard_time = result.adjusted_standard_time && las.adjusted_standard_time;
      auto w = LasWriter::open(stem + ".las", las);
      if (!w) return tl::unexpected(w.error());
      sink.las = std::move(*w);
    }
    if (options.write_ply) {
      auto w = PlyWriter::open(stem + ".ply", PlyOptions{});
      if (!w) return tl::unexpected(w.error());
      sink.ply = std::move(*w);
    }
    for (const auto* in : group) {
      const uint16_t source_id = uint16_t(std::max(1, in->session->info.id));
      const bool adjusted = sink.las && sink.las->adjustedStandardTime();
      uint64_t without_time = 0;
      std::vector<LasPoint> las_points;
      std::vector<PlyPoint> ply_points;
      auto ok = forEachScan(
          *in, crs, options, progress, done / passes, 1.0 / passes, result,
          [&](const PointCloud& scan, const std::vector<Eigen::Vector3d>& placed,
              const std::vector<size_t>& index, double t) -> Expected<void> {
            // The scan's time stamps its points (the scans carry no per-point times).
            double gps_time = lasTimeOf(in->session->rtk_time_base, t, in->time_offset_s, adjusted);
            const bool timed = std::isfinite(gps_time);
            if (!timed) gps_time = 0.0;
            las_points.clear(), ply_points.clear();
            const auto encode0 = std::chrono::steady_clock::now();
            for (size_t m = 0; m < placed.size(); ++m) {
              const Eigen::Vector3d& p = placed[m];
              if (p.allFinite() && !options.tiles.contains(p)) continue;  // another part's
              if (!p.allFinite() && options.tiles.part != 0) continue;    // dropped by part 0
              if (!p.allFinite() || (sink.las && !sink.las->representable(p))) {
                ++result.points_dropped;
                continue;
              }
              const size_t k = index[m];
              const float intensity = scan.hasIntensity() ? scan.intensity[k] : 0.f;
              const uint32_t rgb = scan.hasRgb() ? scan.rgb[k] : 0u;
              if (sink.las) {
                LasPoint& lp = las_points.emplace_back();
                lp.xyz = p;
                lp.intensity = uint16_t(std::clamp(intensity * 256.f, 0.f, 65535.f));
                lp.red = uint16_t(((rgb >> 16) & 0xff) * 257),
                lp.green = uint16_t(((rgb >> 8) & 0xff) * 257);
                lp.blue = uint16_t((rgb & 0xff) * 257);
                lp.source_id = source_id;
                lp.gps_time = gps_time;
                without_time += timed ? 0 : 1;
              }
              if (sink.ply) ply_points.push_back({p, rgb, intensity});
              ++result.points;
            }
            result.place_s += secondsSince(encode0);
            if (sink.las) {
              const auto las0 = std::chrono::steady_clock::now();
              if (auto w = sink.las->write(las_points); !w) return w;
              result.las_s += secondsSince(las0);
            }
            if (sink.ply) {
              const auto ply0 = std::chrono::steady_clock::now();
              if (auto w = sink.ply->write(ply_points); !w) return w;
              result.ply_s += secondsSince(ply0);
            }
            return {};
          });
      if (!ok) return tl::unexpected(ok.error());
      if (without_time)
        result.time_warnings.push_back(
            in->session->info.name + ": " + std::to_string(without_time) +
            " points without a GPS time (RTK clock in UTC seconds of the day and no date): "
            "LAS time 0; declare \"rtk_date\" in session.json");
      if (sink.las && !adjusted && in == group.front())
        result.time_warnings.push_back(
            stem +
            ".las: GPS week time (global encoding bit 0 clear): a session's RTK clock "
            "does not give the GPS week");
      done += 1.0;
    }
    if (sink.las) {
      if (auto ok = sink.las->close(); !ok) return tl::unexpected(ok.error());
      result.files.push_back(stem + ".las");
    }
    if (sink.ply) {
      if (auto ok = sink.ply->close(); !ok) return tl::unexpected(ok.error());
      result.files.push_back(stem + ".ply");
    }
  }
  progress.report(1.0, "export done");
  return result;
}

}  // namespace umf::exporter
