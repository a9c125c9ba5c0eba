#include "ui/overlay_lines.h"

#include <algorithm>

namespace umf::ui {
namespace {

// Every `step`-th pose of [first, last], the last one always (a short stretch stays visible).
widgets::Polyline trajectoryLine(const Trajectory& poses, size_t first, size_t last, size_t step,
                                 const QColor& color) {
  widgets::Polyline line;
  line.color = color;
  last = std::min(last, poses.size() - 1);
  for (size_t i = first; i <= last; i += step)
    line.points.push_back(poses[i].T_world_body.translation().cast<float>());
  if ((last - first) % step != 0)
    line.points.push_back(poses[last].T_world_body.translation().cast<float>());
  return line;
}

}  // namespace

QColor weakSpanColor() {
  return QColor(255, 140, 0);
}

std::vector<widgets::Polyline> runOverlayLines(const RunSnapshot& s,
                                               const std::set<uint16_t>& hidden,
                                               const std::function<QColor(uint16_t)>& color_of) {
  std::vector<widgets::Polyline> lines;
  for (size_t k = 0; k < s.poses.size() && k < s.session_ids.size(); ++k) {
    const auto id = uint16_t(s.session_ids[k]);
    if (hidden.count(id) || s.poses[k].empty()) continue;
    // The trajectory in pieces: its own colour, the weakly held stretches orange (drawn in place
    // of the track, not over it: coincident lines would hide one another).
    auto weak =
        k < s.weak_spans.size() ? s.weak_spans[k] : std::vector<std::pair<size_t, size_t>>{};
    std::sort(weak.begin(), weak.end());
    const size_t n = s.poses[k].size();
    size_t next = 0;  // first pose not drawn yet
    for (const auto& [first, last] : weak) {
      if (first > last || first >= n || first < next) continue;
      if (first > next) lines.push_back(trajectoryLine(s.poses[k], next, first, 10, color_of(id)));
      lines.push_back(trajectoryLine(s.poses[k], first, last, 2, weakSpanColor()));
      next = std::min(last, n - 1);
    }
    if (next < n - 1) lines.push_back(trajectoryLine(s.poses[k], next, n - 1, 10, color_of(id)));
  }
  for (const auto& loop : s.loops) {
    if (loop.kf_a >= s.keyframes.size() || loop.kf_b >= s.keyframes.size()) continue;
    const auto& a = s.keyframes[loop.kf_a];
    const auto& b = s.keyframes[loop.kf_b];
    lines.push_back(
        {{a.position, b.position}, loop.accepted ? QColor(250, 230, 80) : QColor(230, 60, 50)});
  }
  return lines;
}

}  // namespace umf::ui
