#include "ui/project_document.h"

#include <QFileInfo>
#include <QTimer>
#include <QUndoCommand>
#include <QUndoStack>
#include <functional>

#include "pipeline/parameters.h"

namespace umf {
namespace ui {

/// One user decision: the project before and after it.
class ProjectEditCommand : public QUndoCommand {
 public:
  ProjectEditCommand(ProjectDocument* document, project::Project before, project::Project after,
                     ProjectChange change, pipeline::Stage stage, const QString& text, int merge_id)
      : QUndoCommand(text),
        document_(document),
        before_(std::move(before)),
        after_(std::move(after)),
        change_(change),
        stage_(stage),
        merge_id_(merge_id) {}

  void undo() override {
    document_->setContent(before_, change_, stage_, ProjectDocument::tr("Undo: %1").arg(text()));
  }
  void redo() override { document_->setContent(after_, change_, stage_, text()); }
  int id() const override { return merge_id_; }
  // Consecutive edits of one parameter (a spin box being stepped) become one undo step.
  bool mergeWith(const QUndoCommand* other) override {
    const auto* o = static_cast<const ProjectEditCommand*>(other);
    if (o->merge_id_ != merge_id_ || o->stage_ != stage_) return false;
    after_ = o->after_;
    return true;
  }

 private:
  ProjectDocument* document_;
  project::Project before_, after_;
  ProjectChange change_;
  pipeline::Stage stage_;
  int merge_id_;
};

ProjectDocument::ProjectDocument(QObject* parent) : QObject(parent) {
  undo_ = new QUndoStack(this);
  connect(undo_, &QUndoStack::cleanChanged, this,
          [this](bool clean) { Q_EMIT modifiedChanged(!clean); });
  autosave_timer_ = new QTimer(this);
  autosave_timer_->setInterval(60'000);
  connect(autosave_timer_, &QTimer::timeout, this, [this] { autosaveNow(nullptr); });
  autosave_timer_->start();
}

ProjectDocument::~ProjectDocument() = default;

bool ProjectDocument::isModified() const {
  return !undo_->isClean();
}

void ProjectDocument::reset(const project::Project& project, const QString& path) {
  project_ = project;
  path_ = path;
  undo_->clear();
  undo_->setClean();
  Q_EMIT modifiedChanged(false);
}

bool ProjectDocument::save(const QString& path, QString* error) {
  project::Project copy = project_;
  if (copy.name == "untitled" || copy.name.empty())
    copy.name = QFileInfo(path).completeBaseName().section('.', 0, 0).toStdString();
  if (auto ok = project::saveProject(copy, path.toStdString()); !ok) {
    if (error) *error = QString::fromStdString(ok.error().describe());
    return false;
  }
  if (!path_.isEmpty()) project::discardRecovery(path_.toStdString());
  project_.name = copy.name;
  path_ = path;
  undo_->setClean();
  return true;
}

void ProjectDocument::markModified() {
  undo_->resetClean();
  Q_EMIT modifiedChanged(true);
}

bool ProjectDocument::autosaveNow(QString* error) {
  if (!isModified() || path_.isEmpty()) return true;
  if (auto ok = project::autosave(project_, path_.toStdString()); !ok) {
    if (error) *error = QString::fromStdString(ok.error().describe());
    return false;
  }
  Q_EMIT autosaved(QString::fromStdString(project::autosavePath(path_.toStdString())));
  return true;
}

void ProjectDocument::setAutosaveInterval(int milliseconds) {
  autosave_timer_->setInterval(milliseconds);
}

void ProjectDocument::setContent(const project::Project& content, ProjectChange change,
                                 pipeline::Stage stage, const QString& description) {
  project_ = content;
  Q_EMIT changed(change, stage, description);
}

void ProjectDocument::applyEdit(const project::Project& after, ProjectChange change,
                                pipeline::Stage stage, const QString& text, int merge_id) {
  undo_->push(new ProjectEditCommand(this, project_, after, change, stage, text, merge_id));
}

void ProjectDocument::setLoopDecision(const project::LoopDecision& decision, const QString& text) {
  project::Project after = project_;
  std::erase_if(after.loop_decisions,
                [&](const project::LoopDecision& d) { return d.sameLoop(decision); });
  after.loop_decisions.push_back(decision);
  applyEdit(after, ProjectChange::Loops, pipeline::Stage::SceneGraph, text);
}

void ProjectDocument::clearLoopDecision(const project::LoopDecision& loop, const QString& text) {
  project::Project after = project_;
  const auto removed = std::erase_if(
      after.loop_decisions, [&](const project::LoopDecision& d) { return d.sameLoop(loop); });
  if (removed == 0) return;
  applyEdit(after, ProjectChange::Loops, pipeline::Stage::SceneGraph, text);
}

void ProjectDocument::setParameter(const QString& group, const QString& name, double value,
                                   bool flag) {
  const auto* spec = pipeline::findParameter(group.toStdString(), name.toStdString());
  if (!spec) return;
  project::Project after = project_;
  pipeline::RunOptions defaults;
  auto& values = after.parameters[spec->group];
  if (value == pipeline::parameterValue(*spec, defaults))
    values.erase(spec->name);  // the project keeps only values that differ from the defaults
  else if (flag)
    values[spec->name] = value != 0.0;
  else
    values[spec->name] = value;
  if (values.empty()) after.parameters.erase(spec->group);
  if (after.parameters == project_.parameters) return;
  // One merge id per parameter, so that stepping a spin box is one undo step.
  const int merge_id =
      1000 + int(std::hash<std::string>{}(spec->group + "." + spec->name) % 100000);
  applyEdit(after, ProjectChange::Parameters, spec->stage,
            tr("Set %1 to %2").arg(QString::fromStdString(spec->label)).arg(value), merge_id);
}

// One session entry changed as one decision.
void ProjectDocument::editSession(int id, const std::function<void(project::SessionEntry&)>& edit,
                                  ProjectChange change, pipeline::Stage stage,
                                  const QString& text) {
  project::Project after = project_;
  for (auto& s : after.sessions)
    if (s.id == id) edit(s);
  applyEdit(after, change, stage, text);
}

void ProjectDocument::setSessionFixed(int id, bool fixed) {
  editSession(
      id, [fixed](auto& s) { s.fixed = fixed; }, ProjectChange::Fixed, pipeline::Stage::Coarse,
      fixed ? tr("Hold session %1 fixed").arg(id) : tr("Release session %1").arg(id));
}

void ProjectDocument::setSessionForceRtk(int id, bool force) {
  editSession(
      id, [force](auto& s) { s.force_rtk = force; }, ProjectChange::ForceRtk, pipeline::Stage::Rtk,
      force ? tr("Keep the rejected RTK of session %1").arg(id)
            : tr("Leave out the rejected RTK of session %1").arg(id));
}

void ProjectDocument::setSessionVisible(int id, bool visible) {
  editSession(
      id, [visible](auto& s) { s.visible = visible; }, ProjectChange::Display,
      pipeline::Stage::Export,
      visible ? tr("Show session %1").arg(id) : tr("Hide session %1").arg(id));
}

void ProjectDocument::setSessionColor(int id, uint32_t rgb) {
  editSession(
      id, [rgb](auto& s) { s.color = rgb; }, ProjectChange::Display, pipeline::Stage::Export,
      tr("Colour session %1").arg(id));
}

void ProjectDocument::addSessions(const QStringList& folders) {
  project::Project after = project_;
  for (const QString& folder : folders) {
    const std::string path = QFileInfo(folder).absoluteFilePath().toStdString();
    const bool present = std::any_of(after.sessions.begin(), after.sessions.end(),
                                     [&](const auto& s) { return s.path == path; });
    if (present) continue;
    project::SessionEntry entry;
    entry.path = path;
    entry.id = after.nextFreeSessionId();
    after.sessions.push_back(entry);
  }
  if (after.sessions.size() == project_.sessions.size()) return;
  applyEdit(
      after, ProjectChange::Sessions, pipeline::Stage::Import,
      tr("Add %n session(s)", nullptr, int(after.sessions.size() - project_.sessions.size())));
}

void ProjectDocument::removeSession(int id) {
  project::Project after = project_;
  std::erase_if(after.sessions, [&](const auto& s) { return s.id == id; });
  // Decisions about its loops go with it (and come back on undo).
  std::erase_if(after.loop_decisions,
                [&](const auto& d) { return d.session_a == id || d.session_b == id; });
  if (after.sessions.size() == project_.sessions.size()) return;
  applyEdit(after, ProjectChange::Sessions, pipeline::Stage::Import,
            tr("Remove session %1").arg(id));
}

void ProjectDocument::setExportSettings(const project::ExportSettings& settings) {
  project::Project after = project_;
  after.export_settings = settings;
  applyEdit(after, ProjectChange::Export, pipeline::Stage::Export, tr("Change export settings"));
}

void ProjectDocument::setCheckpointsPath(const QString& path) {
  project::Project after = project_;
  after.checkpoints_path = path.toStdString();
  if (after.checkpoints_path == project_.checkpoints_path) return;
  applyEdit(after, ProjectChange::Checkpoints, pipeline::Stage::Export,
            path.isEmpty() ? tr("Remove the checkpoints")
                           : tr("Use the checkpoints %1").arg(QFileInfo(path).fileName()));
}

}  // namespace ui
}  // namespace umf
