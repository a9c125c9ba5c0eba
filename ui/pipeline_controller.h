#pragma once
// Drives the engine's StagedRun for the open project on the worker thread: run a stage, step
// the fine stage, reset to an earlier stage, and recompute what a user decision invalidated
// (decisions made while a job runs are applied when it ends). After every job it hands the
// GUI a snapshot: plain copies of what the panels show (loops, scene graph, poses, the map
// preview before and after, overlap QA, metrics), so no panel ever reads engine state that
// the worker may be changing.
#include <QObject>
#include <QString>
#include <QStringList>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "common/point_cloud.h"
#include "eval/overlap_qa.h"
#include "graph/loops.h"
#include "graph/root_frame.h"
#include "graph/session_graph.h"
#include "pipeline/run.h"
#include "pipeline/workspace.h"
#include "ui/project_document.h"

namespace umf {
namespace ui {

class EngineController;

/// The figures the user watches change, one row per computed state.
struct MetricRow {
  QString label;  ///< what produced the state ("coarse", "fine 2", "reject loop …")
  pipeline::Stage stage = pipeline::Stage::Import;
  int loops_accepted = 0, loops_rejected = 0, scenes = 0;
  double cost = NAN;         ///< final cost of the last optimisation step
  double thickness_m = NAN;  ///< mean plane thickness of the map (sharpness)
  double ate_m = NAN;        ///< against the simulator's truth, when the sessions have it
  double ate_aligned_m = NAN;
  double overlap_p95_m = NAN;        ///< worst pair's 95 % |DSM difference|
  double checkpoint_rmse_v_m = NAN;  ///< against the surveyed checkpoints, when given
};

struct KeyframeView {
  int session = 0;
  double t_s = 0.0;
  size_t scan = 0;
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  ///< current pose, display frame
};

struct RunSnapshot {
  pipeline::Stage reached = pipeline::Stage::Import;
  bool fine_done = false;
  std::vector<QString> session_names;
  std::vector<int> session_ids;
  /// Per session: its first scan's time on its odometry clock (labels are relative to it).
  std::vector<double> session_start_s;
  graph::SessionGraph graph;
  graph::RootFrameStatistics root_frame;  ///< the loop-only pose graph after the rigid BFS
  std::vector<graph::Loop> loops;
  std::vector<KeyframeView> keyframes;
  std::vector<pipeline::SceneOutcome> scenes;  ///< statistics of every optimisation step
  std::vector<Trajectory> poses;               ///< per session, current
  PointCloud cloud;                            ///< current map preview, session ids set
  PointCloud cloud_before;                     ///< the preview before the last step
  /// The preview (and overlap QA) is the last completed step's: this one was cancelled.
  bool preview_stale = false;
  QString before_label;
  std::vector<eval::PairOverlap> overlap, overlap_before;
  /// The QA of the RTK-stage georeference, before any optimisation (kept across steps).
  std::vector<eval::PairOverlap> overlap_unoptimised;
  MetricRow metrics;
  std::vector<std::string> warnings;
  StageTimings stage_timings;  ///< every stage and sub-stage run so far
  /// Per session: t_rtk + offset = t_odometry, the offset the map uses (the RTK stage's plus
  /// the coarse graph's correction), and that correction (NaN where it made none).
  std::vector<double> time_offsets_s;
  std::vector<double> clock_corrections_s;
  std::vector<std::string> rtk_status;  ///< per session: pipeline::rtkStatus
  /// Per session: the messages of the self-check flags that concern it (empty: none).
  std::vector<std::vector<std::string>> session_flags;
  /// Per session: the scan ranges (first, last) its weakly_held flag is about — held by no
  /// fixed RTK and no loop, their odometry's predicted error over the limit.
  std::vector<std::vector<std::pair<size_t, size_t>>> weak_spans;
  /// Per session: its RTK was rejected by its own self-check (the user may keep it).
  std::vector<bool> rtk_rejected_by_check;
  /// Per session and scan: the RTK prediction's σ (m, RMS over the axes; NaN without RTK)
  /// and the distance of the current pose from the RTK mean (m).
  std::vector<std::vector<float>> rtk_sigma_m, rtk_residual_m;
  bool georeferenced = false;  ///< every scene is in the project ENU frame
  /// The map of this step and of the step before against the surveyed checkpoints (when the
  /// project has them and the map is georeferenced); `checkpoint_error`: why not evaluated.
  std::optional<eval::CheckpointReport> checkpoints, checkpoints_before;
  QString checkpoint_error;
};

/// What a job passed on its way to its final state: a metrics row per stage or fine iteration
/// (the final state's row comes from its snapshot), and the final state's name.
struct StepLog {
  std::vector<MetricRow> rows;
  QString final_label;  ///< empty: the job's own label
};

/// The project's surveyed checkpoints as read from their file.
struct CheckpointSet {
  std::vector<io::Checkpoint> points;
  std::string file;
};

/// What the export writes and where; the summary lists the files.
struct ExportOutcome {
  QStringList files;
  quint64 points = 0;
  QString crs;
  QStringList warnings;  ///< points dropped (not projectable), LAS time base, ...
};

class PipelineController : public QObject {
  Q_OBJECT
 public:
  PipelineController(EngineController* engine, ProjectDocument* document,
                     QObject* parent = nullptr);
  ~PipelineController() override;

