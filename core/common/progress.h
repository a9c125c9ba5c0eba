#pragma once
// Progress and cancellation that every long stage polls (a QgsFeedback without QObject).
// Thread-safe: a worker reports, any thread may cancel.
#include <atomic>
#include <functional>
#include <string>

namespace umf {

class ProgressSink {
 public:
  using Callback = std::function<void(double fraction, const std::string& message)>;

  ProgressSink() = default;
  explicit ProgressSink(Callback callback) : callback_(std::move(callback)) {}

  /// fraction in [0, 1] of the current stage; reports closer than 0.5 % are dropped.
  void report(double fraction, const std::string& message);
  void cancel() { cancelled_.store(true); }
  /// Its own flag or any ancestor's: a child sees the user's Cancel at once.
  bool cancelled() const { return cancelled_.load() || (parent_ && parent_->cancelled()); }
  double lastFraction() const { return last_fraction_.load(); }

  /// A sink for one part of this sink's work: its [0, 1] maps to [from, to] here, its messages
  /// get `prefix`, and it is cancelled whenever this sink is. The child must not outlive it.
  ProgressSink child(double from, double to, std::string prefix = {});
  /// A sink that reports nothing and is cancelled whenever this one is: for work running in
  /// parallel, whose reports would race.
  ProgressSink silentChild() const { return ProgressSink(Callback{}, this); }

 private:
  ProgressSink(Callback callback, const ProgressSink* parent)
      : callback_(std::move(callback)), parent_(parent) {}
  Callback callback_;
  const ProgressSink* parent_ = nullptr;
  std::atomic<bool> cancelled_{false};
  std::atomic<double> last_fraction_{-1.0};
};

/// A sink that ignores everything, for callers that need no progress.
ProgressSink& nullProgress();

}  // namespace umf
