#pragma once
// learning_curves.svg: evaluation return per task (and their mean) against
// environment steps, rewritten after every evaluation. Plain SVG: any browser or
// image viewer shows it, no plotting service needed.
#include <filesystem>
#include <string>
#include <vector>

#include "ho2/runtime/evaluator.hpp"

namespace ho2 {

void write_learning_curves(const std::filesystem::path& file, const std::string& title,
                           const std::vector<std::string>& task_names, const std::vector<EvalResult>& evaluations);

}  // namespace ho2
