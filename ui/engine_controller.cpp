#include "ui/engine_controller.h"

#include <QMetaObject>
#include <QPointer>
#include <exception>

namespace umf {
namespace ui {

EngineController::EngineController(QObject* parent) : QObject(parent) {
  worker_.setObjectName(QStringLiteral("umf-engine"));
  worker_context_ = new QObject;
  worker_context_->moveToThread(&worker_);
  connect(&worker_, &QThread::finished, worker_context_, &QObject::deleteLater);
  worker_.start();
}

EngineController::~EngineController() {
  if (sink_) sink_->cancel();
  worker_.quit();
  worker_.wait();
}

bool EngineController::start(const QString& title, Job job, Done done) {
  if (busy_) return false;
  busy_ = true;
  title_ = title;
  auto self = QPointer<EngineController>(this);
  sink_ = std::make_shared<ProgressSink>([self](double fraction, const std::string& message) {
    if (!self) return;
    QMetaObject::invokeMethod(
        self.data(),
        [self, fraction, text = QString::fromStdString(message)] {
          if (self) Q_EMIT self->progress(fraction, text);
        },
        Qt::QueuedConnection);
  });
  Q_EMIT started(title);
  auto sink = sink_;
  QMetaObject::invokeMethod(
      worker_context_, [self, sink, job = std::move(job), done = std::move(done), title] {
        QString error;
        try {
          error = job(*sink);
        } catch (const std::exception& e) {  // a bug in core must not take the app down
          error = QStringLiteral("internal error: %1").arg(QString::fromUtf8(e.what()));
        } catch (...) {
          error = QStringLiteral("internal error (unknown exception)");
        }
        const bool cancelled = sink->cancelled();
        const auto returned = std::chrono::steady_clock::now();
        QMetaObject::invokeMethod(
            self.data(),
            [self, done, error, cancelled, title, returned] {
              if (!self) return;
              self->job_returned_ = returned;
              self->busy_ = false;
              self->sink_.reset();
              if (done) done(error);
              Q_EMIT self->finished(title, error, cancelled);
            },
            Qt::QueuedConnection);
      });
  return true;
}

void EngineController::cancel() {
  if (sink_) sink_->cancel();
}

}  // namespace ui
}  // namespace umf
