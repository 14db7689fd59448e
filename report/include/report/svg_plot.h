#pragma once
/// @file
/// A small SVG plotter for the report: line plots with axes, ticks, labels, a legend and several
/// series (decimated to at most kMaxPointsPerSeries points each, peaks kept), optional equal
/// aspect (trajectories) and markers (cones); and band charts (a categorical value per row over
/// time, e.g. the ABS phase per wheel). Each Render() is one self-contained <svg> element for
/// inline use in HTML (no xmlns, no external references, fonts from the viewer).

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace hilrig::report {

/// Each series is reduced to about this many points (min/max per bucket).
inline constexpr std::size_t kMaxPointsPerSeries = 2000;

enum class LineStyle { kSolid, kDashed, kDotted };

struct Series {
  std::string label;  ///< legend text; empty: not in the legend
  std::string color = "#1f77b4";
  LineStyle style = LineStyle::kSolid;
  double width_px = 1.5;
  bool step = false;         ///< each value holds until the next x
  std::vector<double> x, y;  ///< same length; non-finite points break the line
};

/// Points drawn as small circles (e.g. cones).
struct Markers {
  std::string label;
  std::string color = "#ff7f0e";
  double radius_px = 2.5;
  std::vector<double> x, y;
};

/// Evenly spaced "nice" tick values (1, 2 or 5 times a power of ten) covering [lo, hi].
struct Ticks {
  double step = 1;
  std::vector<double> values;
  int decimals = 0;  ///< for labels
};
Ticks NiceTicks(double lo, double hi, int target_count);

/// Reduces a polyline to at most max_points: per bucket of consecutive points the first, min,
/// max and last (in order), so peaks survive; then drops the inner points of runs of equal y.
/// Non-finite points are kept as breaks.
std::vector<std::pair<double, double>> Decimate(const std::vector<double>& x,
                                                const std::vector<double>& y,
                                                std::size_t max_points = kMaxPointsPerSeries);

/// Formats a number for SVG coordinates and labels (fixed decimals, no "-0").
std::string FormatFixed(double v, int decimals);

/// Escapes &, <, >, " and ' for HTML/SVG text and attributes.
std::string EscapeXml(const std::string& s);

class SvgPlot {
 public:
  SvgPlot(std::string title, std::string x_label, std::string y_label);

  SvgPlot& Add(Series s);
  SvgPlot& Add(Markers m);
  SvgPlot& SetXRange(double lo, double hi);
  SvgPlot& SetYRange(double lo, double hi);
  /// One metre is as long on both axes; the plot's height follows the data (within limits).
  SvgPlot& SetEqualAspect(bool on);
  /// Plot area size in px (the SVG adds margins, title and legend).
  SvgPlot& SetSize(double width_px, double height_px);
  /// Category names for integer y values 0..n-1 (ticks at the integers).
  SvgPlot& SetYCategories(std::vector<std::string> names);
  /// Id of the element (unique in the document; used for the clip path).
  SvgPlot& SetId(std::string id);

  std::size_t series_count() const { return series_.size(); }
  std::string Render() const;

 private:
  std::string title_, x_label_, y_label_, id_ = "plot";
  std::vector<Series> series_;
  std::vector<Markers> markers_;
  bool x_fixed_ = false, y_fixed_ = false, equal_ = false;
  double x_lo_ = 0, x_hi_ = 1, y_lo_ = 0, y_hi_ = 1;
  double w_ = 820, h_ = 240;
  std::vector<std::string> categories_;
};

/// One row of a band chart: value[i] holds from t[i] to t[i + 1] (the last to t_end).
struct BandRow {
  std::string label;
  std::vector<double> t;
  std::vector<int> value;
  double t_end = 0;
  double gap_before_px = 0;  ///< extra space above the row (between groups)
};

class SvgBandChart {
 public:
  SvgBandChart(std::string title, std::string x_label);
  /// Category i is drawn in colors[i] and named names[i] in the legend.
  SvgBandChart& SetCategories(std::vector<std::string> names, std::vector<std::string> colors);
  SvgBandChart& Add(BandRow row);
  SvgBandChart& SetXRange(double lo, double hi);
  SvgBandChart& SetWidth(double width_px);
  SvgBandChart& SetId(std::string id);
  std::string Render() const;

 private:
  std::string title_, x_label_, id_ = "bands";
  std::vector<std::string> names_, colors_;
  std::vector<BandRow> rows_;
  bool x_fixed_ = false;
  double x_lo_ = 0, x_hi_ = 1, w_ = 820;
};

}  // namespace hilrig::report
