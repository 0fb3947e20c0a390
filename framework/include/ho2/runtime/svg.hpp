#pragma once
// Pieces shared by the hand-written SVG plots (learning_curves.svg, the option
// analysis figure): one colour per series, text escaping and tick steps.
#include <cstddef>
#include <string>

namespace ho2 {

// The colour of series `i` (10 colours, repeating).
const char* plot_colour(std::size_t i);

// `s` with <, > and & escaped for SVG text.
std::string svg_escape(const std::string& s);

// 1, 2 or 5 times a power of ten: the tick step that gives about `ticks` ticks over
// `range` (> 0).
double nice_step(double range, int ticks);

}  // namespace ho2
