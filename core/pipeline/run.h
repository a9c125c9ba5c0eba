#pragma once
// The whole pipeline, headless: import (done by the caller) → scene graph → RTK alignment →
// coarse → fine → outputs. Each stage's result is kept so that the GUI can show it and the
// ablation can stop after any stage. Plain data in, plain data out.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/progress.h"
#include "common/stage_timing.h"
#include "eval/checkpoint_eval.h"
#include "eval/held_spans.h"
#include "graph/scene_graph.h"
#include "io/session.h"
#include "optim/fine.h"
#include "optim/pose_graph.h"
#include "rtk/own_frames.h"
#include "rtk/time_alignment.h"

namespace umf::pipeline {

enum class Stage { Import, SceneGraph, Rtk, Coarse, Fine, Export };
Expected<Stage> parseStage(const std::string& name);
const char* stageName(Stage stage);
/// The stage run before `stage` (Import for Import): what must be done for `stage` to start.
Stage previousStage(Stage stage);
/// The stage a timing entry belongs to: the part of its name before '/' ("fine/iteration 2").
Stage stageOfTiming(const StageTiming& timing);

struct ManualLoop {
  int session_a = 0, session_b = 0;   ///< session indices
  double time_a = 0.0, time_b = 0.0;  ///< the keyframes nearest these times are used
  Eigen::Isometry3d guess_T_a_b = Eigen::Isometry3d::Identity();
};

struct RunOptions {
  Stage until = Stage::Export;
  bool use_rtk = true;         ///< false: LiDAR-only (odometry and loops)
  bool time_alignment = true;  ///< false: RTK with its raw timestamps …
  double nominal_clock_offset_s =
      0.0;  ///< … shifted by this known offset (e.g. GPS−UTC leap seconds)
  graph::SceneGraphConfig scene_graph;
  rtk::TimeAlignmentConfig rtk;
  optim::CoarseConfig coarse;
  optim::FineConfig fine;
  std::vector<graph::LoopOverride> loop_overrides;
  /// Loops the user added: verified by ICP from the guess, then kept against RANSAC.
  std::vector<ManualLoop> manual_loops;
  std::vector<int> fixed_sessions;  ///< session indices the optimiser holds constant
  /// Fault injection for the robustness benchmark and its tests: seconds added to the clock
  /// offset the RTK stage estimates for a session (index), as if the estimator had failed; the
  /// self-check then judges the result like any other.
  std::map<int, double> injected_clock_error_s;
  /// Session indices whose RTK the user keeps although its self-check rejected it.
  std::vector<int> forced_rtk_sessions;
  /// A session pair whose DSM heights differ by more than this in the overlap (95 % of |dz|).
  double overlap_warning_m = 0.5;
  /// A stretch of a session held by no fixed RTK and no loop whose odometry may drift more
  /// than this there (eval::unheldSpans) is flagged `weakly_held`.
  double max_unheld_error_m = 0.2;
  std::optional<io::Geodetic> enu_origin;  ///< default: the root session's first RTK fix
  /// A scene graph computed before on the same sessions (the ablation reuses one); the
  /// loop overrides are applied to a copy of it.
  const graph::SceneGraphResult* precomputed_scene_graph = nullptr;
  /// The sessions' own-frame RTK alignment computed before (the GUI's workspace, the
  /// ablation's first run): used when it was aligned with this run's options and origin.
  const rtk::OwnFrameRtk* precomputed_own_rtk = nullptr;
  /// Where the own-frame alignment is cached per session (a project's `.umf-cache`, shared by
  /// the GUI and the CLI); empty: not cached.
  std::string rtk_cache_dir;
  /// Take the scene graph from that cache when the batch workflow left it there for these
  /// sessions and parameters (pipeline/scene_graph_cache); false: always compute it.
  bool reuse_workflow_scene_graph = true;
};

/// A self-check that failed, with the figure behind it: report.json's `flags` (first lines),
/// the Sessions table's red row and the log.
struct Flag {
  /// rtk_suspect, rtk_rejected, rtk_forced, clock_offset_uncertain, rtk_loop_disagreement,
  /// rtk_bias_corrected, weakly_held, overlap_disagreement, overlap_without_loop,
  /// checkpoints_too_few, checkpoints_uncovered
  std::string code;
  int session = -1, other_session = -1;  ///< session indices; -1: none
  double figure = 0.0;
  std::string unit;
  std::string message;
  Stage stage = Stage::Import;  ///< the stage that raised it (dropped when it is redone)
};

/// How one session of a solved scene sits with the others: the median translation error of
/// the inter-session loops that touch it, and the RMS of its RTK residuals whitened by their σ.
struct SessionConsistency {
  int session = 0;  ///< index
  size_t inter_loops = 0, rtk_factors = 0;
  double loop_error_m = 0.0, rtk_whitened_rms = 0.0;
};

struct SceneOutcome {
  int id = 0, root = 0;        ///< root: session index
  std::vector<int> sessions;   ///< session indices
  bool georeferenced = false;  ///< poses in the project ENU frame; else the root's odometry frame
  Eigen::Isometry3d T_enu_root = Eigen::Isometry3d::Identity();
  double rtk_fit_rmse_m = 0.0;
  optim::StepResult coarse;
  std::vector<SessionConsistency> consistency;  ///< after the (last) coarse solve
  std::vector<optim::StepResult> fine;
  std::vector<size_t> keyframes;  ///< global keyframe index of each problem keyframe
};

struct RunResult {
  io::Geodetic origin;
  bool has_origin = false;
  Stage reached = Stage::Import;
  /// Each session's RTK aligned in its own odometry frame (StagedRun::alignOwnFrames): the
  /// input of the scene graph's RTK prior and of the RTK stage, which moves it into the root
  /// frame. Not computed without RTK, or when the scene graph was given and this was not.
  rtk::OwnFrameRtk own_rtk;
  graph::SceneGraphResult scene_graph;
  std::vector<rtk::SessionRtkResult> rtk;  ///< per session (ok = false when not used)
  std::vector<SceneOutcome> scenes;
  std::vector<Trajectory> initial_poses;  ///< per session after the scene graph + georeference
  std::vector<Trajectory> coarse_poses;   ///< per session after the coarse stage
  std::vector<Trajectory> poses;          ///< per session, final
  std::map<std::string, double> timings_s;
  /// Every stage and sub-stage in run order, "stage/part" (wall, CPU, items): the timing
  /// report of report.json, the CLI and the GUI's log.
  StageTimings stage_timings;
  std::vector<std::string> warnings;
  std::vector<Flag> flags;
  /// Sessions whose RTK the coarse stage left out because it disagreed with their loops.
  std::vector<int> rtk_dropped_by_coarse;
  /// Sessions whose RTK the coarse stage found offset by a constant (ENU, m) and corrected.
  std::map<int, Eigen::Vector3d> rtk_bias_by_coarse;
  /// Sessions whose clock offset the coarse graph corrected: the correction (s), added to the
  /// RTK stage's offset (rtk[s].offset_s) and applied to its RTK in the fine stage.
  std::map<int, double> clock_corrections_by_coarse;
  /// The clock offset a session's RTK is finally used at: the RTK stage's plus the coarse
  /// graph's correction.
  double finalClockOffset(int s) const;
  /// Per session after the coarse solve: the stretches held by no fixed RTK and no loop, with
  /// the error its odometry may have there (empty before the coarse stage or without RTK).
  std::vector<std::vector<eval::UnheldSpan>> unheld_spans;
  /// The final map against the surveyed checkpoints (set by writeRunOutputs when given).
  std::optional<eval::AccuracyFigures> checkpoint_figures;
  /// The flags about session `s` (index), in the order raised.
  std::vector<const Flag*> flagsOf(int s) const;
};

/// Adds `entries` to the result's stage timings, each replacing an earlier entry of the same
/// name (a re-run step).
void recordTimings(RunResult& result, const StageTimings& entries);

/// The pipeline one stage at a time, for the GUI and the CLI alike: each stage runs on the
/// results of the ones before it, `resetTo` discards everything downstream of a stage, and a
/// changed loop decision re-resolves the scene graph (RANSAC + BFS, no new ICP) and
/// invalidates RTK, coarse and fine. The sessions must outlive the run. Not thread-safe: one
/// thread drives it at a time (the GUI's worker), others read `result()` only while idle.
class StagedRun {
 public:
  StagedRun(const std::vector<io::Session>& sessions, RunOptions options);
  ~StagedRun();
  StagedRun(const StagedRun&) = delete;
  StagedRun& operator=(const StagedRun&) = delete;

