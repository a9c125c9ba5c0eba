#pragma once
// The lines drawn over the map: each visible session's trajectory in its colour, the stretches
// its weakly_held flag is about on top of it in orange, and every loop between its keyframes
// (accepted yellow, rejected red).
#include <QColor>
#include <cstdint>
#include <functional>
#include <set>
#include <vector>

#include "ui/pipeline_controller.h"
#include "widgets/point_cloud_viewport.h"

namespace umf::ui {

/// The colour of a weakly held stretch (and of its legend entry).
QColor weakSpanColor();

std::vector<widgets::Polyline> runOverlayLines(const RunSnapshot& snapshot,
                                               const std::set<uint16_t>& hidden_sessions,
                                               const std::function<QColor(uint16_t)>& color_of);

}  // namespace umf::ui
