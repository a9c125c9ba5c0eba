#include "ui/pipeline_controller.h"

#include "pipeline/figures_json.h"

#include <algorithm>

#include <QCoreApplication>
#include <QDir>

#include "eval/ground_truth.h"
#include "eval/trajectory_eval.h"
#include "export/map_export.h"
#include "export/trajectory_export.h"
#include "pipeline/overlap_check.h"
#include "pipeline/parameters.h"
#include "pipeline/report_json.h"
#include "ui/engine_controller.h"

namespace umf {
namespace ui {
namespace {

using pipeline::Stage;

bool atLeast(Stage reached, Stage stage) {
  return reached >= stage;
}

// The truth of every session (simulator output) in the project ENU frame; empty when any
// session has none, since a partial ATE would mislead.
std::vector<Trajectory> loadTruth(const pipeline::Workspace& ws) {
  if (!ws.origin) return {};
  const io::EnuFrame project_frame(*ws.origin);
  std::vector<Trajectory> truth;
  for (const auto& s : ws.sessions) {
    auto gt = eval::readGroundTruth(s.folder);
    if (!gt || gt->poses.size() != s.poses.size()) return {};
    const Eigen::Isometry3d T = eval::enuToEnu(io::EnuFrame(gt->enu_origin), project_frame);
    for (auto& p : gt->poses) p.T_world_body = T * p.T_world_body;
    truth.push_back(std::move(gt->poses));
  }
  return truth;
}

double worstOverlap(const std::vector<eval::PairOverlap>& pairs) {
  double worst = NAN;
  for (const auto& p : pairs)
    if (std::isnan(worst) || p.dz_abs_p95_m > worst) worst = p.dz_abs_p95_m;
  return worst;
}

// The figures of the run's current state that need no map preview (on the worker).
MetricRow stepMetrics(const pipeline::StagedRun& run, const std::vector<Trajectory>& truth,
                      const QString& label, bool with_thickness = true) {
  const auto& r = run.result();
  MetricRow m;
  m.label = label;
  m.stage = r.reached;
  m.scenes = int(r.scenes.size());
  for (const auto& l : r.scene_graph.loops) (l.accepted ? m.loops_accepted : m.loops_rejected)++;
  for (const auto& scene : r.scenes) {
    if (!scene.fine.empty())
      m.cost = (std::isnan(m.cost) ? 0.0 : m.cost) + scene.fine.back().cost_after;
    else if (scene.coarse.ok)
      m.cost = (std::isnan(m.cost) ? 0.0 : m.cost) + scene.coarse.cost_after;
  }
  // Sharpness at a loose planarity test, so that a blurred map's thick planes still count.
  if (with_thickness && atLeast(r.reached, Stage::SceneGraph))
    m.thickness_m = run.mapThickness(0.2);
  if (!truth.empty() && atLeast(r.reached, Stage::Rtk)) {
    const auto error = eval::trajectoryError(r.poses, truth);
    m.ate_m = error.ate_m, m.ate_aligned_m = error.ate_aligned_m;
  }
  return m;
}

size_t fineIterations(const pipeline::StagedRun& run) {
  size_t n = 0;
  for (const auto& scene : run.result().scenes) n = std::max(n, scene.fine.size());
  return n;
}

// Runs the missing stages up to `target` one by one, the fine stage iteration by iteration.
// Every state on the way gets a row in `log`, except the last: the job's snapshot gives its row
// (with the map preview's figures) under `log.final_label`. A `cause` (the user's decision that
// made the job) heads every label.
Expected<void> runRecorded(pipeline::StagedRun& run, Stage target,
                           const std::vector<Trajectory>& truth, ProgressSink& progress,
                           StepLog& log, const QString& cause = {}) {
  std::vector<Stage> stages;
  for (Stage s : {Stage::SceneGraph, Stage::Rtk, Stage::Coarse})
    if (s <= target && !atLeast(run.reached(), s)) stages.push_back(s);
  const bool fine = target == Stage::Fine && !run.fineDone();
  const size_t fine_budget = fine ? size_t(std::max(1, run.options().fine.max_iterations)) : 0;
  const double units = double(stages.size() + fine_budget);
  size_t unit = 0;
  auto next_share = [&] {
    const double a = std::min(1.0, double(unit) / units),
                 b = std::min(1.0, double(unit + 1) / units);
    ++unit;
    return progress.child(a, b);
  };
  auto finish = [&](QString label, bool last) {
    if (!cause.isEmpty()) label = QStringLiteral("%1: %2").arg(cause, label);
    if (last)
      log.final_label = label;
    else
      log.rows.push_back(stepMetrics(run, truth, label));
  };
  for (Stage s : stages) {
    if (progress.cancelled()) return fail(ErrorCode::Cancelled, "cancelled");
    auto share = next_share();
    if (auto ok = run.runUntil(s, share); !ok) return ok;
    finish(PipelineController::stageTitle(s), s == target);
  }
  while (fine && !run.fineDone()) {
    if (progress.cancelled()) return fail(ErrorCode::Cancelled, "fine stage cancelled");
    auto share = next_share();
    auto more = run.stepFine(share);
    if (!more) return tl::unexpected(more.error());
    finish(PipelineController::tr("fine %1").arg(fineIterations(run)), !*more);
  }
  return {};
}

// The map of the run's current poses against the surveyed checkpoints (on the worker).
void checkAgainstCheckpoints(RunSnapshot& snap, const std::vector<io::Session>& sessions,
                             const pipeline::RunResult& r, const CheckpointSet* set,
                             ProgressSink& progress) {
  snap.checkpoints.reset();
  snap.checkpoint_error.clear();
  if (!set || set->points.empty()) return;
  if (!snap.georeferenced) {
    snap.checkpoint_error = QCoreApplication::translate(
        "umf::ui::PipelineController",
        "not evaluated: the map is not georeferenced yet (run the RTK alignment)");
    return;
  }
  auto report = eval::evaluateCheckpoints(sessions, r.poses, set->points, io::EnuFrame(r.origin),
                                          {}, progress);
  if (!report) {
    snap.checkpoint_error = QString::fromStdString(report.error().describe());
    return;
  }
  snap.checkpoints = std::move(*report);
  if (snap.checkpoints->figures.count_v > 0)
    snap.metrics.checkpoint_rmse_v_m = snap.checkpoints->figures.rmse_v_m;
}

// Everything the panels show, copied out of the run (on the worker, after a step).
std::shared_ptr<RunSnapshot> makeSnapshot(const pipeline::StagedRun& run,
                                          const std::vector<io::Session>& sessions,
                                          const std::vector<Trajectory>& truth,
                                          const CheckpointSet* checkpoints,
                                          const RunSnapshot* previous, const QString& label,
                                          bool cancelled, ProgressSink& progress) {
  auto snap = std::make_shared<RunSnapshot>();
  const auto& r = run.result();
  snap->reached = r.reached;
  snap->fine_done = run.fineDone();
  for (const auto& s : sessions) {
    snap->session_names.push_back(QString::fromStdString(s.info.name));
    snap->session_ids.push_back(s.info.id);
    snap->session_start_s.push_back(s.poses.empty() ? 0.0 : s.poses.front().t_s);
  }
  snap->graph = r.scene_graph.graph;
  snap->root_frame = r.scene_graph.root_frame;
  snap->loops = r.scene_graph.loops;
  snap->scenes = r.scenes;
  snap->poses = r.poses;
  snap->warnings = r.warnings;
  snap->stage_timings = r.stage_timings;
  for (size_t s = 0; s < r.rtk.size(); ++s) {
    snap->time_offsets_s.push_back(r.rtk[s].ok ? r.finalClockOffset(int(s)) : 0.0);
    const auto correction = r.clock_corrections_by_coarse.find(int(s));
    snap->clock_corrections_s.push_back(
        correction != r.clock_corrections_by_coarse.end() ? correction->second : std::nan(""));
  }
  for (size_t s = 0; s < r.rtk.size(); ++s) {
    snap->rtk_status.push_back(pipeline::rtkStatus(r, int(s)));
    snap->rtk_rejected_by_check.push_back(r.rtk[s].ok && r.rtk[s].rejected);
    std::vector<std::string> messages;
    for (const auto* f : r.flagsOf(int(s))) messages.push_back(f->message);
    snap->session_flags.push_back(std::move(messages));
  }
  snap->weak_spans.resize(sessions.size());
  for (size_t s = 0; s < r.unheld_spans.size() && s < sessions.size(); ++s)
    for (const auto& span : r.unheld_spans[s])
      if (span.predicted_error_m > run.options().max_unheld_error_m)
        snap->weak_spans[s].push_back({span.first, span.last});
  for (size_t s = 0; s < r.rtk.size(); ++s) {
    const auto& a = r.rtk[s];
    std::vector<float> sigma(r.poses[s].size(), NAN), residual(r.poses[s].size(), NAN);
    if (a.ok)
      for (size_t i = 0; i < a.predictions.size() && i < sigma.size(); ++i) {
        const auto& p = a.predictions[i];
        if (!p.valid) continue;
        sigma[i] = float(std::sqrt(p.variance.mean()));
        residual[i] = float((r.poses[s][i].T_world_body.translation() - p.mean).norm());
      }
    snap->rtk_sigma_m.push_back(std::move(sigma));
    snap->rtk_residual_m.push_back(std::move(residual));
  }
  snap->georeferenced = r.has_origin && !r.scenes.empty();
  for (const auto& scene : r.scenes) snap->georeferenced &= scene.georeferenced;
  for (const auto& kf : r.scene_graph.keyframes.keyframes)
    snap->keyframes.push_back(
        {kf.session, kf.t_s, kf.scan,
         r.poses[size_t(kf.session)][kf.scan].T_world_body.translation().cast<float>()});
  // A cancelled step must leave at once: the map preview and its overlap QA (a second or more
  // of reading scans) stay those of the last completed step until the next one completes.
  const bool reuse_preview = cancelled && previous;
  if (reuse_preview) {
    snap->cloud = previous->cloud;
    snap->overlap = previous->overlap;
    snap->preview_stale = true;
  } else {
    progress.report(0.2, "map preview");
    pipeline::PreviewConfig preview;
    ProgressSink preview_progress = progress.child(0.2, 0.6);
    const auto clouds = pipeline::sessionPreviews(sessions, r.poses, preview, preview_progress);
    for (const auto& c : clouds) snap->cloud.append(c);
    progress.report(0.6, "overlap QA");
    // 2 m DSM cells: the preview keeps every 10th scan at 0.5 m voxels.
    eval::OverlapConfig qa;
    qa.cell_m = 2.0, qa.min_points_cell = 3;
    snap->overlap = eval::overlapQa(clouds, qa);
  }
  // The overlap check's flags, on both sessions of each pair (report.json has the same).
  pipeline::OverlapCheckConfig check;
  check.max_dz_p95_m = run.options().overlap_warning_m;
  if (atLeast(r.reached, Stage::SceneGraph))
    for (const auto& f :
         pipeline::overlapFlags(sessions, r, snap->overlap, check, pipeline::Stage::Export))
      for (int s : {f.session, f.other_session})
        if (s >= 0 && size_t(s) < snap->session_flags.size())
          snap->session_flags[size_t(s)].push_back(f.message);
  if (r.reached == Stage::Rtk)
    snap->overlap_unoptimised = snap->overlap;
  else if (previous && atLeast(r.reached, Stage::Rtk))
    snap->overlap_unoptimised = previous->overlap_unoptimised;
  if (reuse_preview) {
    snap->cloud_before = previous->cloud_before;
    snap->overlap_before = previous->overlap_before;
    snap->before_label = previous->before_label;
  } else if (previous) {
    snap->cloud_before = previous->cloud;
    snap->overlap_before = previous->overlap;
    snap->before_label = previous->metrics.label;
  }
  progress.report(0.8, "metrics");
  snap->metrics = stepMetrics(run, truth, label, !reuse_preview);
  auto& m = snap->metrics;
  if (reuse_preview) m.thickness_m = previous->metrics.thickness_m;
  m.overlap_p95_m = worstOverlap(snap->overlap);
  if (reuse_preview) {
    snap->checkpoints = previous->checkpoints;
    snap->checkpoint_error = previous->checkpoint_error;
    snap->checkpoints_before = previous->checkpoints_before;
    m.checkpoint_rmse_v_m = previous->metrics.checkpoint_rmse_v_m;
  } else {
    progress.report(0.9, "checkpoints");
    checkAgainstCheckpoints(*snap, sessions, r, checkpoints, progress);
    if (previous) snap->checkpoints_before = previous->checkpoints;
  }
  return snap;
}

}  // namespace

PipelineController::PipelineController(EngineController* engine, ProjectDocument* document,
                                       QObject* parent)
    : QObject(parent), engine_(engine), document_(document) {
  connect(document_, &ProjectDocument::changed, this, &PipelineController::onDocumentChanged);
  connect(engine_, &EngineController::finished, this, [this] {
    if (recompute_pending_) recompute();
    if (checkpoints_pending_ && !engine_->busy()) checkCurrentAgainstCheckpoints();
    if (!engine_->busy()) Q_EMIT idle();
  });
}

PipelineController::~PipelineController() = default;

bool PipelineController::busy() const {
  return engine_->busy();
}

QString PipelineController::stageTitle(Stage stage) {
  switch (stage) {
    case Stage::Import:
      return tr("import");
    case Stage::SceneGraph:
      return tr("scene graph");
    case Stage::Rtk:
      return tr("RTK alignment");
    case Stage::Coarse:
      return tr("coarse optimisation");
    case Stage::Fine:
      return tr("fine optimisation");
    case Stage::Export:
      return tr("export");
  }
  return {};
}

pipeline::RunOptions PipelineController::currentOptions(QString* error) const {
  auto options = pipeline::runOptionsFor(document_->project(), workspace_->sessions);
  if (!options) {
    if (error) *error = QString::fromStdString(options.error().describe());
    return {};
  }
  // The own-frame RTK alignment the workspace made on opening, and the cache the CLI shares.
  options->precomputed_own_rtk = &workspace_->own_rtk;
  options->rtk_cache_dir = pipeline::projectCacheDir(workspace_->project_path);
  return *options;
}

void PipelineController::setWorkspace(std::shared_ptr<pipeline::Workspace> workspace) {
  workspace_ = std::move(workspace);
  run_.reset();
  snapshot_.reset();
  history_.clear();
  target_ = Stage::Import;
  recompute_pending_ = false;
  if (!workspace_) return;
  QString error;
  auto options = currentOptions(&error);
  if (!error.isEmpty()) Q_EMIT failed(error);
  run_ = std::make_shared<pipeline::StagedRun>(workspace_->sessions, options);
  truth_ = loadTruth(*workspace_);
  Q_EMIT historyChanged();
}

bool PipelineController::startJob(const QString& title, const QString& label, Step step) {
  if (!run_ || engine_->busy()) return false;
  auto run = run_;
  auto ws = workspace_;
  auto truth = truth_;
  auto checkpoints = checkpoints_;
  auto previous = snapshot_;
  auto result = std::make_shared<std::shared_ptr<RunSnapshot>>();
  auto log = std::make_shared<StepLog>();
  checkpoints_pending_ = false;  // this step checks them
  return engine_->start(
      title,
      [run, ws, truth, checkpoints, previous, result, log, label,
       step](ProgressSink& progress) -> QString {
        ProgressSink step_progress = progress.child(0.0, 0.8);
        auto ok = step(*run, step_progress, *log);
        // Even a failed or cancelled step leaves a consistent state worth showing.
        ProgressSink snap_progress = progress.child(0.8, 1.0);
        const QString name = ok && !log->final_label.isEmpty() ? log->final_label : label;
        *result = makeSnapshot(*run, ws->sessions, truth, checkpoints.get(), previous.get(), name,
                               progress.cancelled(), snap_progress);
        if (!ok) return QString::fromStdString(ok.error().describe());
        return QString();
      },
      [this, result, log](const QString& error) {
        if (!*result) return;
        snapshot_ = *result;
        // The states passed on the way are real states even when the job then failed.
        history_.insert(history_.end(), log->rows.begin(), log->rows.end());
        if (error.isEmpty()) history_.push_back(snapshot_->metrics);
        if (!log->rows.empty() || error.isEmpty()) Q_EMIT historyChanged();
        if (!error.isEmpty()) Q_EMIT failed(error);
        Q_EMIT snapshotChanged(snapshot_);
      });
}

bool PipelineController::runStage(Stage stage) {
  if (stage > target_) target_ = stage;
  return startJob(
      tr("Running the %1").arg(stageTitle(stage)), stageTitle(stage),
      [stage, truth = truth_](pipeline::StagedRun& run, ProgressSink& progress, StepLog& log) {
        return runRecorded(run, stage, truth, progress, log);
      });
}

bool PipelineController::stepFine() {
  target_ = Stage::Fine;
  const int step =
      snapshot_ && !snapshot_->scenes.empty() ? int(snapshot_->scenes.front().fine.size()) + 1 : 1;
  return startJob(tr("Fine iteration %1").arg(step), tr("fine %1").arg(step),
                  [truth = truth_](pipeline::StagedRun& run, ProgressSink& progress,
                                   StepLog& log) -> Expected<void> {
                    // The stages "One Step" runs first are states of their own.
                    if (!atLeast(run.reached(), Stage::Coarse)) {
                      if (auto ok = runRecorded(run, Stage::Coarse, truth, progress, log); !ok)
                        return ok;
                      log.rows.push_back(stepMetrics(run, truth, log.final_label));
                      log.final_label.clear();
                    }
                    auto more = run.stepFine(progress);
                    if (!more) return tl::unexpected(more.error());
                    return {};
                  });
}

bool PipelineController::resetTo(Stage stage) {
  target_ = stage;
  return startJob(tr("Reset to the %1").arg(stageTitle(stage)),
                  tr("reset to %1").arg(stageTitle(stage)),
                  [stage](pipeline::StagedRun& run, ProgressSink&, StepLog&) -> Expected<void> {
                    run.resetTo(stage);
                    return {};
                  });
}

bool PipelineController::runAgain(Stage stage) {
  if (stage > target_) target_ = stage;
  return startJob(
      tr("Running the %1 again").arg(stageTitle(stage)), stageTitle(stage),
      [stage, truth = truth_](pipeline::StagedRun& run, ProgressSink& progress, StepLog& log) {
        run.resetTo(Stage::Import);
        return runRecorded(run, stage, truth, progress, log);
      });
}

bool PipelineController::reverifyLoops(const std::vector<size_t>& loops) {
  if (loops.empty()) return false;
  const Stage target = target_;
  return startJob(tr("Re-verifying %n loop(s) by ICP", nullptr, int(loops.size())),
                  tr("re-verify %n loop(s)", nullptr, int(loops.size())),
                  [loops, target, truth = truth_](pipeline::StagedRun& run, ProgressSink& progress,
                                                  StepLog& log) {
                    if (auto ok = run.reverifyLoops(loops, progress); !ok) return ok;
                    return runRecorded(run, target, truth, progress, log,
                                       tr("re-verify %n loop(s)", nullptr, int(loops.size())));
                  });
}

void PipelineController::onDocumentChanged(ProjectChange change, Stage stage,
                                           const QString& description) {
  if (!run_ || change == ProjectChange::Display || change == ProjectChange::Export ||
      change == ProjectChange::Sessions || change == ProjectChange::Checkpoints)
    return;  // sessions: the main window re-imports; display and export: nothing to redo
  const Stage first = change == ProjectChange::Loops ? Stage::SceneGraph : stage;
  if (!recompute_pending_ || first < invalidated_) invalidated_ = first;
  // Several decisions before the worker is free are recomputed together, under the last name.
  pending_label_ = description;
  recompute_pending_ = true;
  if (!engine_->busy()) recompute();
}

// Applies the project's current decisions and parameters to the run and recomputes the
// stages the user had reached.
void PipelineController::recompute() {
  if (!run_ || engine_->busy()) return;
  QString error;
  const auto options = currentOptions(&error);
  if (!error.isEmpty()) {
    recompute_pending_ = false;
    Q_EMIT failed(error);
    return;
  }
  const Stage first = invalidated_;
  const Stage target = target_;
  const QString cause = pending_label_.isEmpty() ? tr("recompute") : pending_label_;
  const bool started = startJob(
      tr("Recomputing from the %1").arg(stageTitle(first)), cause,
      [options, first, target, cause, truth = truth_](pipeline::StagedRun& run,
                                                      ProgressSink& progress, StepLog& log) {
        if (first == Stage::SceneGraph && atLeast(run.reached(), Stage::SceneGraph)) {
          run.setOptions(options, Stage::Rtk);  // the scene graph itself stays
          if (auto ok = run.setLoopDecisions(options.loop_overrides, options.manual_loops); !ok)
            return ok;
        } else {
          run.setOptions(options, first);
        }
        return runRecorded(run, target, truth, progress, log, cause);
      });
  if (started) recompute_pending_ = false, invalidated_ = Stage::Export;
}

bool PipelineController::exportDeliverables(const project::ExportSettings& settings,
                                            const QString& folder,
                                            std::function<void(const ExportOutcome&)> done) {
  if (!run_ || !snapshot_ || engine_->busy()) return false;
  auto ws = workspace_;
  auto snap = snapshot_;
  auto outcome = std::make_shared<ExportOutcome>();
  const io::Geodetic origin = ws->origin.value_or(io::Geodetic{});
  return engine_->start(
      tr("Exporting to %1").arg(folder),
      [ws, snap, settings, folder, origin, outcome](ProgressSink& progress) -> QString {
        if (!QDir().mkpath(folder)) return tr("%1: cannot create the folder").arg(folder);
        exporter::MapExportOptions mo;
        mo.write_las = settings.las, mo.write_ply = settings.ply;
        mo.per_session = settings.per_session;
        mo.crs = settings.crs == "enu" || !snap->georeferenced ? exporter::CrsChoice::LocalEnu
                                                               : exporter::CrsChoice::Utm;
        const auto inputs = exporter::mapInputs(ws->sessions, snap->poses, snap->time_offsets_s);
        const io::EnuFrame frame(origin);
        const std::string stem = (folder + QStringLiteral("/map")).toStdString();
        if (settings.las || settings.ply) {
          auto result = exporter::exportMap(inputs, frame, mo, stem, progress);
          if (!result) return QString::fromStdString(result.error().describe());
          for (const auto& f : result->files) outcome->files << QString::fromStdString(f);
          outcome->points = result->points;
          outcome->crs = QString::fromStdString(result->crs_name);
          if (result->points_dropped)
            outcome->warnings << QStringLiteral(
                                     "%1 points could not be projected to %2 or stored in the "
                                     "LAS coordinates, dropped")
                                     .arg(result->points_dropped)
                                     .arg(outcome->crs);
          for (const auto& w : result->time_warnings)
            outcome->warnings << QString::fromStdString(w);
        }
        if (settings.trajectories)
          for (size_t s = 0; s < ws->sessions.size(); ++s) {
            const std::string t_stem = folder.toStdString() + "/trajectory_" +
                                       io::safeFileName(snap->session_names[s].toStdString());
            if (auto ok = exporter::exportTrajectory(snap->poses[s], frame, t_stem); !ok)
              return QString::fromStdString(ok.error().describe());
            outcome->files << QString::fromStdString(t_stem + ".txt")
                           << QString::fromStdString(t_stem + ".csv");
          }
        return QString();
      },
      [outcome, done](const QString& error) {
        if (error.isEmpty() && done) done(*outcome);
      });
}

void PipelineController::setCheckpoints(std::shared_ptr<const CheckpointSet> checkpoints) {
  checkpoints_ = std::move(checkpoints);
  checkpoints_pending_ = true;
  if (!engine_->busy()) checkCurrentAgainstCheckpoints();
}

// The current state checked against the (new) checkpoints: a new snapshot, no history row.
void PipelineController::checkCurrentAgainstCheckpoints() {
  checkpoints_pending_ = false;
  if (!run_ || !workspace_ || !snapshot_ || engine_->busy()) return;
  auto run = run_;
  auto ws = workspace_;
  auto checkpoints = checkpoints_;
  auto snap = std::make_shared<RunSnapshot>(*snapshot_);
  engine_->start(
      tr("Checking the map against the checkpoints"),
      [run, ws, checkpoints, snap](ProgressSink& progress) -> QString {
        snap->metrics.checkpoint_rmse_v_m = NAN;
        checkAgainstCheckpoints(*snap, ws->sessions, run->result(), checkpoints.get(), progress);
        return QString();
      },
      [this, snap](const QString& error) {
        if (!error.isEmpty()) return Q_EMIT failed(error);
        snapshot_ = snap;
        if (!history_.empty())
          history_.back().checkpoint_rmse_v_m = snap->metrics.checkpoint_rmse_v_m;
        Q_EMIT historyChanged();
        Q_EMIT snapshotChanged(snapshot_);
      });
}

std::string PipelineController::reportJson() const {
  if (!run_ || !workspace_ || engine_->busy()) return {};
  const auto& r = run_->result();
  pipeline::ReportExtras extras;
  extras.crs = r.has_origin ? "ENU" : "odometry";
  if (snapshot_) {
    extras.overlap = &snapshot_->overlap;
    if (snapshot_->checkpoints) extras.checkpoints = &*snapshot_->checkpoints;
  }
  if (checkpoints_) extras.checkpoints_file = checkpoints_->file;
  return pipeline::fullReportJson(workspace_->sessions, r, run_->options(), extras);
}

std::string PipelineController::reportFiguresJson() const {
  if (!run_ || !workspace_ || engine_->busy()) return {};
  static const std::vector<eval::PairOverlap> none;
  return pipeline::reportFiguresJson(workspace_->sessions, run_->result(),
                                     snapshot_ ? snapshot_->overlap : none);
}

namespace {
// Two keyframes' submaps in a's body frame, b placed by `T_a_b`; session ids 1 (a) and 2 (b).
PointCloud submapPair(const graph::Keyframe& a, const graph::Keyframe& b,
                      const Eigen::Isometry3d& T_a_b) {
  PointCloud out;
  const Eigen::Isometry3f T_a = (a.T_odom_body.inverse() * a.T_odom_submap).cast<float>();
  const Eigen::Isometry3f T_b = (T_a_b * b.T_odom_body.inverse() * b.T_odom_submap).cast<float>();
  for (const auto& p : a.cloud) out.points.push_back(T_a * p), out.session_id.push_back(1);
  for (const auto& p : b.cloud) out.points.push_back(T_b * p), out.session_id.push_back(2);
  return out;
}
}  // namespace

PointCloud PipelineController::loopSubmaps(size_t index, bool after_icp) const {
  if (!run_ || engine_->busy()) return {};
  const auto& sg = run_->result().scene_graph;
  if (index >= sg.loops.size()) return {};
  const auto& loop = sg.loops[index];
  return submapPair(sg.keyframes.keyframes[loop.kf_a], sg.keyframes.keyframes[loop.kf_b],
                    after_icp ? loop.T_a_b : loop.T_a_b_guess);
}

PointCloud PipelineController::keyframePairSubmaps(size_t kf_a, size_t kf_b) const {
  if (!run_ || engine_->busy()) return {};
  const auto& set = run_->result().scene_graph.keyframes.keyframes;
  if (kf_a >= set.size() || kf_b >= set.size()) return {};
  return submapPair(set[kf_a], set[kf_b], currentRelativePose(kf_a, kf_b));
}

Eigen::Isometry3d PipelineController::currentRelativePose(size_t kf_a, size_t kf_b) const {
  if (!run_ || engine_->busy()) return Eigen::Isometry3d::Identity();
  const auto& r = run_->result();
  const auto& set = r.scene_graph.keyframes.keyframes;
  if (kf_a >= set.size() || kf_b >= set.size()) return Eigen::Isometry3d::Identity();
  const auto& a = set[kf_a];
  const auto& b = set[kf_b];
  return r.poses[size_t(a.session)][a.scan].T_world_body.inverse() *
         r.poses[size_t(b.session)][b.scan].T_world_body;
}

}  // namespace ui
}  // namespace umf
