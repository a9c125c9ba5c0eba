#include "pipeline/overlap_check.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cstdio>

#include "pipeline/workspace.h"

namespace umf::pipeline {
namespace {

bool linked(const RunResult& r, int a, int b) {
  for (const auto& l : r.scene_graph.loops)
    if (l.accepted &&
        ((l.session_a == a && l.session_b == b) || (l.session_a == b && l.session_b == a)))
      return true;
  return false;
}

// True when the two sessions were solved in one scene (joined through other sessions' loops).
bool sameScene(const RunResult& r, int a, int b) {
  for (const auto& scene : r.scenes) {
    const auto& s = scene.sessions;
    if (std::find(s.begin(), s.end(), a) != s.end() && std::find(s.begin(), s.end(), b) != s.end())
      return true;
  }
  return false;
}

// The overlap as a share of the smaller session's covered area; 0 when not known.
double overlapShare(const eval::PairOverlap& p) {
  const double smaller_m2 = std::min(p.area_a_m2, p.area_b_m2);
  return smaller_m2 > 0.0 ? p.overlap_area_m2 / smaller_m2 : 0.0;
}

// Large in area, or in the share of the smaller of the two sessions' covered areas.
bool largeOverlap(const eval::PairOverlap& p, const OverlapCheckConfig& c) {
  return p.overlap_area_m2 >= c.unlinked_area_m2 || overlapShare(p) >= c.unlinked_share;
}

}  // namespace

std::vector<Flag> overlapFlags(const std::vector<io::Session>& sessions, const RunResult& r,
                               const std::vector<eval::PairOverlap>& overlaps,
                               const OverlapCheckConfig& c, Stage stage) {
  std::vector<Flag> flags;
  char text[400];
  for (const auto& p : overlaps) {
    if (p.session_a < 0 || p.session_b < 0 || size_t(p.session_a) >= sessions.size() ||
        size_t(p.session_b) >= sessions.size() || p.overlap_area_m2 < c.min_area_m2)
      continue;
    const auto& a = sessions[size_t(p.session_a)].info.name;
    const auto& b = sessions[size_t(p.session_b)].info.name;
    if (p.dz_abs_p95_m > c.max_dz_p95_m) {
      std::snprintf(text, sizeof text,
                    "%s and %s disagree where they overlap: 95 %% of the height differences "
                    "within %.2f m (over %.0f m²), more than %.2f m",
                    a.c_str(), b.c_str(), p.dz_abs_p95_m, p.overlap_area_m2, c.max_dz_p95_m);
      flags.push_back(
          {"overlap_disagreement", p.session_a, p.session_b, p.dz_abs_p95_m, "m", text, stage});
    }
    if (largeOverlap(p, c) && !linked(r, p.session_a, p.session_b)) {
      // In one scene the pair is held together through other sessions' loops; otherwise only
      // RTK (or nothing) places one against the other. The share is left out when the
      // sessions' covered areas are not known.
      char share[48] = "";
      if (overlapShare(p) > 0.0)
        std::snprintf(share, sizeof share, " (%.0f %% of the smaller)", 100.0 * overlapShare(p));
      std::snprintf(text, sizeof text,
                    sameScene(r, p.session_a, p.session_b)
                        ? "%s and %s overlap over %.0f m²%s but no loop directly between them "
                          "was verified: they are joined only through other sessions"
                        : "%s and %s overlap over %.0f m²%s but no loop between them was "
                          "verified: their relative placement rests on RTK alone",
                    a.c_str(), b.c_str(), p.overlap_area_m2, share);
      flags.push_back(
          {"overlap_without_loop", p.session_a, p.session_b, p.overlap_area_m2, "m²", text, stage});
    }
  }
  return flags;
}

std::vector<eval::PairOverlap> runOverlapQa(const std::vector<io::Session>& sessions,
                                            const RunResult& r) {
  PreviewConfig preview;
  // Each session's preview reads its own scans: the sessions in parallel.
  std::vector<PointCloud> clouds(std::min(sessions.size(), r.poses.size()));
  oneapi::tbb::parallel_for(size_t(0), clouds.size(), [&](size_t s) {
    ProgressSink quiet;
    clouds[s] = sessionPreview(sessions[s], r.poses[s], preview, quiet);
  });
  eval::OverlapConfig qa;
  qa.cell_m = 2.0, qa.min_points_cell = 3;
  return eval::overlapQa(clouds, qa);
}

}  // namespace umf::pipeline
