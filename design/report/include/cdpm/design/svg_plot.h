#pragma once
// A small line-plot writer: self-contained SVG text (no scripts, no external fonts) for the
// report's figures. Axes with "nice" ticks (1, 2, 5 × 10^k), labels with units, a legend, several
// series. Long series are decimated per pixel column keeping each column's first, min, max and last
// points, so peaks survive and a 10 s run at 1 kHz stays a few kilobytes.
#include <string>
#include <vector>

namespace cdpm {

struct PlotSeries {
  std::string label;      // shown in the legend; empty: not listed
  std::vector<double> x;  // same length as y; non-finite points break the line
  std::vector<double> y;
  std::string color;      // CSS colour; empty: the next colour of the palette
  bool dashed = false;
};

struct LinePlot {
  std::string title;
  std::string x_label, x_unit;  // rendered "label [unit]"
  std::string y_label, y_unit;
  std::vector<PlotSeries> series;
  int width = 760;   // [px] of the whole picture
  int height = 340;  // [px]
  // Axis ranges; when min >= max the range is taken from the data (y padded by 5 %).
  double x_min = 0.0, x_max = 0.0;
  double y_min = 0.0, y_max = 0.0;
  bool y_include_zero = false;  // extend the automatic y range to contain 0
};

// Renders the plot as one <svg> element (UTF-8 text). Throws InputError when a series' x and y
// sizes differ or the plot is smaller than 200 × 120 px.
std::string RenderSvgLinePlot(const LinePlot& plot);

// Tick positions covering [lo, hi] with a step of 1, 2 or 5 × 10^k, about `target` of them
// (never fewer than 2 for a non-empty range). Exposed for tests.
std::vector<double> NiceTicks(double lo, double hi, int target = 6);

// Escapes &, <, >, " and ' for XML text and attribute values.
std::string XmlEscape(const std::string& text);

}  // namespace cdpm
