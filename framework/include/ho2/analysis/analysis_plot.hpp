#pragma once
// The option analysis figure, laid out as the HO2 paper's Figure 10: per row the option
// histogram, then the action, state and task spaces as scatter plots coloured by
// the option chosen at each step (t-SNE where a space has more than 2 dimensions).
// One row for a run's analysis.svg; one row per scenario for `--compare`.
#include <filesystem>
#include <string>
#include <vector>

#include "ho2/analysis/option_analysis.hpp"

namespace ho2 {

struct FigureRow {
  std::string title;
  const OptionAnalysis* analysis = nullptr;
};

void write_option_figure(const std::filesystem::path& file, const std::string& title, const std::vector<FigureRow>& rows);

}  // namespace ho2
