#include "cdpm/design/svg_plot.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "cdpm/runtime/input_error.h"

namespace cdpm {
namespace {

// Okabe–Ito colours (distinguishable with the common colour-vision deficiencies).
constexpr const char* kPalette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                    "#E69F00", "#56B4E9", "#000000", "#F0E442"};
constexpr int kFontSize = 13;         // [px] ticks and legend
constexpr double kCharWidth = 7.0;    // [px] estimated advance at kFontSize (sans-serif)
constexpr int kMarginLeft = 78, kMarginRight = 18, kMarginBottom = 48, kTitleHeight = 26,
              kLegendRow = 20;

std::string Fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  std::string s = text;
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);  // "-0"
  return s;
}

std::string Px(double value) { return Fixed(value, 1); }

int TickDecimals(const std::vector<double>& ticks) {
  if (ticks.size() < 2) return 0;
  const double step = ticks[1] - ticks[0];
  return std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
}

std::string AxisTitle(const std::string& label, const std::string& unit) {
  return unit.empty() ? label : label + " [" + unit + "]";
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
};

// Widens a degenerate or empty range so that ticks and the mapping are defined.
Range Usable(Range r) {
  if (r.empty()) return Range{0.0, 1.0};
  if (r.hi - r.lo <= 1e-12 * std::max(1.0, std::abs(r.lo))) {
    const double pad = std::abs(r.lo) > 0 ? 0.1 * std::abs(r.lo) : 1.0;
    return Range{r.lo - pad, r.hi + pad};
  }
  return r;
}

// Indices of the points to draw: per pixel column of a run of finite points, the first, the
// min, the max and the last, in their original order.
std::vector<std::size_t> Decimate(const std::vector<double>& x, const std::vector<double>& y,
                                  double x0, double x_scale) {
  std::vector<std::size_t> keep;
  keep.reserve(std::min<std::size_t>(x.size(), 4096));
  std::size_t i = 0;
  while (i < x.size()) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      keep.push_back(i++);  // kept as a line break
      continue;
    }
    const long column = std::lround((x[i] - x0) * x_scale);
    std::size_t first = i, last = i, lo = i, hi = i;
    while (i < x.size() && std::isfinite(x[i]) && std::isfinite(y[i]) &&
           std::lround((x[i] - x0) * x_scale) == column) {
      if (y[i] < y[lo]) lo = i;
      if (y[i] > y[hi]) hi = i;
      last = i++;
    }
    std::size_t picks[] = {first, std::min(lo, hi), std::max(lo, hi), last};
    for (std::size_t p : picks) {
      if (keep.empty() || keep.back() != p) keep.push_back(p);
    }
  }
  return keep;
}

}  // namespace

std::string XmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  if (!(std::isfinite(lo) && std::isfinite(hi)) || !(hi > lo)) return {};
  target = std::max(target, 2);
  const double raw = (hi - lo) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double factor : {1.0, 2.0, 5.0, 10.0}) {
    step = factor * magnitude;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (;;) {
    ticks.clear();
    const double first = std::ceil(lo / step - 1e-9) * step;
    for (double t = first; t <= hi + 1e-9 * step; t += step) {
      ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
    }
    if (ticks.size() >= 2) break;
    step /= 2.0;
  }
  return ticks;
}

