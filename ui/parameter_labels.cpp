#include "ui/parameter_labels.h"

#include <QCoreApplication>

namespace umf::ui {

const std::vector<const char*>& translatableParameterLabels() {
  static const std::vector<const char*> labels = {
      QT_TRANSLATE_NOOP("ParameterLabels", "Keyframe distance"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Keyframe rotation"),
      QT_TRANSLATE_NOOP("ParameterLabels", "ICP minimum fitness"),
      QT_TRANSLATE_NOOP("ParameterLabels", "ICP maximum RMSE"),
      QT_TRANSLATE_NOOP("ParameterLabels", "RTK gate on inter loops"),
      QT_TRANSLATE_NOOP("ParameterLabels", "RTK-proposed loops"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Bend sessions onto each other"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Loop tilt limit"),
      QT_TRANSLATE_NOOP("ParameterLabels", "RANSAC tolerance"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Motion threshold"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Motion window"),
      QT_TRANSLATE_NOOP("ParameterLabels", "DTW window"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Clock offset uncertainty floor"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Refine the offset over the whole flight"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Clock offset σ limit"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Clock offset along-track limit"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Estimate the clock offset"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Use RTK"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Loop robust scale"),
      QT_TRANSLATE_NOOP("ParameterLabels", "RTK robust scale"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Odometry sees gravity (IMU)"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Odometry tilt σ"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Odometry gravity σ"),
      QT_TRANSLATE_NOOP("ParameterLabels", "RTK fixed error correlation"),
      QT_TRANSLATE_NOOP("ParameterLabels", "RTK float error correlation"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Unheld-stretch error limit"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Plane factor per cluster"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Planarity, first iteration"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Planarity, last iteration"),
      QT_TRANSLATE_NOOP("ParameterLabels", "RTK fixed correlation, fine stage"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Thicker-step tolerance"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Plane map voxel"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Step halvings"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Fine iterations"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Loops per session pair"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Keypoint height bins"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Retrieval neighbours per triangle"),
      QT_TRANSLATE_NOOP("ParameterLabels", "Triangles per query"),
  };
  return labels;
}

const std::vector<const char*>& translatableParameterHelps() {
  static const std::vector<const char*> helps = {
      QT_TRANSLATE_NOOP("ParameterHelp", "A new keyframe after this much travel"),
      QT_TRANSLATE_NOOP("ParameterHelp", "… or after this much rotation"),
      QT_TRANSLATE_NOOP(
          "ParameterHelp",
          "Share of a submap's points that must find a plane in the other for a loop"),
      QT_TRANSLATE_NOOP("ParameterHelp", "Point-to-plane RMSE a verified loop may have"),
      QT_TRANSLATE_NOOP("ParameterHelp",
                        "Inter-session loops must agree with the sessions' RTK-only placement "
                        "(within %1 m plus %2 of the path)"),
      QT_TRANSLATE_NOOP("ParameterHelp",
                        "Where the descriptor links two sessions by fewer than %1 loops, keyframes "
                        "their RTK places within %2 m (%3 m where none are that close) are "
                        "proposed as loops and verified by ICP"),
      QT_TRANSLATE_NOOP("ParameterHelp",
                        "After the rigid placement in the root frame, a pose graph of the odometry "
                        "and the accepted loops (no RTK) closes the drift where the sessions meet"),
      QT_TRANSLATE_NOOP("ParameterHelp",
                        "A loop may turn one level odometry frame into the other by at most this "
                        "about a horizontal axis (180: off, for odometry without an IMU)"),
      QT_TRANSLATE_NOOP(
          "ParameterHelp",
          "Two loops agree on a session pair's transform within this (plus %1 of the path)"),
      QT_TRANSLATE_NOOP("ParameterHelp",
                        "v_th: the start-up window begins at the first speed above this"),
      QT_TRANSLATE_NOOP("ParameterHelp",
                        "T: length of the start-up window (refinement and RTK-to-scene fit)"),
      QT_TRANSLATE_NOOP(
          "ParameterHelp",
          "Seconds of motion the DTW compares (longer windows pick up odometry scale error)"),
      QT_TRANSLATE_NOOP("ParameterHelp",
                        "Least σ of the refined clock offset (the pooled fit's own σ when larger), "
                        "carried into the RTK covariance along the track (σ² v²)"),
      QT_TRANSLATE_NOOP(
          "ParameterHelp",
          "The chosen clock offset refined on every RTK-fixed segment at once (similarity plus "
          "drift per segment); off: the start-up or window estimate as it is"),
      QT_TRANSLATE_NOOP(
          "ParameterHelp",
          "A session whose clock offset σ exceeds this is flagged clock_offset_uncertain"),
      QT_TRANSLATE_NOOP("ParameterHelp",
                        "A session whose clock offset σ times its flying speed (90th percentile) "
                        "exceeds this is flagged clock_offset_uncertain"),
      QT_TRANSLATE_NOOP("ParameterHelp", "Off: RTK is used with its raw timestamps"),
      QT_TRANSLATE_NOOP("ParameterHelp", "Off: LiDAR-only (odometry and loops)"),
      QT_TRANSLATE_NOOP("ParameterHelp",
                        "Cauchy loss scale of the loop factors, in whitened units"),
      QT_TRANSLATE_NOOP("ParameterHelp", "Huber loss scale of the RTK factors, in whitened units"),
      QT_TRANSLATE_NOOP("ParameterHelp",
                        "On: roll and pitch between keyframes held to the tilt σ below (LIO front "
                        "ends); off: they drift like yaw"),
      QT_TRANSLATE_NOOP("ParameterHelp",
                        "Roll / pitch uncertainty between two keyframes of an IMU-aided front end"),
      QT_TRANSLATE_NOOP("ParameterHelp",
                        "Absolute roll / pitch error of an IMU-aided front end; each keyframe "
                        "keeps its up axis within it"),
      QT_TRANSLATE_NOOP("ParameterHelp",
                        "RTK factors of a fixed solution within this window share one receiver "
                        "error and weigh as one measurement"),
      QT_TRANSLATE_NOOP("ParameterHelp",
                        "How long a float / single solution's error stays correlated; its factors "
                        "within this window weigh as one measurement"),
      QT_TRANSLATE_NOOP(
          "ParameterHelp",
          "A stretch held by no fixed RTK and no loop is flagged when the session's odometry, "
          "measured where fixed RTK checks it, drifts more than this over such a stretch"),
      QT_TRANSLATE_NOOP("ParameterHelp",
                        "On: a frame's plane factor counts every plane cluster it touches; off: "
                        "one measurement per frame, as the paper writes it"),
      QT_TRANSLATE_NOOP("ParameterHelp",
                        "A voxel is a plane when sqrt(λ3) of its points is below this"),
      QT_TRANSLATE_NOOP("ParameterHelp", "The planarity test tightens down to this"),
      QT_TRANSLATE_NOOP(
          "ParameterHelp",
          "The fine stage's RTK factors of a fixed solution within this window weigh as one "
          "measurement; longer lets the planes set the sessions' relative alignment"),
      QT_TRANSLATE_NOOP("ParameterHelp",
                        "A fine step that makes the plane map thicker than this share is dropped "
                        "and ends the stage"),
      QT_TRANSLATE_NOOP("ParameterHelp", "Root voxel of the plane map (split up to twice)"),
      QT_TRANSLATE_NOOP(
          "ParameterHelp",
          "A fine step that thickens the map is halved this many times before it is dropped"),
      QT_TRANSLATE_NOOP("ParameterHelp", "Most re-association iterations"),
      QT_TRANSLATE_NOOP("ParameterHelp", "Consistent loops a session pair needs to be joined"),
      QT_TRANSLATE_NOOP("ParameterHelp", "Occupied %1 m height bins a BTC keypoint cell needs"),
      QT_TRANSLATE_NOOP("ParameterHelp",
                        "Nearest database triangles each query triangle votes for"),
      QT_TRANSLATE_NOOP(
          "ParameterHelp",
          "A query searches at most this many of its triangles, spread evenly (0: all)"),
  };
  return helps;
}

QString parameterLabel(const pipeline::ParameterSpec& spec) {
  return QCoreApplication::translate("ParameterLabels", spec.label.c_str());
}

QString parameterHelp(const pipeline::ParameterSpec& spec) {
  QString help = QCoreApplication::translate("ParameterHelp", spec.help_template.c_str());
  for (const auto& value : spec.help_args) help = help.arg(QString::fromStdString(value));
  return help;
}

}  // namespace umf::ui
