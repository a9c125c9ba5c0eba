#include "export/trajectory_export.h"

#include <cstdio>

#include "common/atomic_file.h"
#include "io/tum.h"

namespace umf::exporter {

Expected<void> exportTrajectory(const Trajectory& poses, const io::EnuFrame& frame,
                                const std::string& stem) {
  if (auto ok = io::writeTum(stem + ".txt", poses); !ok) return ok;
  const std::string path = stem + ".csv";
  auto atomic = AtomicFile::create(path);
  if (!atomic) return tl::unexpected(atomic.error());
  std::FILE* file = (*atomic)->stream();
  std::fprintf(file, "t,e,n,u,qx,qy,qz,qw,lat,lon,alt\n");
  for (const auto& p : poses) {
    const Eigen::Vector3d t = p.T_world_body.translation();
    const Eigen::Quaterniond q(p.T_world_body.linear());
    const io::Geodetic g = frame.toGeodetic(t);
    std::fprintf(file, "%.6f,%.4f,%.4f,%.4f,%.9f,%.9f,%.9f,%.9f,%.10f,%.10f,%.4f\n", p.t_s, t.x(),
                 t.y(), t.z(), q.x(), q.y(), q.z(), q.w(), g.lat_deg, g.lon_deg, g.alt_m);
  }
  return (*atomic)->commit();
}

}  // namespace umf::exporter
