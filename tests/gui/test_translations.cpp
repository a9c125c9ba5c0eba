#include <QFile>
#include <QRegularExpression>
#include <QTranslator>
#include <QtTest>
#include <cstring>

#include "pipeline/parameters.h"
#include "ui/parameter_labels.h"

// The zh_CN translation is complete and compiled into the application's resources.
class TestTranslations : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void chineseCatalogueLoadsFromResources() {
    QTranslator translator;
    QVERIFY(translator.load(QLocale(QStringLiteral("zh_CN")), QStringLiteral("uav-mapfusion"),
                            QStringLiteral("_"), QStringLiteral(":/i18n")));
    QCOMPARE(translator.translate("umf::ui::MainWindow", "&File"), QStringLiteral("文件(&F)"));
    QCOMPARE(translator.translate("umf::ui::MainWindow", "Cancel"), QStringLiteral("取消"));
  }
  void everyStringIsTranslated() {
    QFile ts(QStringLiteral(UMF_SOURCE_DIR "/translations/uav-mapfusion_zh_CN.ts"));
    QVERIFY(ts.open(QIODevice::ReadOnly));
    const QString text = QString::fromUtf8(ts.readAll());
    const int messages = int(text.count(QStringLiteral("<message>")));
    QVERIFY(messages > 40);
    QCOMPARE(text.count(QStringLiteral("type=\"unfinished\"")), 0);
    QCOMPARE(text.count(QStringLiteral("<translation></translation>")), 0);
  }
  // Every parameter of the registry reaches the translator with its label, and the Chinese
  // catalogue has a translation of each (a parameter added without one fails here).
  void everyParameterLabelIsTranslated() {
    const auto& listed = umf::ui::translatableParameterLabels();
    QCOMPARE(listed.size(), umf::pipeline::parameterSpecs().size());
    QTranslator translator;
    QVERIFY(translator.load(QLocale(QStringLiteral("zh_CN")), QStringLiteral("uav-mapfusion"),
                            QStringLiteral("_"), QStringLiteral(":/i18n")));
    QCoreApplication::installTranslator(&translator);
    for (const auto& spec : umf::pipeline::parameterSpecs()) {
      bool found = false;
      for (const char* label : listed) found = found || spec.label == label;
      QVERIFY2(found, spec.label.c_str());
      const QString shown = umf::ui::parameterLabel(spec);
      QVERIFY2(!shown.isEmpty() && shown != QString::fromStdString(spec.label), spec.label.c_str());
    }
    QCoreApplication::removeTranslator(&translator);
    QCOMPARE(umf::ui::parameterLabel(umf::pipeline::parameterSpecs().front()),
             QString::fromStdString(umf::pipeline::parameterSpecs().front().label));
  }
  // The same for the help texts; a help that quotes a default gets the number from the
  // registry in either language (no placeholder is left, the default appears in both).
  void everyParameterHelpIsTranslated() {
    const auto& listed = umf::ui::translatableParameterHelps();
    QCOMPARE(listed.size(), umf::pipeline::parameterSpecs().size());
    QTranslator translator;
    QVERIFY(translator.load(QLocale(QStringLiteral("zh_CN")), QStringLiteral("uav-mapfusion"),
                            QStringLiteral("_"), QStringLiteral(":/i18n")));
    const auto& gate = *umf::pipeline::findParameter("scene_graph", "rtk_gate");
    QCOMPARE(umf::ui::parameterHelp(gate), QString::fromStdString(gate.help));
    QVERIFY(!gate.help_args.empty());
    QCoreApplication::installTranslator(&translator);
    for (const auto& spec : umf::pipeline::parameterSpecs()) {
      bool found = false;
      for (const char* help : listed) found = found || spec.help_template == help;
      QVERIFY2(found, spec.help_template.c_str());
      const QString shown = umf::ui::parameterHelp(spec);
      QVERIFY2(!shown.isEmpty() && shown != QString::fromStdString(spec.help), spec.name.c_str());
      QVERIFY2(!shown.contains(QLatin1Char('%')) || shown.contains(QStringLiteral(" %")),
               qPrintable(shown));
      for (const auto& value : spec.help_args)
        QVERIFY2(shown.contains(QString::fromStdString(value)), qPrintable(shown));
    }
    QCoreApplication::removeTranslator(&translator);
  }
};

QTEST_MAIN(TestTranslations)
#include "test_translations.moc"
