#pragma once
// Live language switching: a widget registers each text it shows with the untranslated source
// (marked QT_TR_NOOP for lupdate) or with a function that sets it; retranslate() — called from
// the widget's changeEvent on QEvent::LanguageChange — sets them all again in the language
// the application's translators now give. Texts of destroyed objects are skipped.
#include <QMetaObject>
#include <QObject>
#include <QPointer>
#include <functional>
#include <vector>

namespace umf::widgets {

class Retranslator {
 public:
  /// `context` is the class whose tr() context the sources were marked in.
  explicit Retranslator(const QMetaObject* context) : context_(context) {}
  Retranslator(const Retranslator&) = delete;
  Retranslator& operator=(const Retranslator&) = delete;

  /// `target`'s `property` ("text", "title", "toolTip", "windowTitle", …) becomes the
  /// translation of `source` now and at every retranslate(). `source` must outlive this (a
  /// string literal).
  void set(QObject* target, const char* property, const char* source);
  /// `apply` runs now and at every retranslate() while `guard` lives: texts with arguments,
  /// item lists, header labels.
  void add(QObject* guard, std::function<void()> apply);
  void retranslate() const;
  /// The translation of `source` in the context given at construction.
  QString tr(const char* source) const;
  size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    QPointer<QObject> guard;
    std::function<void()> apply;
  };
  const QMetaObject* context_;
  std::vector<Entry> entries_;
};

}  // namespace umf::widgets