std::string RenderSvgLinePlot(const LinePlot& plot) {
  if (plot.width < 200 || plot.height < 120) {
    throw InputError("plot '" + plot.title + "': size " + std::to_string(plot.width) + " x " +
                     std::to_string(plot.height) + " px is below 200 x 120");
  }
  Range xr, yr;
  for (const auto& s : plot.series) {
    if (s.x.size() != s.y.size()) {
      throw InputError("plot '" + plot.title + "', series '" + s.label + "': " +
                       std::to_string(s.x.size()) + " x values but " + std::to_string(s.y.size()) +
                       " y values");
    }
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xr.Add(s.x[i]);
      yr.Add(s.y[i]);
    }
  }
  if (plot.x_min < plot.x_max) xr = Range{plot.x_min, plot.x_max};
  if (plot.y_min < plot.y_max) {
    yr = Range{plot.y_min, plot.y_max};
  } else {
    if (plot.y_include_zero) yr.Add(0.0);
    yr = Usable(yr);
    const double pad = 0.05 * (yr.hi - yr.lo);
    yr = Range{yr.lo - pad, yr.hi + pad};
  }
  xr = Usable(xr);

  // Legend rows above the plot area, wrapped to the width.
  struct LegendItem { std::string label, color; bool dashed; double x; int row; };
  std::vector<LegendItem> legend;
  std::vector<std::string> colors;
  int rows = 0;
  double cursor = kMarginLeft;
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const auto& s = plot.series[k];
    colors.push_back(s.color.empty() ? kPalette[k % (sizeof(kPalette) / sizeof(kPalette[0]))]
                                     : s.color);
    if (s.label.empty()) continue;
    const double item_width = 34 + kCharWidth * s.label.size() + 18;
    if (rows == 0) rows = 1;
    if (cursor + item_width > plot.width - kMarginRight && cursor > kMarginLeft) {
      ++rows;
      cursor = kMarginLeft;
    }
    legend.push_back({s.label, colors.back(), s.dashed, cursor, rows - 1});
    cursor += item_width;
  }
  const double top = kTitleHeight + rows * kLegendRow + 8;
  const double left = kMarginLeft, right = plot.width - kMarginRight;
  const double bottom = plot.height - kMarginBottom;
  if (bottom - top < 40) {
    throw InputError("plot '" + plot.title + "': too many legend entries for its height");
  }
  const double x_scale = (right - left) / (xr.hi - xr.lo);
  const double y_scale = (bottom - top) / (yr.hi - yr.lo);
  auto X = [&](double v) { return left + (v - xr.lo) * x_scale; };
  auto Y = [&](double v) { return bottom - (v - yr.lo) * y_scale; };

  static std::atomic<int> plot_counter{0};
  const std::string clip_id = "cdpm-plot-clip-" + std::to_string(plot_counter++);

  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << plot.width << "\" height=\""
      << plot.height << "\" viewBox=\"0 0 " << plot.width << ' ' << plot.height
      << "\" font-family=\"DejaVu Sans, Arial, Helvetica, sans-serif\" font-size=\"" << kFontSize
      << "\" role=\"img\">\n";
  svg << "<title>" << XmlEscape(plot.title) << "</title>\n";
  svg << "<rect x=\"0\" y=\"0\" width=\"" << plot.width << "\" height=\"" << plot.height
      << "\" fill=\"#ffffff\"/>\n";
  svg << "<text class=\"plot-title\" x=\"" << Px(plot.width / 2.0) << "\" y=\"18\" text-anchor=\"middle\""
      << " font-size=\"15\" font-weight=\"bold\">" << XmlEscape(plot.title) << "</text>\n";
  svg << "<defs><clipPath id=\"" << clip_id << "\"><rect x=\"" << Px(left) << "\" y=\"" << Px(top)
      << "\" width=\"" << Px(right - left) << "\" height=\"" << Px(bottom - top)
      << "\"/></clipPath></defs>\n";

  // Grid, ticks and tick labels.
  const auto x_ticks = NiceTicks(xr.lo, xr.hi, std::max(3, static_cast<int>((right - left) / 90)));
  const auto y_ticks = NiceTicks(yr.lo, yr.hi, std::max(3, static_cast<int>((bottom - top) / 45)));
  const int x_decimals = TickDecimals(x_ticks), y_decimals = TickDecimals(y_ticks);
  svg << "<g class=\"grid\" stroke=\"#dddddd\" stroke-width=\"1\">\n";
  for (double t : x_ticks) {
    svg << "<line x1=\"" << Px(X(t)) << "\" y1=\"" << Px(top) << "\" x2=\"" << Px(X(t)) << "\" y2=\""
        << Px(bottom) << "\"/>\n";
  }
  for (double t : y_ticks) {
    svg << "<line x1=\"" << Px(left) << "\" y1=\"" << Px(Y(t)) << "\" x2=\"" << Px(right)
        << "\" y2=\"" << Px(Y(t)) << "\"/>\n";
  }
  svg << "</g>\n<g class=\"x-ticks\" text-anchor=\"middle\">\n";
  for (double t : x_ticks) {
    svg << "<line x1=\"" << Px(X(t)) << "\" y1=\"" << Px(bottom) << "\" x2=\"" << Px(X(t))
        << "\" y2=\"" << Px(bottom + 5) << "\" stroke=\"#333333\"/>"
        << "<text x=\"" << Px(X(t)) << "\" y=\"" << Px(bottom + 19) << "\">" << Fixed(t, x_decimals)
        << "</text>\n";
  }
  svg << "</g>\n<g class=\"y-ticks\" text-anchor=\"end\">\n";
  for (double t : y_ticks) {
    svg << "<line x1=\"" << Px(left - 5) << "\" y1=\"" << Px(Y(t)) << "\" x2=\"" << Px(left)
        << "\" y2=\"" << Px(Y(t)) << "\" stroke=\"#333333\"/>"
        << "<text x=\"" << Px(left - 8) << "\" y=\"" << Px(Y(t) + 4.5) << "\">"
        << Fixed(t, y_decimals) << "</text>\n";
  }
  svg << "</g>\n";
  svg << "<rect class=\"frame\" x=\"" << Px(left) << "\" y=\"" << Px(top) << "\" width=\""
      << Px(right - left) << "\" height=\"" << Px(bottom - top)
      << "\" fill=\"none\" stroke=\"#333333\"/>\n";
  svg << "<text class=\"x-label\" x=\"" << Px((left + right) / 2) << "\" y=\""
      << Px(plot.height - 10) << "\" text-anchor=\"middle\" font-size=\"14\">"
      << XmlEscape(AxisTitle(plot.x_label, plot.x_unit)) << "</text>\n";
  svg << "<text class=\"y-label\" x=\"0\" y=\"0\" text-anchor=\"middle\" font-size=\"14\" "
      << "transform=\"translate(18," << Px((top + bottom) / 2) << ") rotate(-90)\">"
      << XmlEscape(AxisTitle(plot.y_label, plot.y_unit)) << "</text>\n";

  // Series.
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const auto& s = plot.series[k];
    svg << "<g class=\"series\" clip-path=\"url(#" << clip_id << ")\" fill=\"none\" stroke=\""
        << XmlEscape(colors[k]) << "\" stroke-width=\"1.6\" stroke-linejoin=\"round\""
        << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << ">";
    if (!s.label.empty()) svg << "<title>" << XmlEscape(s.label) << "</title>";
    svg << '\n';
    std::string points;
    int count = 0;
    auto flush = [&] {
      if (count >= 2) svg << "<polyline points=\"" << points << "\"/>\n";
      if (count == 1) {  // an isolated point: a dot
        const auto comma = points.find(',');
        svg << "<circle cx=\"" << points.substr(0, comma) << "\" cy=\""
            << points.substr(comma + 1, points.size() - comma - 2) << "\" r=\"1.5\" fill=\""
            << XmlEscape(colors[k]) << "\"/>\n";
      }
      points.clear();
      count = 0;
    };
    for (std::size_t i : Decimate(s.x, s.y, xr.lo, x_scale)) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        flush();
        continue;
      }
      points += Px(X(s.x[i])) + ',' + Px(Y(s.y[i])) + ' ';
      ++count;
    }
    flush();
    svg << "</g>\n";
  }

  // Legend.
  if (!legend.empty()) {
    svg << "<g class=\"legend\">\n";
    for (const auto& item : legend) {
      const double y = kTitleHeight + item.row * kLegendRow + 10;
      svg << "<line x1=\"" << Px(item.x) << "\" y1=\"" << Px(y) << "\" x2=\"" << Px(item.x + 26)
          << "\" y2=\"" << Px(y) << "\" stroke=\"" << XmlEscape(item.color)
          << "\" stroke-width=\"2.5\"" << (item.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>"
          << "<text x=\"" << Px(item.x + 32) << "\" y=\"" << Px(y + 4.5) << "\">"
          << XmlEscape(item.label) << "</text>\n";
    }
    svg << "</g>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace cdpm