  const RunOptions& options() const { return options_; }
  /// New options whose first changed stage is `changed`: its results and later ones go.
  void setOptions(const RunOptions& options, Stage changed);
  const RunResult& result() const { return result_; }
  /// The result moved out (the run is spent): no copy of the keyframes' clouds and descriptors,
  /// which at survey scale are gigabytes.
  RunResult takeResult() && { return std::move(result_); }
  Stage reached() const { return result_.reached; }
  bool fineDone() const;
  /// Mean plane thickness of the current poses' map (the sharpness metric), weighted by
  /// scene keyframes, for voxels planar within `planarity_m`; 0 before the scene graph.
  double mapThickness(double planarity_m) const;

  Expected<void> runSceneGraph(ProgressSink& progress = nullProgress());
  /// Replaces the loop decisions (verdicts and manual loops) and re-resolves the scene graph
  /// (manual loops are verified by ICP); RTK onwards is dropped.
  Expected<void> setLoopDecisions(const std::vector<graph::LoopOverride>& overrides,
                                  const std::vector<ManualLoop>& manual);
  /// Runs ICP again for these loops (indices into the scene graph's loops) from their
  /// descriptor guess with the current ICP parameters, keeps the descriptor scores, and
  /// re-resolves the scene graph; RTK onwards is dropped.
  Expected<void> reverifyLoops(const std::vector<size_t>& loops,
                               ProgressSink& progress = nullProgress());
  Expected<void> runRtk(ProgressSink& progress = nullProgress());
  Expected<void> runCoarse(ProgressSink& progress = nullProgress());
  /// One fine iteration in every scene not yet converged; true while more steps remain.
  Expected<bool> stepFine(ProgressSink& progress = nullProgress());
  Expected<void> runFine(ProgressSink& progress = nullProgress());
  /// Runs whatever stages are missing up to `stage` (Fine: to convergence).
  Expected<void> runUntil(Stage stage, ProgressSink& progress = nullProgress());
  /// Drops the results after `stage` (Import: everything).
  void resetTo(Stage stage);

