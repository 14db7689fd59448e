// The SVG plotter: nice ticks, peak-keeping decimation to the point budget, one well-formed
// <svg> per plot with its series, legend and no external reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "report/svg_plot.h"

namespace hilrig::report {
namespace {

int Count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(NiceTicks, StepsOfOneTwoOrFive) {
  const Ticks a = NiceTicks(0, 10, 5);
  EXPECT_DOUBLE_EQ(a.step, 2);
  EXPECT_EQ(a.values, (std::vector<double>{0, 2, 4, 6, 8, 10}));
  const Ticks b = NiceTicks(-0.93, 0.07, 6);
  EXPECT_DOUBLE_EQ(b.step, 0.2);
  EXPECT_EQ(b.decimals, 1);
  EXPECT_NEAR(b.values.front(), -0.8, 1e-12);
  const Ticks c = NiceTicks(3, 3, 5);  // empty range: still ticks
  EXPECT_FALSE(c.values.empty());
}

TEST(Decimate, KeepsShortSeriesWhole) {
  const std::vector<double> x = {0, 1, 2, 3}, y = {1, 5, 2, 7};
  EXPECT_EQ(Decimate(x, y).size(), 4u);
}

TEST(Decimate, StaysWithinTheBudgetAndKeepsPeaks) {
  std::vector<double> x, y;
  for (int i = 0; i < 100000; ++i) {
    x.push_back(i * 1e-3);
    y.push_back(std::sin(i * 1e-3) + (i == 54321 ? 10.0 : 0.0) - (i == 777 ? 5.0 : 0.0));
  }
  const auto dut = Decimate(x, y, 2000);
  EXPECT_LE(dut.size(), 2000u);
  EXPECT_GE(dut.size(), 1000u);
  const auto [lo, hi] = std::minmax_element(dut.begin(), dut.end(),
                                            [](auto& a, auto& b) { return a.second < b.second; });
  EXPECT_DOUBLE_EQ(hi->first, 54.321) << "the spike survives";
  EXPECT_DOUBLE_EQ(lo->first, 0.777) << "the dip survives";
  EXPECT_TRUE(std::is_sorted(dut.begin(), dut.end()));
}

TEST(Decimate, DropsTheInsideOfFlatRuns) {
  std::vector<double> x, y;
  for (int i = 0; i < 1000; ++i) {
    x.push_back(i);
    y.push_back(i < 500 ? 0.0 : 1.0);
  }
  const auto dut = Decimate(x, y);
  ASSERT_EQ(dut.size(), 4u);
  EXPECT_EQ(dut[1], std::make_pair(499.0, 0.0));
  EXPECT_EQ(dut[2], std::make_pair(500.0, 1.0));
}

TEST(Decimate, KeepsBreaksAtNonFinitePoints) {
  const double nan = std::nan("");
  const std::vector<double> x = {0, 1, 2, 3, 4}, y = {1, 2, nan, 3, 4};
  const auto dut = Decimate(x, y);
  ASSERT_EQ(dut.size(), 5u);
  EXPECT_TRUE(std::isnan(dut[2].second));
}

TEST(SvgPlot, OneSvgWithTitleLabelsLegendAndSeries) {
  SvgPlot dut("Speed <FL>", "time (s)", "km/h");
  dut.SetId("p7");
  Series a;
  a.label = "run A & co";
  a.x = {0, 1, 2};
  a.y = {100, 50, 0};
  Series b = a;
  b.label = "run B";
  b.style = LineStyle::kDashed;
  b.y = {90, 40, 0};
  dut.Add(a).Add(b);
  const std::string svg = dut.Render();
  EXPECT_EQ(svg.rfind("<svg ", 0), 0u);
  EXPECT_EQ(Count(svg, "<svg"), 1);
  EXPECT_EQ(Count(svg, "</svg>"), 1);
  EXPECT_EQ(Count(svg, "<polyline"), 2);
  EXPECT_NE(svg.find("Speed &lt;FL&gt;"), std::string::npos) << "escaped title";
  EXPECT_NE(svg.find("run A &amp; co"), std::string::npos) << "legend";
  EXPECT_NE(svg.find("time (s)"), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  EXPECT_NE(svg.find("id=\"p7-clip\""), std::string::npos);
  EXPECT_EQ(svg.find("http"), std::string::npos) << "no xmlns or other URL";
}

TEST(SvgPlot, EveryPolylineHasAtMostTheBudget) {
  Series s;
  for (int i = 0; i < 50000; ++i) {
    s.x.push_back(i);
    s.y.push_back(std::cos(i * 0.01));
  }
  SvgPlot dut("t", "x", "y");
  dut.Add(s);
  const std::string svg = dut.Render();
  const std::size_t p = svg.find("points=\"");
  ASSERT_NE(p, std::string::npos);
  const std::string pts = svg.substr(p + 8, svg.find('"', p + 8) - p - 8);
  EXPECT_LE(std::count(pts.begin(), pts.end(), ','), static_cast<long>(kMaxPointsPerSeries));
}

TEST(SvgPlot, EqualAspectUsesOneScale) {
  Series s;
  s.x = {0, 100};
  s.y = {0, 10};
  SvgPlot dut("xy", "x (m)", "y (m)");
  dut.SetEqualAspect(true).SetSize(1000, 400).Add(s);
  const std::string svg = dut.Render();
  // Two points of the polyline: the pixel distances along x and y are in the data's ratio.
  const std::size_t p = svg.find("points=\"");
  ASSERT_NE(p, std::string::npos) << svg;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  ASSERT_EQ(std::sscanf(svg.c_str() + p + 8, "%lf,%lf %lf,%lf", &x0, &y0, &x1, &y1), 4);
  EXPECT_NEAR((y0 - y1) / (x1 - x0), 10.0 / 100.0, 0.01);
}

TEST(SvgPlot, MarkersAreCircles) {
  Markers m;
  m.label = "cones";
  m.x = {1, 2, 3};
  m.y = {0, 0, 0};
  SvgPlot dut("c", "x", "y");
  dut.Add(m);
  EXPECT_EQ(Count(dut.Render(), "<circle"), 3 + 1) << "three cones and the legend's dot";
}

TEST(SvgBandChart, OneRectPerRunOfEqualValues) {
  SvgBandChart dut("phases", "t (s)");
  dut.SetCategories({"a", "b", "c"}, {"#111", "#222", "#333"});
  BandRow r;
  r.label = "FL";
  r.t = {0, 1, 2, 3, 4};
  r.value = {0, 0, 2, 2, 1};
  r.t_end = 5;
  dut.Add(r);
  const std::string svg = dut.Render();
  EXPECT_EQ(Count(svg, "<svg"), 1);
  EXPECT_EQ(Count(svg, "fill=\"#333\""), 1 + 1) << "one band and its legend box";
  EXPECT_EQ(Count(svg, "fill=\"#111\""), 1 + 1);
}

TEST(FormatFixed, NoNegativeZero) {
  EXPECT_EQ(FormatFixed(-0.0001, 2), "0.00");
  EXPECT_EQ(FormatFixed(-1.5, 1), "-1.5");
  EXPECT_EQ(FormatFixed(2.0, 0), "2");
}

}  // namespace
}  // namespace hilrig::report
