#include "ho2/analysis/analysis_plot.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ho2/runtime/atomic_file.hpp"
#include "ho2/runtime/svg.hpp"

namespace ho2 {

namespace {

constexpr double kPanel = 210, kGap = 24, kLeft = 20, kRowTitle = 26, kPanelTitle = 18, kRowGap = 30;

void histogram_panel(std::ostringstream& svg, const OptionAnalysis& a, double x0, double y0) {
  const double total = static_cast<double>(std::max<std::int64_t>(a.steps, 1));
  double top = 0;
  for (std::int64_t c : a.histogram) top = std::max(top, static_cast<double>(c) / total);
  top = top > 0 ? std::min(1.0, std::ceil(top * 10) / 10) : 1.0;
  const double left = x0 + 30, width = kPanel - 30, height = kPanel - 16;
  auto Y = [&](double f) { return y0 + height * (1 - f / top); };
  svg << "<text x='" << x0 << "' y='" << y0 - 6 << "' font-size='11'>options used (entropy " << std::round(a.entropy * 1000) / 1000
      << " nats)</text>\n";
  const double step = nice_step(top, 4);
  for (double f = 0; f <= top + 1e-9; f += step)
    svg << "<line x1='" << left << "' x2='" << left + width << "' y1='" << Y(f) << "' y2='" << Y(f)
        << "' stroke='#ddd'/><text x='" << left - 4 << "' y='" << Y(f) + 4 << "' text-anchor='end' font-size='10'>" << f
        << "</text>\n";
  const double bar = width / std::max(a.num_options, 1);
  for (int o = 0; o < a.num_options; ++o) {
    const double f = static_cast<double>(a.histogram[static_cast<std::size_t>(o)]) / total;
    svg << "<rect x='" << left + bar * o + bar * 0.1 << "' y='" << Y(f) << "' width='" << bar * 0.8 << "' height='"
        << Y(0) - Y(f) << "' fill='" << plot_colour(static_cast<std::size_t>(o)) << "'/>"
        << "<text x='" << left + bar * (o + 0.5) << "' y='" << y0 + height + 13 << "' text-anchor='middle' font-size='10'>" << o
        << "</text>\n";
  }
  svg << "<rect x='" << left << "' y='" << y0 << "' width='" << width << "' height='" << height
      << "' fill='none' stroke='#333'/>\n";
}

void scatter_panel(std::ostringstream& svg, const SpaceAnalysis& s, const std::vector<int>& options, double x0, double y0) {
  std::ostringstream label;
  label << s.name << " (" << s.dimensions << "-D" << (s.projected ? ", t-SNE" : "") << "), silhouette ";
  if (s.silhouette) label << std::round(*s.silhouette * 1000) / 1000;
  else label << "n/a";
  svg << "<text x='" << x0 << "' y='" << y0 - 6 << "' font-size='11'>" << svg_escape(label.str()) << "</text>\n"
      << "<rect x='" << x0 << "' y='" << y0 << "' width='" << kPanel << "' height='" << kPanel
      << "' fill='none' stroke='#333'/>\n";
  if (s.plot.rows() == 0) return;
  const Eigen::Vector2d lo = s.plot.colwise().minCoeff(), hi = s.plot.colwise().maxCoeff();
  auto coord = [&](double v, int c) {
    const double span = hi(c) - lo(c);
    const double f = span > 0 ? (v - lo(c)) / span : 0.5;
    return 6 + (kPanel - 12) * (c == 0 ? f : 1 - f);
  };
  for (Eigen::Index i = 0; i < s.plot.rows(); ++i)
    svg << "<circle cx='" << x0 + coord(s.plot(i, 0), 0) << "' cy='" << y0 + coord(s.plot(i, 1), 1) << "' r='1.8' fill='"
        << plot_colour(static_cast<std::size_t>(options[static_cast<std::size_t>(i)])) << "' fill-opacity='0.7'/>\n";
}

}  // namespace

void write_option_figure(const std::filesystem::path& file, const std::string& title, const std::vector<FigureRow>& rows) {
  int options = 1;
  for (const FigureRow& r : rows) options = std::max(options, r.analysis->num_options);
  const double row_height = kRowTitle + kPanelTitle + kPanel + kRowGap;
  const double legend_x = kLeft + 4 * (kPanel + kGap) + 10;
  const double W = legend_x + 90, H = 40 + row_height * static_cast<double>(rows.size());
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n"
      << "<text x='" << kLeft << "' y='24' font-size='15'>" << svg_escape(title) << "</text>\n";
  for (int o = 0; o < options; ++o)
    svg << "<circle cx='" << legend_x << "' cy='" << 60 + 18 * o << "' r='5' fill='" << plot_colour(static_cast<std::size_t>(o))
        << "'/><text x='" << legend_x + 10 << "' y='" << 64 + 18 * o << "'>option " << o << "</text>\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double y = 40 + row_height * static_cast<double>(r);
    const OptionAnalysis& a = *rows[r].analysis;
    svg << "<text x='" << kLeft << "' y='" << y + 16 << "' font-size='13' font-weight='bold'>" << svg_escape(rows[r].title)
        << " (switch rate " << std::round(a.switch_rate * 1000) / 1000 << ")</text>\n";
    const double panels_y = y + kRowTitle + kPanelTitle;
    histogram_panel(svg, a, kLeft, panels_y);
    const SpaceAnalysis* spaces[] = {&a.actions, &a.states, &a.tasks};
    for (int p = 0; p < 3; ++p) scatter_panel(svg, *spaces[p], a.plot_options, kLeft + (p + 1) * (kPanel + kGap), panels_y);
  }
  svg << "</svg>\n";
  write_file_atomically(file, svg.str());
}

}  // namespace ho2
