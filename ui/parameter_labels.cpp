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

QString parameterLabel(const pipeline::ParameterSpec& spec) {
  return QCoreApplication::translate("ParameterLabels", spec.label.c_str());
}

}  // namespace umf::ui
