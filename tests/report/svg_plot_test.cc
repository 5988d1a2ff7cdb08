// The report's SVG line plots and HTML container: the output is parsed back (tags balanced,
// expected elements present, every drawn point inside the frame, peaks kept by the decimation).
#include "cdpm/design/svg_plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cdpm/design/html_document.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm {
namespace {

// Checks that every element is closed in order; returns the element names in document order.
std::vector<std::string> ParseTags(const std::string& xml) {
  std::vector<std::string> stack, names;
  std::size_t i = 0;
  while ((i = xml.find('<', i)) != std::string::npos) {
    const std::size_t end = xml.find('>', i);
    EXPECT_NE(end, std::string::npos) << "unterminated tag at " << i;
    if (end == std::string::npos) break;
    const std::string tag = xml.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag.empty() || tag[0] == '!' || tag[0] == '?') continue;
    if (tag[0] == '/') {
      EXPECT_FALSE(stack.empty()) << "closing </" << tag.substr(1) << "> without opening";
      if (stack.empty()) continue;
      EXPECT_EQ(stack.back(), tag.substr(1)) << "mismatched closing tag";
      stack.pop_back();
      continue;
    }
    const std::string name = tag.substr(0, tag.find_first_of(" \n/"));
    names.push_back(name);
    if (tag.back() != '/' && name != "meta") stack.push_back(name);
  }
  EXPECT_TRUE(stack.empty()) << "unclosed element <" << (stack.empty() ? "" : stack.back()) << ">";
  return names;
}

int Count(const std::vector<std::string>& names, const std::string& name) {
  return static_cast<int>(std::count(names.begin(), names.end(), name));
}

std::vector<std::string> Matches(const std::string& text, const std::string& pattern) {
  std::vector<std::string> out;
  const std::regex re(pattern);
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it) {
    out.push_back((*it)[1]);
  }
  return out;
}

// The points="..." of every <polyline>, found without std::regex (whose recursion overflows the
// stack on long attribute values).
std::vector<std::string> Polylines(const std::string& svg) {
  std::vector<std::string> out;
  const std::string key = "<polyline points=\"";
  for (auto i = svg.find(key); i != std::string::npos; i = svg.find(key, i)) {
    i += key.size();
    out.push_back(svg.substr(i, svg.find('"', i) - i));
  }
  return out;
}

struct Point { double x, y; };
std::vector<Point> PolylinePoints(const std::string& points) {
  std::vector<Point> out;
  std::istringstream in(points);
  std::string pair;
  while (in >> pair) {
    const auto comma = pair.find(',');
    out.push_back({std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1))});
  }
  return out;
}

struct Frame { double x, y, w, h; };
Frame FrameOf(const std::string& svg) {
  std::smatch m;
  const std::regex re(
      "<rect class=\"frame\" x=\"([-0-9.]+)\" y=\"([-0-9.]+)\" width=\"([-0-9.]+)\" height=\"([-0-9.]+)\"");
  EXPECT_TRUE(std::regex_search(svg, m, re)) << "no plot frame";
  if (m.empty()) return {0, 0, 0, 0};
  return {std::stod(m[1]), std::stod(m[2]), std::stod(m[3]), std::stod(m[4])};
}

LinePlot ThreeSeries() {
  LinePlot plot;
  plot.title = "EE vibration x";
  plot.x_label = "t";
  plot.x_unit = "s";
  plot.y_label = "EE error x";
  plot.y_unit = "mm";
  const char* labels[] = {"no control", "paper", "schedule"};
  for (int k = 0; k < 3; ++k) {
    PlotSeries s;
    s.label = labels[k];
    for (int i = 0; i <= 1000; ++i) {
      const double t = 0.01 * i;
      s.x.push_back(t);
      s.y.push_back((3 - k) * std::sin(2 * M_PI * t) * std::exp(-0.1 * k * t));
    }
    plot.series.push_back(s);
  }
  return plot;
}

