#include "ho2/text.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>

namespace ho2 {

int edit_distance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int subst = prev[j - 1] + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::vector<std::string> closest_matches(const std::string& word, const std::vector<std::string>& candidates) {
  // Up to a third of the word may be wrong (at least 2 edits), so "sed" finds "seed"
  // but "x" finds nothing.
  const int limit = std::max(2, static_cast<int>(word.size()) / 3);
  std::vector<std::pair<int, std::string>> scored;
  for (const auto& c : candidates) {
    // The lengths' difference bounds the distance from below: a word far longer than
    // every candidate (a hostile key) costs no quadratic comparison.
    const auto length_gap = static_cast<std::ptrdiff_t>(word.size()) - static_cast<std::ptrdiff_t>(c.size());
    if (std::abs(length_gap) > limit) continue;
    const int d = edit_distance(word, c);
    if (d <= limit) scored.emplace_back(d, c);
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (const auto& [d, c] : scored) {
    if (out.size() == 3) break;
    if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
  }
  return out;
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  const auto best = closest_matches(word, candidates);
  if (best.empty()) return "";
  std::string out = " (did you mean ";
  for (std::size_t i = 0; i < best.size(); ++i) {
    if (i) out += i + 1 == best.size() ? " or " : ", ";
    out += "'" + best[i] + "'";
  }
  return out + "?)";
}

}  // namespace ho2
