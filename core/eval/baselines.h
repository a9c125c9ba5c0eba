#pragma once
// What the method is judged against besides the truth: the naive georeference (each session's
// odometry fitted to its own RTK alone) and which session pairs should have been joined (their
// true footprints overlap). The benchmarks and the proving ground share them.
#include <utility>
#include <vector>

#include "common/pose.h"
#include "io/geo.h"
#include "io/session.h"

namespace umf::eval {

/// Each session's odometry placed by its own RTK-to-scene fit alone (its odometry where the
/// fit fails), in `frame`.
std::vector<Trajectory> rtkOnlyPoses(const std::vector<io::Session>& sessions,
                                     const io::EnuFrame& frame);

/// Session pairs whose footprints overlap by at least `share` of the smaller one: 20 m ground
/// cells within ±40 m of the true track (what a nadir scanner at survey height covers).
std::vector<std::pair<int, int>> overlappingPairs(const std::vector<Trajectory>& truth,
                                                  double share);

}  // namespace umf::eval
