// The Sessions table shows each self-check flag on the session it concerns: the row turns red,
// the reasons are its tooltip and warnings, and a session whose RTK its self-check rejected
// gets a check box to keep that RTK (the decision goes to the project as one undo step).
#include <QSignalSpy>
#include <QtTest>
#include <cmath>

#include "support/screenshot.h"
#include "ui/overlay_lines.h"
#include "ui/pipeline_controller.h"
#include "ui/sessions_panel.h"
#include "widgets/point_cloud_viewport.h"

using namespace umf;

class TestSessionsPanel : public QObject {
  Q_OBJECT

  static std::vector<pipeline::SessionSummary> summaries() {
    std::vector<pipeline::SessionSummary> out;
    for (int id : {1, 2, 3, 4}) {
      pipeline::SessionSummary s;
      s.name = "flight-0" + std::to_string(id), s.id = id, s.scans = 600, s.rtk_samples = 300;
      s.fixed_share = 0.9, s.float_share = 0.1, s.rtk_aligned = true, s.time_offset_s = 18.3;
      out.push_back(s);
    }
    return out;
  }

 private Q_SLOTS:
  void flaggedSessionsAreRedWithTheirReasons() {
    ui::SessionsPanel panel;
    panel.resize(1200, 200);
    panel.setSessions(summaries());
    ui::RunSnapshot snap;
    snap.reached = pipeline::Stage::Coarse;
    snap.session_ids = {1, 2, 3, 4};
    snap.graph.scene_of_session = {0, 0, 0, 0};
    snap.rtk_status = {"ok", "rtk_rejected", "rtk_bias_corrected", "suspect"};
    snap.rtk_rejected_by_check = {false, true, false, false};
    snap.session_flags = {
        {},
        {"flight-02: RTK rejected: odometry misses its RTK by 0.965 m RMS on fixed epochs"},
        {"flight-03: RTK disagrees with its loops after the coarse solve",
         "flight-03: RTK offset by (4.00, 3.00, 0.00) m from where its loops put it"},
        {"flight-04: RTK suspect (the 5 excitation windows disagree on the clock offset)"}};
    panel.setRun(snap, {});
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));

    const QColor red(255, 205, 205);
    QCOMPARE(panel.item(0, ui::SessionsPanel::Name)->background().style(), Qt::NoBrush);
    for (int row : {1, 2, 3}) {
      QCOMPARE(panel.item(row, ui::SessionsPanel::Name)->background().color(), red);
      QVERIFY(!panel.item(row, ui::SessionsPanel::Warnings)->text().isEmpty());
    }
    QVERIFY(panel.item(2, ui::SessionsPanel::Scans)->toolTip().contains("offset by"));
    QCOMPARE(panel.item(1, ui::SessionsPanel::RtkStatus)->text(), QStringLiteral("rtk_rejected"));
    QCOMPARE(panel.item(2, ui::SessionsPanel::RtkStatus)->text(),
             QStringLiteral("rtk_bias_corrected"));

    // Only the session its self-check rejected can be forced in.
    QVERIFY(panel.item(1, ui::SessionsPanel::RtkStatus)->flags() & Qt::ItemIsUserCheckable);
    QVERIFY(!(panel.item(2, ui::SessionsPanel::RtkStatus)->flags() & Qt::ItemIsUserCheckable));
    QSignalSpy forced(&panel, &ui::SessionsPanel::forceRtkToggled);
    panel.item(1, ui::SessionsPanel::RtkStatus)->setCheckState(Qt::Checked);
    QCOMPARE(forced.count(), 1);
    QCOMPARE(forced.at(0).at(0).toInt(), 2);
    QCOMPARE(forced.at(0).at(1).toBool(), true);

    // The screenshot: the flagged rows are red, the clean one is not.
    const QImage image = test::grabAndSave(&panel, QStringLiteral("sessions_panel_flags"));
    auto rowColor = [&](int row) {
      const QRect r = panel.visualItemRect(panel.item(row, ui::SessionsPanel::Duration));
      return image.pixelColor(
          panel.viewport()->mapTo(&panel, r.center() + QPoint(r.width() / 3, 0)));
    };
    QVERIFY(test::near(rowColor(1), red, 30));
    QVERIFY(test::near(rowColor(3), red, 30));
    QVERIFY(!test::near(rowColor(0), red, 30));
  }

  // After a run the Offset column shows the offset the map uses; where the coarse graph
  // corrected it, the tooltip gives the RTK stage's offset and the correction.
  void theOffsetColumnShowsTheCorrectedOffset() {
    ui::SessionsPanel panel;
    panel.setSessions(summaries());
    QCOMPARE(panel.item(1, ui::SessionsPanel::Offset)->text(), QStringLiteral("18.3000"));
    ui::RunSnapshot snap;
    snap.reached = pipeline::Stage::Coarse;
    snap.session_ids = {1, 2, 3, 4};
    snap.graph.scene_of_session = {0, 0, 0, 0};
    snap.rtk_status = {"ok", "ok", "ok", "none"};
    snap.rtk_rejected_by_check = {false, false, false, false};
    snap.session_flags.assign(4, {});
    snap.time_offsets_s = {18.3, 18.3125, 18.3, 0.0};
    snap.clock_corrections_s = {std::nan(""), 0.0125, std::nan(""), std::nan("")};
    panel.setRun(snap, {});
    const auto* corrected = panel.item(1, ui::SessionsPanel::Offset);
    QCOMPARE(corrected->text(), QStringLiteral("18.3125"));
    QVERIFY2(corrected->toolTip().contains("18.3000") && corrected->toolTip().contains("12.5 ms"),
             qPrintable(corrected->toolTip()));
    QVERIFY(!panel.item(0, ui::SessionsPanel::Offset)->toolTip().contains("corrected"));
    QCOMPARE(panel.item(3, ui::SessionsPanel::Offset)->text(), QStringLiteral("18.3000"));
  }

  // A weakly held stretch is drawn orange over its session's trajectory in the viewport, and
  // nothing is orange without one.
  void weakStretchesAreDrawnOverTheTrajectory() {
    ui::RunSnapshot snap;
    snap.session_ids = {1};
    Trajectory line;
    for (int i = 0; i < 300; ++i) {
      StampedPose p;
      p.T_world_body.translation() = Eigen::Vector3d(-30.0 + 0.2 * i, 0.0, 5.0);
      line.push_back(p);
    }
    snap.poses = {line};
    snap.weak_spans = {{{200, 299}}};
    const auto blue = [](uint16_t) { return QColor(60, 120, 255); };
    const auto lines = ui::runOverlayLines(snap, {}, blue);
    QCOMPARE(lines.size(), size_t(2));  // the track up to the stretch, the stretch
    QCOMPARE(lines[0].color, QColor(60, 120, 255));
    QVERIFY(lines[0].points.back().isApprox(line[200].T_world_body.translation().cast<float>()));
    QCOMPARE(lines[1].color, ui::weakSpanColor());
    QVERIFY(lines[1].points.front().isApprox(line[200].T_world_body.translation().cast<float>()));
    QVERIFY(lines[1].points.back().isApprox(line[299].T_world_body.translation().cast<float>()));
    QVERIFY(ui::runOverlayLines(snap, {1}, blue).empty());  // a hidden session: nothing

    widgets::PointCloudViewport view;
    view.resize(640, 360);
    const QColor background(25, 28, 34);
    view.setBackground(background);
    PointCloud ground;
    for (int i = 0; i < 120; ++i)
      for (int j = 0; j < 40; ++j)
        ground.points.emplace_back(-30.f + 0.5f * i, -10.f + 0.5f * j, 0.f);
    view.setCloud(ground);
    view.setView(widgets::ViewDirection::Top);
    view.setColorMode(widgets::ColorMode::Session);  // no colour bar (it has orange in it)
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    auto orangePixels = [&](const QString& name) {
      view.update();
      QTest::qWait(50);
      const QImage image = test::grabAndSave(&view, name);
      int count = 0, right = 0;
      for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
          if (test::near(image.pixelColor(x, y), ui::weakSpanColor(), 40))
            ++count, right += x > image.width() / 2;
      return std::pair{count, right};
    };
    view.setOverlayLines(lines, 3.0f);
    const auto [with_span, on_the_right] = orangePixels(QStringLiteral("viewport_weak_span"));
    QVERIFY2(with_span > 100, qPrintable(QString::number(with_span)));
    QVERIFY(on_the_right > 0.9 * with_span);  // the last third of a line drawn left to right
    snap.weak_spans = {{}};
    view.setOverlayLines(ui::runOverlayLines(snap, {}, blue), 3.0f);
    QCOMPARE(orangePixels(QStringLiteral("viewport_no_weak_span")).first, 0);
  }
};

QTEST_MAIN(TestSessionsPanel)
#include "test_sessions_panel.moc"
