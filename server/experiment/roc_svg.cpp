// roc_svg.cpp — axes, grid, chance diagonal, a polyline per curve, and the legend.
#include "server/experiment/roc_svg.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace graspd {
namespace {

constexpr double kSize = 400, kLeft = 60, kTop = 40;
const char* const kColours[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd",
                                "#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f"};

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", value);
  return text;
}

double x_of(double fpr) {
  return kLeft + fpr * kSize;
}
double y_of(double tpr) {
  return kTop + (1.0 - tpr) * kSize;
}

// The band as one polygon: along its upper bound, back along its lower.
void band_polygon(std::ostringstream& svg, const RocBand& band, const char* colour) {
  svg << "<polygon fill=\"" << colour << "\" fill-opacity=\"0.15\" points=\"";
  for (std::size_t g = 0; g < band.fpr.size(); ++g)
    svg << number(x_of(band.fpr[g])) << ',' << number(y_of(band.tpr_upper[g])) << ' ';
  for (std::size_t g = band.fpr.size(); g-- > 0;)
    svg << number(x_of(band.fpr[g])) << ',' << number(y_of(band.tpr_lower[g])) << ' ';
  svg << "\"/>\n";
}

// Row k's curve and its legend line.
void curve_and_legend(std::ostringstream& svg, const RowResult& row, std::size_t k) {
  const char* colour = kColours[k % 8];
  // The rows with the roll are dashed and the roll alone dotted, so that a curve lying on
  // another still shows.
  const char* dash = row.row == "roll"                        ? "2 3"
                     : row.row.find('+') != std::string::npos ? "7 4"
                                                              : "none";
  // Earlier rows are drawn wider, so one a later curve lies on still shows at its edges.
  const double line_width = 1.5 + 0.6 * static_cast<double>(7 - std::min<std::size_t>(k, 7));
  svg << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"" << number(line_width)
      << "\" stroke-dasharray=\"" << dash << "\" points=\"";
  for (const RocPoint& p : row.roc.points)
    svg << number(x_of(p.false_positive_rate)) << ',' << number(y_of(p.true_positive_rate)) << ' ';
  char legend[96];
  std::snprintf(legend, sizeof legend, "%s  AUC %.3f", row.row.c_str(), row.roc.auc);
  const double ly = kTop + 20 + 22 * static_cast<double>(k);
  svg << "\"/>\n<line x1=\"" << kLeft + kSize + 16 << "\" y1=\"" << ly << "\" x2=\""
      << kLeft + kSize + 40 << "\" y2=\"" << ly << "\" stroke=\"" << colour
      << "\" stroke-width=\"3\" stroke-dasharray=\"" << dash << "\"/>\n<text x=\""
      << kLeft + kSize + 46 << "\" y=\"" << ly + 4 << "\">" << legend << "</text>\n";
}

}  // namespace

std::string roc_svg(const ExperimentResult& result, const std::vector<std::string>& rows) {
  std::ostringstream svg;
  const double width = kRocSvgWidth,
               height = kRocSvgHeight;  // kLeft + kSize + 200, kTop + kSize + 60
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << width << ' ' << height
      << "\" font-family=\"sans-serif\" font-size=\"13\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << kLeft + kSize / 2 << "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">"
      << "ROC, train " << to_string(result.spec.train_angles) << " angles, test "
      << to_string(result.spec.test_angles) << " angles (held-out object)</text>\n";
  for (int i = 0; i <= 10; ++i) {
    const double t = i / 10.0;
    svg << "<line x1=\"" << number(x_of(t)) << "\" y1=\"" << number(y_of(0)) << "\" x2=\""
        << number(x_of(t)) << "\" y2=\"" << number(y_of(1)) << "\" stroke=\"#eee\"/>\n"
        << "<line x1=\"" << number(x_of(0)) << "\" y1=\"" << number(y_of(t)) << "\" x2=\""
        << number(x_of(1)) << "\" y2=\"" << number(y_of(t)) << "\" stroke=\"#eee\"/>\n";
    if (i % 2 == 0) {
      const std::string label = number(t);
      svg << "<text x=\"" << number(x_of(t)) << "\" y=\"" << number(y_of(0) + 18)
          << "\" text-anchor=\"middle\">" << label << "</text>\n"
          << "<text x=\"" << number(x_of(0) - 8) << "\" y=\"" << number(y_of(t) + 4)
          << "\" text-anchor=\"end\">" << label << "</text>\n";
    }
  }
  svg << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << kSize << "\" height=\""
      << kSize << "\" fill=\"none\" stroke=\"black\"/>\n"
      << "<line x1=\"" << number(x_of(0)) << "\" y1=\"" << number(y_of(0)) << "\" x2=\""
      << number(x_of(1)) << "\" y2=\"" << number(y_of(1))
      << "\" stroke=\"#999\" stroke-dasharray=\"4 4\"/>\n"
      << "<text x=\"" << kLeft + kSize / 2 << "\" y=\"" << number(y_of(0) + 40)
      << "\" text-anchor=\"middle\">false positive rate</text>\n"
      << "<text transform=\"translate(18 " << kTop + kSize / 2
      << ") rotate(-90)\" text-anchor=\"middle\">true positive rate</text>\n";
  // The rows plotted, in `rows`' order; a row's colour is its place in this list.
  std::vector<const RowResult*> plotted;
  for (const std::string& name : rows)
    for (const RowResult& row : result.rows)
      if (row.row == name) plotted.push_back(&row);
  // The bands first, under every curve: the bootstrap 95% intervals of the first row (DCH in
  // the experiment's order, the question's) and of the best other row, the comparison the
  // question asks for. Eight overlapping bands would hide each other.
  const RowResult* best_other = nullptr;
  for (std::size_t k = 1; k < plotted.size(); ++k)
    if (!best_other || plotted[k]->roc.auc > best_other->roc.auc) best_other = plotted[k];
  std::vector<const RowResult*> banded;
  for (const RowResult* row : {plotted.empty() ? nullptr : plotted.front(), best_other})
    if (row && !row->roc_band.fpr.empty()) banded.push_back(row);
  for (std::size_t k = 0; k < plotted.size(); ++k)
    if (std::find(banded.begin(), banded.end(), plotted[k]) != banded.end())
      band_polygon(svg, plotted[k]->roc_band, kColours[k % 8]);
  for (std::size_t k = 0; k < plotted.size(); ++k) curve_and_legend(svg, *plotted[k], k);
  const double below_legend = kTop + 20 + 22 * static_cast<double>(plotted.size());
  if (banded.size() == 2)
    svg << "<text x=\"" << kLeft + kSize + 16 << "\" y=\"" << below_legend + 8
        << "\" font-size=\"11\" fill=\"#555\">shaded: the 95% bands</text>\n<text x=\""
        << kLeft + kSize + 16 << "\" y=\"" << below_legend + 23
        << "\" font-size=\"11\" fill=\"#555\">of " << banded[0]->row << " and " << banded[1]->row
        << "</text>\n";
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace graspd
