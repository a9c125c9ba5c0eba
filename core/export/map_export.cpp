#include "export/map_export.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "export/las.h"
#include "export/ply.h"

namespace umf::exporter {
namespace {

// Converts project-ENU points to the output CRS.
class CrsConverter {
 public:
  CrsConverter(const io::EnuFrame& frame, CrsChoice choice)
      : frame_(frame), choice_(choice), zone_(io::utmZoneOf(frame.origin())) {}
  Eigen::Vector3d operator()(const Eigen::Vector3d& enu) const {
    if (choice_ == CrsChoice::LocalEnu) return enu;
    return io::toUtm(frame_.toGeodetic(enu), zone_);
  }
  std::string wkt() const {
    return choice_ == CrsChoice::Utm ? zone_.wkt() : localEnuWkt(frame_.origin());
  }
  std::string name() const {
    return choice_ == CrsChoice::Utm ? "EPSG:" + std::to_string(zone_.epsg()) : "local ENU";
  }

 private:
  const io::EnuFrame& frame_;
  CrsChoice choice_;
  io::UtmZone zone_;
};

struct Sink {
  std::unique_ptr<LasWriter> las;
  std::unique_ptr<PlyWriter> ply;
};

// Visits every exported point of `input` in the output CRS.
template <class Visit>
Expected<void> forEachPoint(const SessionMapInput& input, const CrsConverter& crs,
                            const MapExportOptions& options, ProgressSink& progress,
                            double progress_from, double progress_span, Visit visit) {
  const auto& session = *input.session;
  const size_t n = std::min(session.scan_paths.size(), input.poses_enu.size());
  for (size_t i = 0; i < n; i += size_t(std::max(1, options.scan_stride))) {
    if (progress.cancelled()) return fail(ErrorCode::Cancelled, "export cancelled", session.folder);
    if (session.scan_paths[i].empty()) continue;
    auto scan = io::loadScan(session, i);
    if (!scan) return tl::unexpected(scan.error());
    const Eigen::Isometry3d& T = input.poses_enu[i].T_world_body;
    for (size_t k = 0; k < scan->size(); ++k) {
      const Eigen::Vector3d body = scan->points[k].cast<double>();
      if (body.norm() < options.min_range_m) continue;
      if (auto ok = visit(crs(T * body), *scan, k, input.poses_enu[i].t_s); !ok) return ok;
    }
    progress.report(progress_from + progress_span * double(i + 1) / double(n),
                    "exporting " + session.info.name);
  }
  return {};
}

}  // namespace

std::string localEnuWkt(const io::Geodetic& origin) {
  char name[160];
  std::snprintf(name, sizeof name, "Local ENU at %.8f, %.8f, %.3f (WGS 84)", origin.lat_deg,
                origin.lon_deg, origin.alt_m);
  return std::string("LOCAL_CS[\"") + name +
         "\",LOCAL_DATUM[\"Local tangent plane\",0],UNIT[\"metre\",1],AXIS[\"East\",EAST],"
         "AXIS[\"North\",NORTH],AXIS[\"Up\",UP]]";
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
  const double passes = 2.0 * double(inputs.size());
  double done = 0.0;
  for (const auto& group : groups) {
    const std::string stem =
        options.per_session ? out_stem + "_" + group.front()->session->info.name : out_stem;
    // Pass 1: the data minimum, so the LAS offset keeps full precision.
    Eigen::Vector3d min_corner = Eigen::Vector3d::Constant(INFINITY);
    for (const auto* in : group) {
      auto ok = forEachPoint(
          *in, crs, options, progress, done / passes, 1.0 / passes,
          [&](const Eigen::Vector3d& p, const PointCloud&, size_t, double) -> Expected<void> {
            min_corner = min_corner.cwiseMin(p);
            return {};
          });
      if (!ok) return tl::unexpected(ok.error());
      done += 1.0;
    }
    if (!min_corner.allFinite()) min_corner.setZero();
    // Pass 2: write.
    Sink sink;
    if (options.write_las) {
      LasOptions las;
      las.offset = (min_corner / 0.001).array().floor() * 0.001;
      las.wkt = crs.wkt();
      las.file_source_id = options.per_session ? uint16_t(group.front()->session->info.id) : 0;
      las.system_identifier = options.per_session ? "UAV-MapFusion" : "MERGE";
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
      auto ok =
          forEachPoint(*in, crs, options, progress, done / passes, 1.0 / passes,
                       [&](const Eigen::Vector3d& p, const PointCloud& scan, size_t k,
                           double t) -> Expected<void> {
                         const float intensity = scan.hasIntensity() ? scan.intensity[k] : 0.f;
                         const uint32_t rgb = scan.hasRgb() ? scan.rgb[k] : 0u;
                         if (sink.las) {
                           LasPoint lp;
                           lp.xyz = p;
                           lp.intensity = uint16_t(std::clamp(intensity * 256.f, 0.f, 65535.f));
                           lp.red = uint16_t(((rgb >> 16) & 0xff) * 257),
                           lp.green = uint16_t(((rgb >> 8) & 0xff) * 257);
                           lp.blue = uint16_t((rgb & 0xff) * 257);
                           lp.source_id = source_id;
                           lp.gps_time = unixToAdjustedGps(t - in->time_offset_s);
                           if (auto w = sink.las->write(lp); !w) return w;
                         }
                         if (sink.ply)
                           if (auto w = sink.ply->write(p, rgb, intensity); !w) return w;
                         ++result.points;
                         return {};
                       });
      if (!ok) return tl::unexpected(ok.error());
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
