#pragma once
// `ho2 analyze` on run folders: record, analyse and write a run's analysis files,
// or read them back for `--compare`.
//
// Files of one analysis (in the run folder unless told otherwise):
//   analysis.json  every number, the settings and the plotted 2-D points
//   analysis.md    the run's row of Table 2 and its option histogram
//   analysis.svg   the Figure 10 row: histogram, action / state / task scatter plots
// Files of a comparison: comparison.md, comparison.json, comparison.svg (one
// Figure 10 row per scenario, from its median-entropy run).
#include <filesystem>
#include <vector>

#include "ho2/analysis/analysis_report.hpp"

namespace ho2 {

// The run folder of a checkpoint file (<run>/checkpoints/ckpt-*.ho2ckpt gives
// <run>, a file elsewhere its own folder); a folder is its own run folder.
std::filesystem::path run_folder_of(const std::filesystem::path& run_or_checkpoint);

// Analyses the newest checkpoint of a run folder, or a checkpoint file, over
// `episodes_per_task` evaluation episodes of every task, and writes analysis.json,
// analysis.md and analysis.svg into `out_dir` (empty: the run folder).
AnalysisReport analyze_run(const std::filesystem::path& run_or_checkpoint, int episodes_per_task,
                           const AnalysisSettings& settings, const std::filesystem::path& out_dir = {});

// The run's analysis.json when it analysed the checkpoint `run_or_checkpoint`
// names (the newest, for a folder); else a fresh analyze_run. `analysed` tells
// which happened.
AnalysisReport load_or_analyze_run(const std::filesystem::path& run_or_checkpoint, int episodes_per_task,
                                   const AnalysisSettings& settings, bool* analysed = nullptr);

// comparison.md, comparison.json and comparison.svg of `reports` into `out_dir`.
void write_comparison(const std::filesystem::path& out_dir, const std::vector<AnalysisReport>& reports);

}  // namespace ho2
