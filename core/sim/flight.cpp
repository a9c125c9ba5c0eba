#include "sim/flight.h"

#include <algorithm>
#include <cmath>

namespace umf::sim {

FlightPath::FlightPath(const FlightPlan& plan) : plan_(plan) {
  const Eigen::Vector2d along(std::cos(plan.heading_rad), std::sin(plan.heading_rad));
  const Eigen::Vector2d across(-along.y(), along.x());
  const double half = plan.block_m / 2.0;
  const int strips = std::max(2, int(std::floor(plan.block_m / plan.strip_spacing_m)) + 1);
  const double r = plan.strip_spacing_m / 2.0;
  for (int k = 0; k < strips; ++k) {
    const double dir = (k % 2 == 0) ? 1.0 : -1.0;
    const Eigen::Vector2d a =
        plan.block_center - dir * half * along + (-half + k * plan.strip_spacing_m) * across;
    Segment line{a,     plan.block_m,
                 false, Eigen::Vector2d::Zero(),
                 0,     0,
                 0,     std::atan2(dir * along.y(), dir * along.x())};
    segments_.push_back(line);
    if (k + 1 == strips) break;
    // Semicircle to the next strip, turning towards +across.
    const Eigen::Vector2d end = a + dir * plan.block_m * along;
    const Eigen::Vector2d center = end + r * across;
    const Eigen::Vector2d from = end - center;
    const double sweep = dir > 0 ? M_PI : -M_PI;
    segments_.push_back({end, M_PI * r, true, center, r, std::atan2(from.y(), from.x()), sweep, 0});
  }
  for (const auto& s : segments_) length_ += s.length;
  hover_s_ = plan.airborne ? 0.0 : plan.hover_s;
  ramp_s_ = plan.airborne ? 0.0 : plan.speed_mps / plan.accel_mps2;
  const double ramp_distance = 0.5 * plan.speed_mps * ramp_s_;
  duration_ = hover_s_ + ramp_s_ + std::max(0.0, length_ - ramp_distance) / plan.speed_mps;
  duration_ = std::min(duration_, plan.max_duration_s);
}

double FlightPath::distance(double t) const {
  const double moving = t - hover_s_;
  if (moving <= 0) return 0.0;
  if (moving < ramp_s_) return 0.5 * plan_.accel_mps2 * moving * moving;
  return 0.5 * plan_.speed_mps * ramp_s_ + plan_.speed_mps * (moving - ramp_s_);
}

Eigen::Vector3d FlightPath::position(double s) const {
  s = std::clamp(s, 0.0, length_);
  for (const auto& seg : segments_) {
    if (s <= seg.length) {
      Eigen::Vector2d p;
      if (!seg.arc) {
        p = seg.start + s * Eigen::Vector2d(std::cos(seg.heading), std::sin(seg.heading));
      } else {
        const double a = seg.start_angle + seg.sweep * (s / seg.length);
        p = seg.center + seg.radius * Eigen::Vector2d(std::cos(a), std::sin(a));
      }
      return {p.x(), p.y(), plan_.height_m};
    }
    s -= seg.length;
  }
  const auto& last = segments_.back();
  const Eigen::Vector2d p =
      last.start + last.length * Eigen::Vector2d(std::cos(last.heading), std::sin(last.heading));
  return {p.x(), p.y(), plan_.height_m};
}

double FlightPath::headingAt(double s) const {
  const double e = 0.25;
  const Eigen::Vector3d a = position(std::max(0.0, s - e)), b = position(std::min(length_, s + e));
  const Eigen::Vector3d d = b - a;
  if (d.head<2>().norm() < 1e-9) return segments_.front().heading;
  return std::atan2(d.y(), d.x());
}

double FlightPath::curvatureAt(double s) const {
  s = std::clamp(s, 0.0, length_);
  for (const auto& seg : segments_) {
    if (s <= seg.length) return seg.arc ? (seg.sweep > 0 ? 1.0 : -1.0) / seg.radius : 0.0;
    s -= seg.length;
  }
  return 0.0;
}

Eigen::Isometry3d FlightPath::pose(double t) const {
  const double s = distance(t);
  const double moving = t - hover_s_;
  const double speed =
      moving <= 0 ? 0.0 : (moving < ramp_s_ ? plan_.accel_mps2 * moving : plan_.speed_mps);
  // Hover phase: left to go, 1 at the log start (or before it), 0 when the ramp begins.
  const double left = hover_s_ > 0 ? std::clamp(-moving / hover_s_, 0.0, 1.0) : 0.0;
  const double yaw = headingAt(s) - plan_.spin_rad * left;
  // Coordinated turn: bank = atan(v² κ / g); forward pitch grows with speed (a multirotor
  // tilts into its motion), plus a slow gentle oscillation.
  const double roll = std::atan(speed * speed * curvatureAt(s) / 9.81);
  const double pitch = 0.04 * speed / std::max(plan_.speed_mps, 1.0) + 0.005 * std::sin(0.7 * t);
  const Eigen::Matrix3d R_world_vehicle = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                           Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                           Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                              .toRotationMatrix();
  // LiDAR mount: boresight (x) down and 5° forward, as on a DJI M300 gimbal.
  const Eigen::Matrix3d R_vehicle_lidar =
      Eigen::AngleAxisd(M_PI / 2 - 5.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R_world_vehicle * R_vehicle_lidar;
  T.translation() = position(s) + Eigen::Vector3d(0, 0, 0.3 * std::sin(0.31 * t));
  // Climb: up at a constant rate through the hover phase. Wobble: two incommensurate tones,
  // tapering off over the last second of the hover.
  T.translation().z() -= plan_.climb_m * left;
  const double taper = hover_s_ > 0 ? std::clamp(-moving, 0.0, 1.0) : 0.0;
  T.translation().head<2>() +=
      plan_.hover_wobble_m * taper *
      Eigen::Vector2d(std::sin(2 * M_PI * 1.3 * t), std::cos(2 * M_PI * 0.9 * t) - 1.0);
  return T;
}

}  // namespace umf::sim
