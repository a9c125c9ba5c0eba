#include "common/progress.h"

#include <algorithm>
#include <cmath>

namespace umf {

void ProgressSink::report(double fraction, const std::string& message) {
  fraction = std::clamp(fraction, 0.0, 1.0);
  const double previous = last_fraction_.load();
  if (previous >= 0.0 && std::abs(fraction - previous) < 0.005 && fraction < 1.0) return;
  last_fraction_.store(fraction);
  if (callback_) callback_(fraction, message);
}

ProgressSink ProgressSink::child(double from, double to, std::string prefix) {
  return ProgressSink(
      [this, from, to, prefix = std::move(prefix)](double f, const std::string& m) {
        report(from + (to - from) * f, prefix.empty() ? m : prefix + m);
      },
      this);
}

ProgressSink& nullProgress() {
  thread_local ProgressSink sink;
  return sink;
}

}  // namespace umf