TEST(NiceTicks, ClassicRange) {
  EXPECT_EQ(NiceTicks(0.0, 10.0, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  // raw step 0.25 -> the next 1-2-5 step is 0.5.
  EXPECT_EQ(NiceTicks(0.0, 1.0, 4), (std::vector<double>{0, 0.5, 1.0}));
  EXPECT_EQ(NiceTicks(-40.0, 35.0, 6), (std::vector<double>{-40, -20, 0, 20}));
}

TEST(NiceTicks, StepIsOneTwoFiveAndCoversOnlyTheRange) {
  const double ranges[][2] = {{-0.37, 1.2}, {3.0, 3.5}, {-36.9, 31.4}, {0.0, 1e-4}, {1e3, 7e5}, {-2, -1}};
  for (const auto& r : ranges) {
    const auto ticks = NiceTicks(r[0], r[1], 6);
    ASSERT_GE(ticks.size(), 2u) << r[0] << ".." << r[1];
    EXPECT_LE(ticks.size(), 13u) << r[0] << ".." << r[1];
    const double step = ticks[1] - ticks[0];
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 ||
                std::abs(mantissa - 5) < 1e-9 || std::abs(mantissa - 10) < 1e-9)
        << "step " << step << " for " << r[0] << ".." << r[1];
    for (std::size_t i = 0; i < ticks.size(); ++i) {
      EXPECT_GE(ticks[i], r[0] - 1e-9 * step);
      EXPECT_LE(ticks[i], r[1] + 1e-9 * step);
      if (i > 0) {
        EXPECT_NEAR(ticks[i] - ticks[i - 1], step, 1e-9 * step);
      }
    }
  }
  EXPECT_TRUE(NiceTicks(3.0, 3.0).empty());
  EXPECT_TRUE(NiceTicks(0.0, NAN).empty());
}

TEST(SvgLinePlot, WellFormedWithAxesLabelsLegendAndSeries) {
  const LinePlot plot = ThreeSeries();
  const std::string svg = RenderSvgLinePlot(plot);
  const auto names = ParseTags(svg);
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names.front(), "svg");
  EXPECT_NE(svg.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  EXPECT_EQ(Count(names, "polyline"), 3);
  EXPECT_EQ(Matches(svg, "class=\"x-label\"[^>]*>([^<]*)<").at(0), "t [s]");
  EXPECT_EQ(Matches(svg, "class=\"y-label\"[^>]*>([^<]*)<").at(0), "EE error x [mm]");
  EXPECT_EQ(Matches(svg, "class=\"plot-title\"[^>]*>([^<]*)<").at(0), "EE vibration x");
  // Legend: one entry per labelled series, in order.
  const auto legend_start = svg.find("<g class=\"legend\">");
  ASSERT_NE(legend_start, std::string::npos);
  const auto legend = Matches(svg.substr(legend_start), "<text[^>]*>([^<]*)</text>");
  EXPECT_EQ(legend, (std::vector<std::string>{"no control", "paper", "schedule"}));
  // The x ticks of 0..10 s are whole seconds, the y ticks include 0.
  const auto x_ticks_start = svg.find("<g class=\"x-ticks\"");
  const auto y_ticks_start = svg.find("<g class=\"y-ticks\"");
  const auto x_ticks = Matches(svg.substr(x_ticks_start, y_ticks_start - x_ticks_start),
                               "<text[^>]*>([^<]*)</text>");
  EXPECT_EQ(x_ticks.front(), "0");
  EXPECT_EQ(x_ticks.back(), "10");
  const auto y_labels = Matches(svg.substr(y_ticks_start, svg.find("</g>", y_ticks_start) - y_ticks_start),
                                "<text[^>]*>([^<]*)</text>");
  EXPECT_NE(std::find(y_labels.begin(), y_labels.end(), "0"), y_labels.end());
  // Distinct colours.
  const auto strokes = Matches(svg, "<g class=\"series\"[^>]*stroke=\"([^\"]*)\"");
  ASSERT_EQ(strokes.size(), 3u);
  EXPECT_NE(strokes[0], strokes[1]);
  EXPECT_NE(strokes[1], strokes[2]);
}

TEST(SvgLinePlot, EveryPointInsideTheFrameAndExtremesOnIt) {
  const LinePlot plot = ThreeSeries();
  const std::string svg = RenderSvgLinePlot(plot);
  const Frame f = FrameOf(svg);
  double min_x = 1e9, max_x = -1e9;
  for (const auto& points : Polylines(svg)) {
    for (const Point& p : PolylinePoints(points)) {
      EXPECT_GE(p.x, f.x - 0.05);
      EXPECT_LE(p.x, f.x + f.w + 0.05);
      EXPECT_GE(p.y, f.y - 0.05);
      EXPECT_LE(p.y, f.y + f.h + 0.05);
      min_x = std::min(min_x, p.x);
      max_x = std::max(max_x, p.x);
    }
  }
  // The x range is the data's: t = 0 on the left edge, t = 10 s on the right edge.
  EXPECT_NEAR(min_x, f.x, 0.051);
  EXPECT_NEAR(max_x, f.x + f.w, 0.051);
}

TEST(SvgLinePlot, DecimationKeepsPeaksAndBoundsTheSize) {
  LinePlot plot;
  plot.title = "long run";
  PlotSeries s;
  s.label = "1 kHz for 100 s";
  for (int i = 0; i < 100000; ++i) {
    s.x.push_back(1e-3 * i);
    s.y.push_back(std::sin(0.05 * i));
  }
  s.y[54321] = 7.0;  // a single-sample spike must stay visible
  s.y[12345] = -3.0;
  plot.series.push_back(s);
  const std::string svg = RenderSvgLinePlot(plot);
  const auto lines = Polylines(svg);
  ASSERT_EQ(lines.size(), 1u);
  const auto points = PolylinePoints(lines[0]);
  EXPECT_LE(points.size(), 4u * plot.width);
  EXPECT_LT(svg.size(), 60000u);
  const Frame f = FrameOf(svg);
  double top = 1e9, bottom = -1e9;
  for (const Point& p : points) {
    top = std::min(top, p.y);
    bottom = std::max(bottom, p.y);
  }
  // Range -3..7 padded by 5 % each side: the spike maps to 0.5/11 of the height from the top.
  EXPECT_NEAR(top, f.y + f.h * 0.5 / 11.0, 0.06);
  EXPECT_NEAR(bottom, f.y + f.h * 10.5 / 11.0, 0.06);
}

TEST(SvgLinePlot, NonFiniteValuesBreakTheLine) {
  LinePlot plot;
  plot.title = "gap";
  PlotSeries s;
  for (int i = 0; i < 20; ++i) {
    s.x.push_back(i);
    s.y.push_back(i == 10 ? NAN : i * i);
  }
  plot.series.push_back(s);
  const std::string svg = RenderSvgLinePlot(plot);
  EXPECT_EQ(Count(ParseTags(svg), "polyline"), 2);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("<g class=\"legend\">"), std::string::npos);  // no labelled series
}

