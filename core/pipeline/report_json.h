#pragma once
// report.json: every stage's result, the self-checks' flags and the delivered map's checks,
// as the CLI writes it and the GUI's accuracy report reads it. Only the .cpp sees the JSON
// library.
#include <string>
#include <vector>

#include "eval/checkpoint_eval.h"
#include "eval/overlap_qa.h"
#include "io/session.h"
#include "pipeline/run.h"

namespace umf::pipeline {

/// What report.json holds beyond reportJson: what the delivered map's checks found.
struct ReportExtras {
  std::string crs = "local ENU";
  const std::vector<eval::PairOverlap>* overlap = nullptr;  ///< null: "overlap_qa" is empty
  const eval::CheckpointReport* checkpoints = nullptr;      ///< null: no "checkpoints" section
  std::string checkpoints_file;
};

/// report.json's whole text as writeRunOutputs writes it (the GUI's accuracy report uses it
/// too): reportJson's keys, the overlap QA, the checkpoints, the parameters that differ from
/// the defaults, the software versions.
std::string fullReportJson(const std::vector<io::Session>& sessions, const RunResult& result,
                           const RunOptions& options, const ReportExtras& extras);

/// Session s's RTK status: none, ok, suspect, rtk_rejected (by its self-check or by the coarse
/// stage), rtk_bias_corrected (a constant offset taken off by the coarse stage), rtk_forced
/// (rejected, kept by the user).
std::string rtkStatus(const RunResult& result, int s);

/// The report (the keys docs/session-format lists, and more) as JSON text.
std::string reportJson(const std::vector<io::Session>& sessions, const RunResult& result,
                       const std::string& crs, double peak_rss_mb);

}  // namespace umf::pipeline