  /// The opened sessions (the workspace owns them); the run starts from the import stage.
  void setWorkspace(std::shared_ptr<pipeline::Workspace> workspace);
  std::shared_ptr<pipeline::Workspace> workspace() const { return workspace_; }
  std::shared_ptr<const RunSnapshot> snapshot() const { return snapshot_; }
  const std::vector<MetricRow>& history() const { return history_; }
  bool hasTruth() const { return !truth_.empty(); }
  bool busy() const;
  /// The furthest stage the user asked for; recomputations go back up to it.
  pipeline::Stage target() const { return target_; }

  /// Runs the missing stages up to `stage` (Fine: to convergence). False when busy.
  bool runStage(pipeline::Stage stage);
  bool stepFine();
  bool resetTo(pipeline::Stage stage);
  /// Every stage again, from the scene graph up to `stage`: what the project's cache holds
  /// (a batch workflow's scene graph, the RTK alignments) is taken from it. False when busy.
  bool runAgain(pipeline::Stage stage);
  /// ICP again for these loops (snapshot indices) with the current parameters, then the
  /// stages up to the target recomputed. Not an undoable decision: a fresh measurement.
  bool reverifyLoops(const std::vector<size_t>& loops);
  /// The two submaps of a loop in keyframe a's body frame, b placed by ICP or by the
  /// descriptor's guess; session ids 1 (a) and 2 (b). Only while idle (else empty).
  PointCloud loopSubmaps(size_t loop, bool after_icp) const;
  /// Two keyframes' submaps in a's body frame, b placed at its current pose relative to a (what
  /// ICP would start from for a manual loop); session ids 1 (a) and 2 (b). Empty while busy.
  PointCloud keyframePairSubmaps(size_t keyframe_a, size_t keyframe_b) const;
  /// The current pose of b relative to a, the guess for a manual loop between them.
  Eigen::Isometry3d currentRelativePose(size_t keyframe_a, size_t keyframe_b) const;

  /// Writes the map (LAS / PLY, merged or per session) and the trajectories with the current
  /// poses into `folder` on the worker; `done` gets the outcome. False when busy.
  bool exportDeliverables(const project::ExportSettings& settings, const QString& folder,
                          std::function<void(const ExportOutcome&)> done);

  /// The surveyed checkpoints every later step is checked against (null or empty: none); the
  /// current state is checked at once when idle, else when the running step ends.
  void setCheckpoints(std::shared_ptr<const CheckpointSet> checkpoints);
  std::shared_ptr<const CheckpointSet> checkpoints() const { return checkpoints_; }

  /// The run's report.json text as it stands (the accuracy report's input); empty while busy
  /// or before a run.
  std::string reportJson() const;
  /// figures.json's text for the same state (the report's RTK and overlap figures).
  std::string reportFiguresJson() const;

  static QString stageTitle(pipeline::Stage stage);

 Q_SIGNALS:
  void snapshotChanged(std::shared_ptr<const umf::ui::RunSnapshot> snapshot);
  void historyChanged();
  void failed(const QString& message);
  void idle();

 private:
  using Step = std::function<Expected<void>(pipeline::StagedRun&, ProgressSink&, StepLog&)>;
  bool startJob(const QString& title, const QString& label, Step step);
  void onDocumentChanged(ProjectChange change, pipeline::Stage stage, const QString& description);
  void recompute();
  void checkCurrentAgainstCheckpoints();
  pipeline::RunOptions currentOptions(QString* error) const;

  EngineController* engine_;
  ProjectDocument* document_;
  std::shared_ptr<pipeline::Workspace> workspace_;
  std::shared_ptr<pipeline::StagedRun> run_;
  std::vector<Trajectory> truth_;  ///< per session in the project ENU frame (may be empty)
  std::shared_ptr<const RunSnapshot> snapshot_;
  std::vector<MetricRow> history_;
  pipeline::Stage target_ = pipeline::Stage::Import;
  bool recompute_pending_ = false;
  pipeline::Stage invalidated_ = pipeline::Stage::Export;  ///< earliest stage to redo
  QString pending_label_;
  std::shared_ptr<const CheckpointSet> checkpoints_;
  bool checkpoints_pending_ = false;  ///< set while busy: check once the worker is free
};

}  // namespace ui
}  // namespace umf
