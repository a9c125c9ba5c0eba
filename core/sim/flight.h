#pragma once
// A lawn-mower survey flight over a square block: hover (optionally climbing, turning on the
// spot or wobbling in gusts), accelerate, fly parallel strips joined by semicircular turns, at
// constant height; or a log that starts already in flight. The true pose is an analytic function of
// time, so RTK can be sampled at any instant of the GNSS clock.
#include <Eigen/Geometry>
#include <vector>

namespace umf::sim {

struct FlightPlan {
  Eigen::Vector2d block_center{0, 0};
  double block_m = 300.0;
  double heading_rad = 0.0;  ///< direction of the strips (0: east)
  double strip_spacing_m = 60.0;
  double height_m = 120.0;  ///< ENU z of the flight
  double speed_mps = 10.0;
  double accel_mps2 = 2.0;
  double hover_s = 3.0;
  double max_duration_s = 600.0;
  // Take-off styles beyond hover-then-go (the robustness proving ground draws them):
  double climb_m = 0.0;         ///< vertical climb to height_m during the hover phase
  double spin_rad = 0.0;        ///< yaw turn on the spot during the hover phase
  double hover_wobble_m = 0.0;  ///< horizontal wobble while hovering (gusts), tapering off
  bool airborne = false;        ///< the log starts in flight at cruise speed: no hover, no ramp
};

class FlightPath {
 public:
  explicit FlightPath(const FlightPlan& plan);
  double duration() const { return duration_; }
  /// True pose of the LiDAR body at time t after take-off (s), ENU. The LiDAR looks down:
  /// its x axis (boresight) points to the ground, tilted forward a little.
  Eigen::Isometry3d pose(double t) const;
  /// Distance flown by time t.
  double distance(double t) const;

 private:
  struct Segment {
    Eigen::Vector2d start;
    double length;
    bool arc;
    Eigen::Vector2d center;             // arc only
    double radius, start_angle, sweep;  // arc only (sweep signed)
    double heading;                     // straight only
  };
  Eigen::Vector3d position(double s) const;
  double headingAt(double s) const;
  double curvatureAt(double s) const;

  FlightPlan plan_;
  std::vector<Segment> segments_;
  double length_ = 0.0, duration_ = 0.0, ramp_s_ = 0.0, hover_s_ = 0.0;
};

}  // namespace umf::sim
