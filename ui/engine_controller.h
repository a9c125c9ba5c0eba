#pragma once
// Runs core stages on one worker thread. A job gets a ProgressSink whose reports arrive on
// the GUI thread as queued signals; its result is handed back to the GUI thread. Cancel sets
// the sink's atomic flag, which every core stage polls.
#include <QObject>
#include <QString>
#include <QThread>
#include <chrono>
#include <functional>
#include <memory>

#include "common/progress.h"

namespace umf {
namespace ui {

class EngineController : public QObject {
  Q_OBJECT
 public:
  /// Runs on the worker; returns an error text (empty on success).
  using Job = std::function<QString(ProgressSink&)>;
  /// Runs on the GUI thread once the job has ended.
  using Done = std::function<void(const QString& error)>;

  explicit EngineController(QObject* parent = nullptr);
  ~EngineController() override;

  /// Starts `job` unless one is running (then returns false and changes nothing).
  bool start(const QString& title, Job job, Done done = {});
  bool busy() const { return busy_; }
  QString currentTitle() const { return title_; }
  /// When the last job returned on the worker (the worker idle from then on); the GUI thread
  /// learns it later, after the events queued before it and the job's Done.
  std::chrono::steady_clock::time_point lastJobReturned() const { return job_returned_; }

 public Q_SLOTS:
  void cancel();

 Q_SIGNALS:
  void started(const QString& title);
  void progress(double fraction, const QString& message);
  void finished(const QString& title, const QString& error, bool cancelled);

 private:
  QThread worker_;
  QObject* worker_context_ = nullptr;
  std::shared_ptr<ProgressSink> sink_;
  bool busy_ = false;
  QString title_;
  std::chrono::steady_clock::time_point job_returned_;
};

}  // namespace ui
}  // namespace umf
