#include "widgets/retranslator.h"

#include <QVariant>

namespace umf::widgets {

QString Retranslator::tr(const char* source) const {
  return context_->tr(source, nullptr);
}

void Retranslator::set(QObject* target, const char* property, const char* source) {
  add(target, [this, target, property, source] { target->setProperty(property, tr(source)); });
}

void Retranslator::add(QObject* guard, std::function<void()> apply) {
  apply();
  entries_.push_back({QPointer<QObject>(guard), std::move(apply)});
}

void Retranslator::retranslate() const {
  for (const auto& entry : entries_)
    if (entry.guard) entry.apply();
}

}  // namespace umf::widgets
