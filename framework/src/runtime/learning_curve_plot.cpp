#include "ho2/runtime/learning_curve_plot.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "ho2/runtime/atomic_file.hpp"
#include "ho2/runtime/svg.hpp"

namespace ho2 {

void write_learning_curves(const std::filesystem::path& file, const std::string& title,
                           const std::vector<std::string>& task_names, const std::vector<EvalResult>& evals) {
  const double W = 720, H = 440, left = 70, right = 170, top = 40, bottom = 50;
  const double pw = W - left - right, ph = H - top - bottom;
  double xmax = 1, ymin = 0, ymax = 1;
  for (const auto& e : evals) {
    xmax = std::max(xmax, static_cast<double>(e.env_steps));
    for (double r : e.return_mean) {
      ymin = std::min(ymin, r);
      ymax = std::max(ymax, r);
    }
  }
  if (ymax - ymin < 1e-9) ymax = ymin + 1;
  const double ypad = 0.05 * (ymax - ymin);
  ymin -= ypad;
  ymax += ypad;
  auto X = [&](double x) { return left + pw * x / xmax; };
  auto Y = [&](double y) { return top + ph * (1 - (y - ymin) / (ymax - ymin)); };

  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' font-family='sans-serif' font-size='12'>\n"
      << "<rect width='100%' height='100%' fill='white'/>\n"
      << "<text x='" << left << "' y='22' font-size='15'>" << svg_escape(title) << ": evaluation return</text>\n";
  // Grid and ticks at integer multiples of the step (summing steps would print
  // rounding residues such as -0 or 1e-13 where the tick is zero).
  const double ystep = nice_step(ymax - ymin, 6), xstep = nice_step(xmax, 6);
  for (auto i = static_cast<long>(std::ceil(ymin / ystep)); static_cast<double>(i) * ystep <= ymax; ++i) {
    const double y = static_cast<double>(i) * ystep;
    svg << "<line x1='" << left << "' x2='" << left + pw << "' y1='" << Y(y) << "' y2='" << Y(y)
        << "' stroke='#ddd'/><text x='" << left - 6 << "' y='" << Y(y) + 4 << "' text-anchor='end'>" << (i == 0 ? 0.0 : y)
        << "</text>\n";
  }
  for (long i = 0; static_cast<double>(i) * xstep <= xmax; ++i) {
    const double x = static_cast<double>(i) * xstep;
    svg << "<line x1='" << X(x) << "' x2='" << X(x) << "' y1='" << top << "' y2='" << top + ph
        << "' stroke='#eee'/><text x='" << X(x) << "' y='" << top + ph + 16 << "' text-anchor='middle'>" << x << "</text>\n";
  }
  svg << "<rect x='" << left << "' y='" << top << "' width='" << pw << "' height='" << ph << "' fill='none' stroke='#333'/>\n"
      << "<text x='" << left + pw / 2 << "' y='" << H - 10 << "' text-anchor='middle'>environment steps</text>\n"
      << "<text transform='translate(16," << top + ph / 2 << ") rotate(-90)' text-anchor='middle'>evaluation return</text>\n";
  // One line per task, and the mean dashed in black.
  const std::size_t tasks = task_names.size();
  for (std::size_t k = 0; k <= tasks; ++k) {
    const bool mean = k == tasks;
    if (mean && tasks < 2) break;
    const std::string colour = mean ? "#000" : plot_colour(k);
    svg << "<polyline fill='none' stroke='" << colour << "' stroke-width='2'" << (mean ? " stroke-dasharray='6,4'" : "")
        << " points='";
    for (const auto& e : evals) svg << X(static_cast<double>(e.env_steps)) << "," << Y(mean ? e.mean_return() : e.return_mean[k]) << " ";
    svg << "'/>\n";
    for (const auto& e : evals)
      svg << "<circle cx='" << X(static_cast<double>(e.env_steps)) << "' cy='" << Y(mean ? e.mean_return() : e.return_mean[k])
          << "' r='2.5' fill='" << colour << "'/>\n";
    const double ly = top + 16 + 18 * static_cast<double>(k);
    svg << "<line x1='" << left + pw + 12 << "' x2='" << left + pw + 36 << "' y1='" << ly - 4 << "' y2='" << ly - 4
        << "' stroke='" << colour << "' stroke-width='2'/><text x='" << left + pw + 42 << "' y='" << ly << "'>"
        << svg_escape(mean ? "mean over tasks" : task_names[k]) << "</text>\n";
  }
  svg << "</svg>\n";
  write_file_atomically(file, svg.str());
}

}  // namespace ho2
