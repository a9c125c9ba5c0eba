#include <QFile>
#include <QRegularExpression>
#include <QTranslator>
#include <QtTest>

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
};

QTEST_MAIN(TestTranslations)
#include "test_translations.moc"
