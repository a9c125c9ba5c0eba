#pragma once
// The 6×6 matrices of a rigid-body twist, [translation; rotation] (information and covariance
// of a relative pose). Here, not in place/ or optim/, so that the ICP that measures a loop and
// the factor graph that weighs it share the type without one including the other.
#include <Eigen/Core>

namespace umf {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

}  // namespace umf