TEST(SvgLinePlot, FixedRangeClipsToTheFrame) {
  LinePlot plot = ThreeSeries();
  plot.y_min = -1.0;
  plot.y_max = 1.0;
  const std::string svg = RenderSvgLinePlot(plot);
  const auto clip = Matches(svg, "<clipPath id=\"([^\"]*)\"");
  ASSERT_EQ(clip.size(), 1u);
  const auto uses = Matches(svg, "clip-path=\"url\\(#([^)]*)\\)\"");
  ASSERT_EQ(uses.size(), 3u);
  for (const auto& u : uses) EXPECT_EQ(u, clip[0]);
  // Two plots in one page must not share the clip id.
  EXPECT_NE(Matches(RenderSvgLinePlot(plot), "<clipPath id=\"([^\"]*)\"").at(0), clip[0]);
}

TEST(SvgLinePlot, EscapesTextAndRejectsBadInput) {
  LinePlot plot = ThreeSeries();
  plot.title = "a<b & \"c\"";
  plot.series[0].label = "x > y";
  const std::string svg = RenderSvgLinePlot(plot);
  ParseTags(svg);
  EXPECT_NE(svg.find("a&lt;b &amp; &quot;c&quot;"), std::string::npos);
  EXPECT_NE(svg.find("x &gt; y"), std::string::npos);
  plot.series[1].y.pop_back();
  EXPECT_THROW(RenderSvgLinePlot(plot), InputError);
  plot = ThreeSeries();
  plot.width = 100;
  EXPECT_THROW(RenderSvgLinePlot(plot), InputError);
}

TEST(SvgLinePlot, ConstantAndEmptySeriesStillGiveAxes) {
  LinePlot plot;
  plot.title = "flat";
  plot.series.push_back(PlotSeries{"constant", {0, 1, 2}, {5, 5, 5}, "", false});
  plot.series.push_back(PlotSeries{"empty", {}, {}, "", true});
  const std::string svg = RenderSvgLinePlot(plot);
  const auto names = ParseTags(svg);
  EXPECT_EQ(Count(names, "polyline"), 1);
  EXPECT_GE(Matches(svg, "<g class=\"y-ticks\"[\\s\\S]*?</g>").size(), 1u);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);  // the dashed legend entry
}

TEST(HtmlDocument, SelfContainedPageWithFigureAndTable) {
  HtmlDocument doc("Study & report");
  doc.Heading("Figure <9>");
  doc.Paragraph("amplitude < 1 mm");
  doc.Figure(RenderSvgLinePlot(ThreeSeries()), "EE error");
  doc.Table({"axis", "max [mm]"}, {{"x", "6.24"}, {"y", "10.5"}}, "seed");
  const std::string html = doc.Render();
  const auto names = ParseTags(html);
  EXPECT_EQ(Count(names, "svg"), 1);
  EXPECT_EQ(Count(names, "tr"), 3);
  EXPECT_EQ(Count(names, "script"), 0);
  EXPECT_EQ(html.find("src="), std::string::npos);  // nothing external
  EXPECT_EQ(html.find("href="), std::string::npos);
  EXPECT_NE(html.find("<title>Study &amp; report</title>"), std::string::npos);
  EXPECT_NE(html.find("Figure &lt;9&gt;"), std::string::npos);
  EXPECT_NE(html.find("<figcaption>EE error</figcaption>"), std::string::npos);
}

}  // namespace
}  // namespace cdpm
