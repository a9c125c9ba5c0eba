#include "io/tum.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/atomic_file.h"
#include "common/input_file.h"

namespace umf::io {

Expected<Trajectory> readTum(const std::string& path, double quaternion_tolerance) {
  if (auto file = checkInputFile(path); !file) return tl::unexpected(file.error());
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::CannotOpen, "cannot open for reading", path);
  Trajectory trajectory;
  std::string line;
  LineReader reader(in);
  while (reader.next(line)) {
    const int64_t line_number = reader.lineNumber();
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    double v[8];
    for (int k = 0; k < 8; ++k) {
      std::string token;
      if (!(fields >> token))
        return fail(ErrorCode::BadValue,
                    "expected 8 fields (t tx ty tz qx qy qz qw), found " + std::to_string(k), path,
                    line_number);
      char* end = nullptr;
      v[k] = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0')
        return fail(ErrorCode::BadValue,
                    "field " + std::to_string(k + 1) + " '" + token + "' is not a number", path,
                    line_number);
      if (!std::isfinite(v[k]))
        return fail(ErrorCode::NonFinite, "field " + std::to_string(k + 1) + " is " + token, path,
                    line_number);
    }
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > quaternion_tolerance) {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "%.6f", q.norm());
      return fail(ErrorCode::NonUnitQuaternion,
                  std::string("quaternion norm is ") + buffer + ", expected 1", path, line_number);
    }
    if (!trajectory.empty() && v[0] <= trajectory.back().t_s) {
      char buffer[96];
      std::snprintf(buffer, sizeof buffer, "timestamp %.6f is not after the previous %.6f", v[0],
                    trajectory.back().t_s);
      return fail(ErrorCode::NonIncreasingTime, buffer, path, line_number);
    }
    trajectory.push_back({v[0], makePose({v[1], v[2], v[3]}, q)});
  }
  if (reader.tooLong()) return tl::unexpected(reader.tooLongError(path));
  return trajectory;
}

Expected<void> writeTum(const std::string& path, const Trajectory& trajectory) {
  auto atomic = AtomicFile::create(path);
  if (!atomic) return tl::unexpected(atomic.error());
  std::FILE* file = (*atomic)->stream();
  std::fprintf(file, "# timestamp tx ty tz qx qy qz qw\n");
  for (const auto& pose : trajectory) {
    const Eigen::Vector3d t = pose.T_world_body.translation();
    const Eigen::Quaterniond q(pose.T_world_body.linear());
    std::fprintf(file, "%.6f %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", pose.t_s, t.x(), t.y(), t.z(),
                 q.x(), q.y(), q.z(), q.w());
  }
  return (*atomic)->commit();
}

}  // namespace umf::io
