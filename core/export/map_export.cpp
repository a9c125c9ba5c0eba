#include "export/map_export.h"

#include <oneapi/tbb/parallel_pipeline.h>

#include <algorithm>
#include <atomic>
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

// One scan's share of a session's export, made on any thread: its points placed in the output
// CRS, encoded for the LAS, kept for the PLY, with what the result counts of them.
struct ScanPart {
  size_t scan = 0;
  Expected<void> status;  ///< the scan's read error, if any
  LasChunk las;
  std::vector<PlyPoint> ply;
  uint64_t points = 0, dropped = 0, without_time = 0;
  double read_s = 0.0, place_s = 0.0, las_s = 0.0;
};

ScanPart exportScan(const SessionMapInput& input, size_t i, const CrsConverter& crs,
                    const MapExportOptions& options, const Sink& sink) {
  ScanPart part;
  const auto& session = *input.session;
  const auto read0 = std::chrono::steady_clock::now();
  auto scan = io::loadScan(session, i);
  part.read_s = secondsSince(read0);
  if (!scan) {
    part.status = tl::unexpected(scan.error());
    return part;
  }
  const auto place0 = std::chrono::steady_clock::now();
  const Eigen::Isometry3d& T = input.poses_enu[i].T_world_body;  // once per scan
  const double min_r2 = options.min_range_m * options.min_range_m;
  std::vector<Eigen::Vector3d> placed;
  std::vector<size_t> index;
  placed.reserve(scan->size()), index.reserve(scan->size());
  for (size_t k = 0; k < scan->size(); ++k) {
    const Eigen::Vector3d body = scan->points[k].cast<double>();
    if (body.squaredNorm() < min_r2) continue;
    placed.push_back(T * body), index.push_back(k);
  }
  crs.convert(placed);
  // The scan's time stamps its points (the scans carry no per-point times).
  const bool adjusted = sink.las && sink.las->adjustedStandardTime();
  double gps_time =
      lasTimeOf(session.rtk_time_base, input.poses_enu[i].t_s, input.time_offset_s, adjusted);
  const bool timed = std::isfinite(gps_time);
  if (!timed) gps_time = 0.0;
  const uint16_t source_id = uint16_t(std::max(1, session.info.id));
  std::vector<LasPoint> las_points;
  for (size_t m = 0; m < placed.size(); ++m) {
    const Eigen::Vector3d& p = placed[m];
    if (p.allFinite() && !options.tiles.contains(p)) continue;  // another part's
    if (!p.allFinite() && options.tiles.part != 0) continue;    // dropped by part 0
    if (!p.allFinite() || (sink.las && !sink.las->representable(p))) {
      ++part.dropped;
      continue;
    }
    const size_t k = index[m];
    const float intensity = scan->hasIntensity() ? scan->intensity[k] : 0.f;
    const uint32_t rgb = scan->hasRgb() ? scan->rgb[k] : 0u;
    if (sink.las) {
      LasPoint& lp = las_points.emplace_back();
      lp.xyz = p;
      lp.intensity = uint16_t(std::clamp(intensity * 256.f, 0.f, 65535.f));
      lp.red = uint16_t(((rgb >> 16) & 0xff) * 257), lp.green = uint16_t(((rgb >> 8) & 0xff) * 257);
      lp.blue = uint16_t((rgb & 0xff) * 257);
      lp.source_id = source_id;
      lp.gps_time = gps_time;
      part.without_time += timed ? 0 : 1;
    }
    if (sink.ply) part.ply.push_back({p, rgb, intensity});
    ++part.points;
  }
  part.place_s = secondsSince(place0);
  if (sink.las) {
    const auto las0 = std::chrono::steady_clock::now();
    part.las = sink.las->encodeChunk(las_points);
    part.las_s = secondsSince(las0);
  }
  return part;
}

// Exports every scan of `input` into the sink: the scans are read, placed and encoded on all
// cores, a few at a time, and written one after the other in scan order, so the files hold
// the bytes a one-thread export writes. Writing alone keeps a core busy (the kernel copies
// every byte into the page cache), so the rest must not wait for it.
Expected<void> exportSession(const SessionMapInput& input, const CrsConverter& crs,
                             const MapExportOptions& options, Sink& sink, ProgressSink& progress,
                             double progress_from, double progress_span, MapExportResult& result,
                             uint64_t& without_time) {
  const auto& session = *input.session;
  const size_t n = std::min(session.scan_paths.size(), input.poses_enu.size());
  const size_t stride = size_t(std::max(1, options.scan_stride));
  size_t next = 0;                  // the input stage's
  std::atomic<bool> failed{false};  // set by the output stage, read by the input stage
  bool cancelled = false;
  Expected<void> status;
  using Part = std::shared_ptr<ScanPart>;  // the pipeline passes its items by copy
  constexpr size_t kScansInFlight = 8;     // a few megabytes each
  oneapi::tbb::parallel_pipeline(
      kScansInFlight,
      oneapi::tbb::make_filter<void, size_t>(oneapi::tbb::filter_mode::serial_in_order,
                                             [&](oneapi::tbb::flow_control& flow) -> size_t {
                                               while (next < n && session.scan_paths[next].empty())
                                                 next += stride;
                                               if (next < n && progress.cancelled())
                                                 cancelled = true;
                                               if (next >= n || cancelled || failed.load()) {
                                                 flow.stop();
                                                 return 0;
                                               }
                                               const size_t i = next;
                                               next += stride;
                                               return i;
                                             }) &
          oneapi::tbb::make_filter<size_t, Part>(oneapi::tbb::filter_mode::parallel,
                                                 [&](size_t i) {
                                                   auto part = std::make_shared<ScanPart>(
                                                       exportScan(input, i, crs, options, sink));
                                                   part->scan = i;
                                                   return part;
                                                 }) &
          oneapi::tbb::make_filter<Part, void>(
              oneapi::tbb::filter_mode::serial_in_order, [&](const Part& part) {
                if (failed.load()) return;  // a scan after the one that failed
                auto written = [&]() -> Expected<void> {
                  if (!part->status) return part->status;
                  result.read_s += part->read_s, result.place_s += part->place_s;
                  result.points += part->points, result.points_dropped += part->dropped;
                  without_time += part->without_time;
                  if (sink.las) {
                    const auto las0 = std::chrono::steady_clock::now();
                    auto ok = sink.las->append(part->las);
                    result.las_s += part->las_s + secondsSince(las0);
                    if (!ok) return ok;
                  }
                  if (sink.ply) {
                    const auto ply0 = std::chrono::steady_clock::now();
                    auto ok = sink.ply->write(part->ply);
                    result.ply_s += secondsSince(ply0);
                    if (!ok) return ok;
                  }
                  return {};
                }();
                if (!written) {
                  status = written, failed.store(true);
                  return;
                }
                progress.report(progress_from + progress_span * double(part->scan + 1) / double(n),
                                "exporting " + session.info.name);
              }));
  if (!status) return status;
  if (cancelled) return fail(ErrorCode::Cancelled, "export cancelled", session.folder);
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
      const bool adjusted = sink.las && sink.las->adjustedStandardTime();
      uint64_t without_time = 0;
      if (auto ok = exportSession(*in, crs, options, sink, progress, done / passes, 1.0 / passes,
                                  result, without_time);
          !ok)
        return tl::unexpected(ok.error());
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
