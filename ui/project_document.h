#pragma once
// The open project as the user edits it: the project file's content, its path, and an undo
// stack through which every user decision goes (loops accepted / rejected / added, parameter
// edits, sessions added / removed / fixed / shown, export settings). Each command keeps the
// project before and after (a project is small: no point or pose data), so undo is exact. The
// document says what a change invalidates; the pipeline controller acts on it.
#include <QObject>
#include <QString>
#include <QStringList>
#include <functional>

#include "pipeline/run.h"
#include "project/project.h"

class QUndoStack;
class QTimer;

namespace umf {
namespace ui {

enum class ProjectChange {
  Loops,        ///< loop decisions: re-resolve the scene graph, RTK onwards recomputed
  Parameters,   ///< stage parameters: that stage onwards recomputed
  Sessions,     ///< sessions added or removed: re-import
  Fixed,        ///< sessions held constant: coarse onwards recomputed
  ForceRtk,     ///< a rejected session's RTK kept: RTK onwards recomputed
  Display,      ///< visibility and colour only
  Export,       ///< export settings only
  Checkpoints,  ///< the surveyed checkpoints file: re-read and re-evaluated, nothing recomputed
};

class ProjectDocument : public QObject {
  Q_OBJECT
 public:
  explicit ProjectDocument(QObject* parent = nullptr);
  ~ProjectDocument() override;

  QUndoStack* undoStack() const { return undo_; }
  const project::Project& project() const { return project_; }
  QString path() const { return path_; }
  bool isModified() const;
  /// A new document content (opened or created): the undo history starts empty and clean.
  void reset(const project::Project& project, const QString& path);
  /// Writes the project (atomically) and marks the document clean; removes the autosave.
  bool save(const QString& path, QString* error);
  /// Marks the content as not saved (e.g. recovered from an autosave).
  void markModified();
  /// Writes `<path>.autosave` when modified; false (with the reason) when that failed.
  bool autosaveNow(QString* error);
  void setAutosaveInterval(int milliseconds);

  // User decisions; each is one undoable command.
  void setLoopDecision(const project::LoopDecision& decision, const QString& text);
  void clearLoopDecision(const project::LoopDecision& loop, const QString& text);
  void setParameter(const QString& group, const QString& name, double value, bool flag);
  void setSessionFixed(int id, bool fixed);
  void setSessionForceRtk(int id, bool force);
  void setSessionVisible(int id, bool visible);
  /// 0x00RRGGBB; 0 returns the session to its palette colour.
  void setSessionColor(int id, uint32_t rgb);
  void addSessions(const QStringList& folders);
  void removeSession(int id);
  void setExportSettings(const project::ExportSettings& settings);
  /// The surveyed checkpoints file (absolute; empty: none).
  void setCheckpointsPath(const QString& path);

  /// Applies a whole new project content as one command (used by the commands).
  void applyEdit(const project::Project& after, ProjectChange change, pipeline::Stage stage,
                 const QString& text, int merge_id = -1);

 Q_SIGNALS:
  /// The content changed (by a command, undo or redo); `stage`: the first stage invalidated
  /// (parameters and fixed sessions).
  void changed(umf::ui::ProjectChange change, umf::pipeline::Stage stage,
               const QString& description);
  void modifiedChanged(bool modified);
  void autosaved(const QString& path);

 private:
  friend class ProjectEditCommand;
  void editSession(int id, const std::function<void(project::SessionEntry&)>& edit,
                   ProjectChange change, pipeline::Stage stage, const QString& text);
  void setContent(const project::Project& content, ProjectChange change, pipeline::Stage stage,
                  const QString& description);

  QUndoStack* undo_ = nullptr;
  QTimer* autosave_timer_ = nullptr;
  project::Project project_;
  QString path_;
};

}  // namespace ui
}  // namespace umf
