#include "ui/cluster_dialog.h"

#include <QCoreApplication>
#include <QDesktopServices>
#include <QDialogButtonBox>
#include <QDir>
#include <QEvent>
#include <QFileInfo>
#include <QFormLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QSpinBox>
#include <QTableWidget>
#include <QUrl>

#include "pipeline/workspace.h"
#include "ui/project_document.h"

namespace umf {
namespace ui {

ClusterDialog::ClusterDialog(ProjectDocument* document, QWidget* parent)
    : QDialog(parent), document_(document) {
  setObjectName(QStringLiteral("clusterDialog"));
  texts_.set(this, "windowTitle", QT_TR_NOOP("Run on Cluster"));
  output_ = new QLineEdit;
  output_->setObjectName(QStringLiteral("clusterOutput"));
  cache_ = new QLineEdit;
  texts_.set(cache_, "placeholderText", QT_TR_NOOP("the project's .umf-cache"));
  parts_ = new QSpinBox;
  parts_->setRange(1, 4096);
  parts_->setValue(4);
  partition_ = new QLineEdit;
  account_ = new QLineEdit;
  steps_ = new QTableWidget(0, 3);
  steps_->setObjectName(QStringLiteral("clusterSteps"));
  steps_->verticalHeader()->hide();
  steps_->horizontalHeader()->setStretchLastSection(true);
  steps_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  texts_.add(steps_, [this] {
    steps_->setHorizontalHeaderLabels({tr("Step"), tr("Session / part"), tr("State")});
  });
  summary_ = new QLabel;
  summary_->setWordWrap(true);
  log_ = new QPlainTextEdit;
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(2000);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
  auto add_button = [&](const char* text, const char* name, auto slot) {
    auto* b = buttons->addButton(QString(), QDialogButtonBox::ActionRole);
    texts_.set(b, "text", text);
    b->setObjectName(QString::fromLatin1(name));
    connect(b, &QPushButton::clicked, this, slot);
    return b;
  };
  add_button(QT_TR_NOOP("Write Scripts"), "clusterWrite", [this] { writeScripts(); });
  add_button(QT_TR_NOOP("Submit to Slurm"), "clusterSubmit", [this] { submit(); });
  add_button(QT_TR_NOOP("Run Here"), "clusterRunHere", [this] { runHere(); });
  open_ = add_button(QT_TR_NOOP("Open Output Folder"), "clusterOpen",
                     [this] { QDesktopServices::openUrl(QUrl::fromLocalFile(output_->text())); });
  open_->setEnabled(false);
  // The workflow's scene graph is in the project's cache: the project's own run takes it
  // from there and runs the RTK, coarse and fine stages here.
  load_ = add_button(QT_TR_NOOP("Load into Project"), "clusterLoad",
                     [this] { Q_EMIT loadRequested(); });
  load_->setEnabled(false);
  texts_.set(load_, "toolTip",
             QT_TR_NOOP("Runs the project here to the fine stage, its scene graph read from the "
                        "workflow's cache (a workflow on the project's own cache only)"));
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* form = new QFormLayout(this);
  auto row = [&](const char* text, QWidget* field) {
    auto* label = new QLabel;
    texts_.set(label, "text", text);
    form->addRow(label, field);
  };
  row(QT_TR_NOOP("Output folder"), output_);
  row(QT_TR_NOOP("Cache folder (shared)"), cache_);
  row(QT_TR_NOOP("Map parts"), parts_);
  row(QT_TR_NOOP("Slurm partition"), partition_);
  row(QT_TR_NOOP("Slurm account"), account_);
  form->addRow(steps_);
  form->addRow(summary_);
  form->addRow(log_);
  form->addRow(buttons);
  auto append = [this](QProcess& p) { log_->appendPlainText(QString::fromUtf8(p.readAll())); };
  batch_.setProcessChannelMode(QProcess::MergedChannels);
  connect(&batch_, &QProcess::readyRead, this, [this, append] { append(batch_); });
  connect(&batch_, &QProcess::finished, this, [this](int code, QProcess::ExitStatus) {
    log_->appendPlainText(tr("batch finished with exit code %1").arg(code));
    refreshStatus();
  });
  connect(&status_, &QProcess::finished, this, [this](int, QProcess::ExitStatus) {
    showStatus(QString::fromUtf8(status_.readAllStandardOutput()));
  });
  poll_.setInterval(3000);
  connect(&poll_, &QTimer::timeout, this, &ClusterDialog::refreshStatus);
  poll_.start();
  resize(720, 640);
}

void ClusterDialog::changeEvent(QEvent* event) {
  if (event->type() == QEvent::LanguageChange) texts_.retranslate();
  QDialog::changeEvent(event);
}

void ClusterDialog::setOutputFolder(const QString& folder) {
  output_->setText(folder);
}

void ClusterDialog::setParts(int parts) {
  parts_->setValue(parts);
}

QString ClusterDialog::logText() const {
  return log_->toPlainText();
}

QString ClusterDialog::cliPath() {
  if (qEnvironmentVariableIsSet("UMF_CLI")) return qEnvironmentVariable("UMF_CLI");  // tests
  return QDir(QCoreApplication::applicationDirPath()).filePath(QStringLiteral("uav-mapfusion-cli"));
}

QStringList ClusterDialog::commonArguments() const {
  QStringList args = {QStringLiteral("batch"),   document_->path(),
                      QStringLiteral("--out"),   output_->text(),
                      QStringLiteral("--tiles"), QString::number(parts_->value())};
  if (!cache_->text().isEmpty()) args << QStringLiteral("--cache") << cache_->text();
  return args;
}

bool ClusterDialog::startBatch(const QStringList& engine_arguments) {
  if (busy()) {
    summary_->setText(tr("A workflow command is still running"));
    return false;
  }
  // The steps read the project file, not the window: unsaved decisions would be missed.
  if (document_->path().isEmpty() || document_->isModified()) {
    summary_->setText(tr("Save the project first: the workflow reads the project file"));
    return false;
  }
  if (output_->text().isEmpty()) {
    summary_->setText(tr("Choose an output folder first"));
    return false;
  }
  if (!QFileInfo::exists(cliPath())) {
    summary_->setText(tr("%1 is missing: it runs the workflow").arg(cliPath()));
    return false;
  }
  QStringList args = commonArguments() + engine_arguments;
  log_->appendPlainText(QStringLiteral("$ uav-mapfusion-cli ") + args.join(QLatin1Char(' ')));
  batch_.start(cliPath(), args);
  return batch_.waitForStarted(10000);
}

bool ClusterDialog::writeScripts() {
  return startBatch({QStringLiteral("--engine"), QStringLiteral("slurm")});
}

bool ClusterDialog::submit() {
  QStringList args = {QStringLiteral("--engine"), QStringLiteral("slurm"),
                      QStringLiteral("--submit")};
  if (!partition_->text().isEmpty()) args << QStringLiteral("--partition") << partition_->text();
  if (!account_->text().isEmpty()) args << QStringLiteral("--account") << account_->text();
  return startBatch(args);
}

bool ClusterDialog::runHere() {
  return startBatch(
      {QStringLiteral("--engine"), QStringLiteral("local"), QStringLiteral("--quiet")});
}

void ClusterDialog::refreshStatus() {
  if (status_.state() != QProcess::NotRunning || document_->path().isEmpty() ||
      output_->text().isEmpty() || !QFileInfo::exists(cliPath()))
    return;
  status_.start(cliPath(), commonArguments() << QStringLiteral("--status"));
}

void ClusterDialog::showStatus(const QString& output) {
  // "<step> <index> <done|missing> <key> <output>" per step, then "N of M steps done…".
  static const QRegularExpression step_line(
      QStringLiteral("^(prepare|verify-loops|solve|export|merge)\\s+(\\d+)\\s+(done|missing)\\s"));
  steps_->setRowCount(0);
  QString last;
  for (const QString& line : output.split(QLatin1Char('\n'), Qt::SkipEmptyParts)) {
    last = line;
    const auto m = step_line.match(line);
    if (!m.hasMatch()) continue;
    const int r = steps_->rowCount();
    steps_->insertRow(r);
    steps_->setItem(r, 0, new QTableWidgetItem(m.captured(1)));
    steps_->setItem(r, 1, new QTableWidgetItem(m.captured(2)));
    const bool done = m.captured(3) == QStringLiteral("done");
    auto* state = new QTableWidgetItem(done ? tr("done") : tr("missing"));
    state->setForeground(done ? QColor(40, 140, 60) : QColor(190, 90, 30));
    steps_->setItem(r, 2, state);
  }
  const bool was_complete = complete_;
  complete_ = last.contains(QStringLiteral("complete"));
  open_->setEnabled(complete_);
  load_->setEnabled(complete_ && cache_->text().isEmpty());
  summary_->setText(
      complete_ ? tr("Complete: map, poses and report.json are in %1").arg(output_->text()) : last);
  if (complete_ && !was_complete) Q_EMIT completed(output_->text());
}

}  // namespace ui
}  // namespace umf