 private:
  struct FineState;
  void adoptSceneGraph();
  std::optional<graph::SceneGraphResult> sceneGraphFromWorkflow(ProgressSink& progress,
                                                                const rtk::OwnFrameRtk* own_rtk);
  void addManualLoops();
  void reresolve();
  void releaseDescriptors();
  void raiseFlag(Flag flag);
  /// The own-frame RTK alignment (result().own_rtk): kept when it was aligned with the current
  /// options, else taken from the options' precomputed one, the cache, or computed.
  void alignOwnFrames(ProgressSink& progress);
  /// The options the own-frame alignment uses: the RTK stage's, with the offset estimated.
  rtk::TimeAlignmentConfig ownFrameConfig() const;
  /// The RTK stage's flags for session s (suspect, rejected, forced in by the user).
  void raiseRtkFlags(int s);
  /// After scene k's coarse solve: the session whose RTK disagrees with its loops (flagged),
  /// or -1.
  int coarseRtkOutlier(size_t k, const optim::Problem& problem, const optim::StepResult& step,
                       ProgressSink& progress);
  /// After scene k's coarse solve: its sessions' unheld spans, flagged above the limit.
  void checkHeldSpans(size_t k);
  /// The coarse graph's clock corrections of scene k's sessions into the result; a correction
  /// at its bound is a clock_offset_uncertain flag (the offset is further off than it can fix).
  void recordClockCorrections(size_t k, const optim::Problem& problem);
  optim::CoarseConfig coarseConfig(size_t scene) const;
  bool reusableOwnRtk(size_t session, const rtk::TimeAlignmentConfig& config) const;
  /// The fine stage's odometry, loop and RTK factors: the coarse graph's, with the fine
  /// stage's own RTK correlation window.
  optim::CoarseConfig fineGraphConfig(size_t scene) const;
  const std::vector<io::Session>* sessions_;
  RunOptions options_;
  RunResult result_;
  std::unique_ptr<FineState> fine_;
};

/// The project ENU origin a run of these sessions uses: the options' own, else the root
/// session's first RTK fix; none when neither exists.
std::optional<io::Geodetic> runOrigin(const std::vector<io::Session>& sessions,
                                      const RunOptions& options);

/// The configuration of each session's own-frame RTK alignment under these options: the RTK
/// stage's, with the clock offset always estimated (the stage applies the user's choice).
rtk::TimeAlignmentConfig ownFrameConfig(const RunOptions& options);

/// The scene graph's configuration in a run with `options`: no RTK gate or proposals when the
/// run is LiDAR-only, the RTK prior aligned as the run aligns its own frames.
graph::SceneGraphConfig sceneGraphConfig(const RunOptions& options);

/// Runs the stages up to `options.until` (Export is done by writeRunOutputs).
Expected<RunResult> runPipeline(const std::vector<io::Session>& sessions, const RunOptions& options,
                                ProgressSink& progress = nullProgress());

}  // namespace umf::pipeline
