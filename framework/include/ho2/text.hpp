#pragma once
// Small text helpers for messages.
#include <string>
#include <vector>

namespace ho2 {

// Levenshtein edit distance.
int edit_distance(const std::string& a, const std::string& b);

// The candidates closest to `word` (at most 3, within an edit distance that grows
// with the word's length), best first; empty when nothing is close.
std::vector<std::string> closest_matches(const std::string& word, const std::vector<std::string>& candidates);

// " (did you mean 'x'?)" or " (did you mean 'x' or 'y'?)", or "" when nothing is close.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace ho2
