#include "report/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace hilrig::report {
namespace {

// Margins of the plot area inside the SVG, px.
constexpr double kLeft = 64, kRight = 18, kTop = 30, kBottom = 46;
constexpr double kLegendRow = 17;
constexpr double kCharPx = 6.3;  // mean advance of the 11 px sans-serif labels

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(hi >= lo); }
};

std::string DashArray(LineStyle s) {
  switch (s) {
    case LineStyle::kSolid:
      return "";
    case LineStyle::kDashed:
      return " stroke-dasharray=\"7 4\"";
    case LineStyle::kDotted:
      return " stroke-dasharray=\"2 3\"";
  }
  return "";
}

std::string Px(double v) { return FormatFixed(v, 1); }

struct LegendItem {
  std::string label, color;
  LineStyle style = LineStyle::kSolid;
  enum Kind { kLine, kDot, kBox } kind = kLine;
};

// Lays the legend out in rows under the plot; returns its height and appends its SVG.
double Legend(const std::vector<LegendItem>& items, double x0, double y0, double width,
              std::string* out) {
  if (items.empty()) return 0;
  double x = x0, y = y0 + 12;
  int rows = 1;
  for (const LegendItem& it : items) {
    const double w = 30 + kCharPx * static_cast<double>(it.label.size()) + 16;
    if (x > x0 && x + w > x0 + width) {
      x = x0;
      y += kLegendRow;
      ++rows;
    }
    switch (it.kind) {
      case LegendItem::kLine:
        *out += "<line x1=\"" + Px(x) + "\" y1=\"" + Px(y - 4) + "\" x2=\"" + Px(x + 24) +
                "\" y2=\"" + Px(y - 4) + "\" stroke=\"" + it.color + "\" stroke-width=\"2\"" +
                DashArray(it.style) + "/>";
        break;
      case LegendItem::kDot:
        *out += "<circle cx=\"" + Px(x + 12) + "\" cy=\"" + Px(y - 4) + "\" r=\"3\" fill=\"" +
                it.color + "\"/>";
        break;
      case LegendItem::kBox:
        *out += "<rect x=\"" + Px(x + 6) + "\" y=\"" + Px(y - 10) +
                "\" width=\"12\" height=\"12\" fill=\"" + it.color + "\" stroke=\"#888\"/>";
        break;
    }
    *out += "<text x=\"" + Px(x + 30) + "\" y=\"" + Px(y) + "\" class=\"lg\">" +
            EscapeXml(it.label) + "</text>";
    x += w;
  }
  return rows * kLegendRow + 6;
}

std::string Head(const std::string& id, double w, double h, const std::string& title) {
  return "<svg class=\"plot\" id=\"" + EscapeXml(id) + "\" viewBox=\"0 0 " + Px(w) + " " + Px(h) +
         "\" width=\"" + Px(w) + "\" height=\"" + Px(h) + "\" role=\"img\" aria-label=\"" +
         EscapeXml(title) + "\"><title>" + EscapeXml(title) +
         "</title><style>text{font-family:sans-serif;font-size:11px;fill:#222}"
         ".tt{font-size:13px;font-weight:bold}.lg{font-size:11px}.ax{font-size:11px;fill:#444}"
         "</style><rect x=\"0\" y=\"0\" width=\"" +
         Px(w) + "\" height=\"" + Px(h) + "\" fill=\"#fff\"/><text class=\"tt\" x=\"" + Px(kLeft) +
         "\" y=\"18\">" + EscapeXml(title) + "</text>";
}

}  // namespace

std::string FormatFixed(double v, int decimals) {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s(buf);
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

std::string EscapeXml(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

Ticks NiceTicks(double lo, double hi, int target_count) {
  Ticks t;
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
  if (!(hi > lo)) hi = lo + 1;
  const double raw = (hi - lo) / std::max(target_count, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  t.step = (norm < 1.5 ? 1.0 : norm < 3.5 ? 2.0 : norm < 7.5 ? 5.0 : 10.0) * mag;
  t.decimals = std::max(0, -static_cast<int>(std::floor(std::log10(t.step) + 1e-9)));
  const double first = std::ceil(lo / t.step - 1e-9) * t.step;
  for (int i = 0; i < 1000; ++i) {
    const double v = first + i * t.step;
    if (v > hi + 1e-9 * t.step) break;
    t.values.push_back(std::fabs(v) < 1e-12 * t.step ? 0.0 : v);
  }
  return t;
}

std::vector<std::pair<double, double>> Decimate(const std::vector<double>& x,
                                                const std::vector<double>& y,
                                                std::size_t max_points) {
  const std::size_t n = std::min(x.size(), y.size());
  std::vector<std::size_t> keep;
  if (n <= max_points || max_points < 8) {
    keep.resize(n);
    for (std::size_t i = 0; i < n; ++i) keep[i] = i;
  } else {
    const std::size_t buckets = max_points / 4;
    const std::size_t size = (n + buckets - 1) / buckets;
    keep.reserve(max_points);
    for (std::size_t b0 = 0; b0 < n; b0 += size) {
      const std::size_t b1 = std::min(n, b0 + size);
      std::size_t lo = b1, hi = b1, first = b1, last = b1, bad = b1;
      for (std::size_t i = b0; i < b1; ++i) {
        if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
          if (bad == b1) bad = i;
          continue;
        }
        if (first == b1) first = i;
        last = i;
        if (lo == b1 || y[i] < y[lo]) lo = i;
        if (hi == b1 || y[i] > y[hi]) hi = i;
      }
      std::size_t pick[5] = {first, lo, hi, last, bad};
      std::sort(pick, pick + 5);
      for (std::size_t k = 0; k < 5; ++k) {
        if (pick[k] != b1 && (k == 0 || pick[k] != pick[k - 1])) keep.push_back(pick[k]);
      }
    }
  }
  std::vector<std::pair<double, double>> out;
  out.reserve(keep.size());
  for (std::size_t j = 0; j < keep.size(); ++j) {
    const double yj = y[keep[j]];
    const bool inner = j > 0 && j + 1 < keep.size() && std::isfinite(yj) && y[keep[j - 1]] == yj &&
                       y[keep[j + 1]] == yj && std::isfinite(x[keep[j]]);
    if (!inner) out.emplace_back(x[keep[j]], yj);
  }
  return out;
}

// --- SvgPlot ----------------------------------------------------------------------------------

SvgPlot::SvgPlot(std::string title, std::string x_label, std::string y_label)
    : title_(std::move(title)), x_label_(std::move(x_label)), y_label_(std::move(y_label)) {}

SvgPlot& SvgPlot::Add(Series s) {
  series_.push_back(std::move(s));
  return *this;
}
SvgPlot& SvgPlot::Add(Markers m) {
  markers_.push_back(std::move(m));
  return *this;
}
SvgPlot& SvgPlot::SetXRange(double lo, double hi) {
  x_fixed_ = true;
  x_lo_ = lo;
  x_hi_ = hi;
  return *this;
}
SvgPlot& SvgPlot::SetYRange(double lo, double hi) {
  y_fixed_ = true;
  y_lo_ = lo;
  y_hi_ = hi;
  return *this;
}
SvgPlot& SvgPlot::SetEqualAspect(bool on) {
  equal_ = on;
  return *this;
}
SvgPlot& SvgPlot::SetSize(double w, double h) {
  w_ = w;
  h_ = h;
  return *this;
}
SvgPlot& SvgPlot::SetYCategories(std::vector<std::string> names) {
  categories_ = std::move(names);
  return *this;
}
SvgPlot& SvgPlot::SetId(std::string id) {
  id_ = std::move(id);
  return *this;
}

std::string SvgPlot::Render() const {
  // Data ranges.
  Range xr, yr;
  for (const Series& s : series_) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        xr.Add(s.x[i]);
        yr.Add(s.y[i]);
      }
    }
  }
  for (const Markers& m : markers_) {
    for (std::size_t i = 0; i < m.x.size() && i < m.y.size(); ++i) {
      xr.Add(m.x[i]);
      yr.Add(m.y[i]);
    }
  }
  const bool no_data = xr.empty();
  if (no_data) xr = Range{0, 1}, yr = Range{0, 1};
  double xlo = x_fixed_ ? x_lo_ : xr.lo, xhi = x_fixed_ ? x_hi_ : xr.hi;
  double ylo = y_fixed_ ? y_lo_ : yr.lo, yhi = y_fixed_ ? y_hi_ : yr.hi;
  if (!(xhi > xlo)) xhi = xlo + 1;
  if (!categories_.empty()) {
    ylo = -0.5;
    yhi = static_cast<double>(categories_.size()) - 0.5;
  } else if (!y_fixed_) {
    const double span = yhi - ylo;
    const double pad = span > 0 ? 0.05 * span : std::max(std::fabs(ylo) * 0.1, 0.5);
    ylo -= pad;
    yhi += pad;
  }

  double w = w_, h = h_;
  Ticks xt, yt;
  if (equal_) {
    // The same scale on both axes: fit the data into the width, let the height follow within
    // [80, h_], and widen the other range around its centre to keep the scale.
    const double pad = 0.03 * std::max(xhi - xlo, yhi - ylo);
    xlo -= pad, xhi += pad, ylo -= pad, yhi += pad;
    double scale = std::min(w / (xhi - xlo), h_ / (yhi - ylo));
    h = std::clamp(scale * (yhi - ylo), 80.0, h_);
    scale = std::min(w / (xhi - xlo), h / (yhi - ylo));
    const double xc = 0.5 * (xlo + xhi), yc = 0.5 * (ylo + yhi);
    xlo = xc - 0.5 * w / scale, xhi = xc + 0.5 * w / scale;
    ylo = yc - 0.5 * h / scale, yhi = yc + 0.5 * h / scale;
    xt = NiceTicks(xlo, xhi, 10);
    yt = NiceTicks(ylo, yhi, std::max(2, static_cast<int>(h / 40)));
  } else {
    xt = NiceTicks(xlo, xhi, 10);
    if (!x_fixed_ && !xt.values.empty()) {
      xlo = std::floor(xlo / xt.step + 1e-9) * xt.step;
      xhi = std::ceil(xhi / xt.step - 1e-9) * xt.step;
      xt = NiceTicks(xlo, xhi, 10);
    }
    if (categories_.empty()) {
      yt = NiceTicks(ylo, yhi, 6);
      if (!y_fixed_) {
        ylo = std::floor(ylo / yt.step + 1e-9) * yt.step;
        yhi = std::ceil(yhi / yt.step - 1e-9) * yt.step;
        yt = NiceTicks(ylo, yhi, 6);
      }
    }
  }
  auto X = [&](double v) { return kLeft + (v - xlo) / (xhi - xlo) * w; };
  auto Y = [&](double v) { return kTop + h - (v - ylo) / (yhi - ylo) * h; };

  std::vector<LegendItem> legend;
  for (const Series& s : series_) {
    if (!s.label.empty()) legend.push_back({s.label, s.color, s.style, LegendItem::kLine});
  }
  for (const Markers& m : markers_) {
    if (!m.label.empty()) legend.push_back({m.label, m.color, LineStyle::kSolid, LegendItem::kDot});
  }
  std::string legend_svg;
  const double legend_h = Legend(legend, kLeft, kTop + h + kBottom - 4, w, &legend_svg);
  const double total_w = kLeft + w + kRight, total_h = kTop + h + kBottom + legend_h;

  std::string o = Head(id_, total_w, total_h, title_);
  // Grid and tick labels.
  o += "<g stroke=\"#e3e3e3\" stroke-width=\"1\">";
  for (const double v : xt.values) {
    o += "<line x1=\"" + Px(X(v)) + "\" y1=\"" + Px(kTop) + "\" x2=\"" + Px(X(v)) + "\" y2=\"" +
         Px(kTop + h) + "\"/>";
  }
  if (categories_.empty()) {
    for (const double v : yt.values) {
      o += "<line x1=\"" + Px(kLeft) + "\" y1=\"" + Px(Y(v)) + "\" x2=\"" + Px(kLeft + w) +
           "\" y2=\"" + Px(Y(v)) + "\"/>";
    }
  } else {
    for (std::size_t c = 0; c < categories_.size(); ++c) {
      const double v = static_cast<double>(c);
      o += "<line x1=\"" + Px(kLeft) + "\" y1=\"" + Px(Y(v)) + "\" x2=\"" + Px(kLeft + w) +
           "\" y2=\"" + Px(Y(v)) + "\"/>";
    }
  }
  o += "</g>";
  for (const double v : xt.values) {
    o += "<text class=\"ax\" x=\"" + Px(X(v)) + "\" y=\"" + Px(kTop + h + 15) +
         "\" text-anchor=\"middle\">" + FormatFixed(v, xt.decimals) + "</text>";
  }
  if (categories_.empty()) {
    for (const double v : yt.values) {
      o += "<text class=\"ax\" x=\"" + Px(kLeft - 5) + "\" y=\"" + Px(Y(v) + 4) +
           "\" text-anchor=\"end\">" + FormatFixed(v, yt.decimals) + "</text>";
    }
  } else {
    for (std::size_t c = 0; c < categories_.size(); ++c) {
      o += "<text class=\"ax\" x=\"" + Px(kLeft - 5) + "\" y=\"" +
           Px(Y(static_cast<double>(c)) + 4) + "\" text-anchor=\"end\">" +
           EscapeXml(categories_[c]) + "</text>";
    }
  }
  o += "<rect x=\"" + Px(kLeft) + "\" y=\"" + Px(kTop) + "\" width=\"" + Px(w) + "\" height=\"" +
       Px(h) + "\" fill=\"none\" stroke=\"#888\"/>";
  o += "<text class=\"ax\" x=\"" + Px(kLeft + w / 2) + "\" y=\"" + Px(kTop + h + 33) +
       "\" text-anchor=\"middle\">" + EscapeXml(x_label_) + "</text>";
  o += "<text class=\"ax\" transform=\"translate(14 " + Px(kTop + h / 2) +
       ") rotate(-90)\" text-anchor=\"middle\">" + EscapeXml(y_label_) + "</text>";
  if (no_data) {
    o += "<text class=\"ax\" x=\"" + Px(kLeft + w / 2) + "\" y=\"" + Px(kTop + h / 2) +
         "\" text-anchor=\"middle\">no data</text>";
  }

  // Data, clipped to the plot area.
  const std::string clip = id_ + "-clip";
  o += "<clipPath id=\"" + EscapeXml(clip) + "\"><rect x=\"" + Px(kLeft) + "\" y=\"" + Px(kTop) +
       "\" width=\"" + Px(w) + "\" height=\"" + Px(h) + "\"/></clipPath><g clip-path=\"url(#" +
       EscapeXml(clip) + ")\" fill=\"none\" stroke-linejoin=\"round\">";
  for (const Series& s : series_) {
    std::vector<std::pair<double, double>> pts;
    if (s.step) {
      // The change points only, then the steps drawn out.
      std::vector<double> cx, cy;
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (i == 0 || i + 1 == s.x.size() || s.y[i] != s.y[i - 1]) {
          cx.push_back(s.x[i]);
          cy.push_back(s.y[i]);
        }
      }
      for (const auto& p : Decimate(cx, cy, kMaxPointsPerSeries / 2)) {
        if (!pts.empty() && std::isfinite(pts.back().second)) {
          pts.emplace_back(p.first, pts.back().second);
        }
        pts.push_back(p);
      }
    } else {
      pts = Decimate(s.x, s.y);
    }
    const std::string attrs = "stroke=\"" + s.color + "\" stroke-width=\"" +
                              FormatFixed(s.width_px, 1) + "\"" + DashArray(s.style);
    std::string line;
    int count = 0;
    auto flush = [&] {
      if (count >= 2) o += "<polyline " + attrs + " points=\"" + line + "\"/>";
      line.clear();
      count = 0;
    };
    for (const auto& [px, py] : pts) {
      if (!std::isfinite(px) || !std::isfinite(py)) {
        flush();
        continue;
      }
      if (count) line += ' ';
      line += Px(X(px)) + "," + Px(Y(py));
      ++count;
    }
    flush();
  }
  for (const Markers& m : markers_) {
    o += "<g fill=\"" + m.color + "\" stroke=\"none\">";
    for (std::size_t i = 0; i < m.x.size() && i < m.y.size(); ++i) {
      if (!std::isfinite(m.x[i]) || !std::isfinite(m.y[i])) continue;
      o += "<circle cx=\"" + Px(X(m.x[i])) + "\" cy=\"" + Px(Y(m.y[i])) + "\" r=\"" +
           FormatFixed(m.radius_px, 1) + "\"/>";
    }
    o += "</g>";
  }
  o += "</g>";
  o += legend_svg;
  o += "</svg>";
  return o;
}

// --- SvgBandChart -------------------------------------------------------------------------------

SvgBandChart::SvgBandChart(std::string title, std::string x_label)
    : title_(std::move(title)), x_label_(std::move(x_label)) {}

SvgBandChart& SvgBandChart::SetCategories(std::vector<std::string> names,
                                          std::vector<std::string> colors) {
  names_ = std::move(names);
  colors_ = std::move(colors);
  return *this;
}
SvgBandChart& SvgBandChart::Add(BandRow row) {
  rows_.push_back(std::move(row));
  return *this;
}
SvgBandChart& SvgBandChart::SetXRange(double lo, double hi) {
  x_fixed_ = true;
  x_lo_ = lo;
  x_hi_ = hi;
  return *this;
}
SvgBandChart& SvgBandChart::SetWidth(double w) {
  w_ = w;
  return *this;
}
SvgBandChart& SvgBandChart::SetId(std::string id) {
  id_ = std::move(id);
  return *this;
}

std::string SvgBandChart::Render() const {
  constexpr double kRowH = 14, kRowGap = 3;
  std::size_t longest = 0;
  Range xr;
  double rows_h = 0;
  for (const BandRow& r : rows_) {
    longest = std::max(longest, r.label.size());
    for (const double t : r.t) xr.Add(t);
    xr.Add(r.t_end);
    rows_h += r.gap_before_px + kRowH + kRowGap;
  }
  if (xr.empty()) xr = Range{0, 1};
  double xlo = x_fixed_ ? x_lo_ : xr.lo, xhi = x_fixed_ ? x_hi_ : xr.hi;
  if (!(xhi > xlo)) xhi = xlo + 1;
  Ticks xt = NiceTicks(xlo, xhi, 10);
  if (!x_fixed_) {
    xlo = std::floor(xlo / xt.step + 1e-9) * xt.step;
    xhi = std::ceil(xhi / xt.step - 1e-9) * xt.step;
    xt = NiceTicks(xlo, xhi, 10);
  }
  const double left = std::min(380.0, 14 + kCharPx * static_cast<double>(longest));
  const double w = std::max(200.0, w_ - left + kLeft);
  const double h = std::max(rows_h, kRowH);
  auto X = [&](double v) { return left + (std::clamp(v, xlo, xhi) - xlo) / (xhi - xlo) * w; };

  std::vector<LegendItem> legend;
  for (std::size_t c = 0; c < names_.size(); ++c) {
    legend.push_back(
        {names_[c], c < colors_.size() ? colors_[c] : "#999", LineStyle::kSolid, LegendItem::kBox});
  }
  std::string legend_svg;
  const double legend_h = Legend(legend, left, kTop + h + kBottom - 4, w, &legend_svg);
  const double total_w = left + w + kRight, total_h = kTop + h + kBottom + legend_h;

  std::string o = Head(id_, total_w, total_h, title_);
  o += "<g stroke=\"#e3e3e3\">";
  for (const double v : xt.values) {
    o += "<line x1=\"" + Px(X(v)) + "\" y1=\"" + Px(kTop) + "\" x2=\"" + Px(X(v)) + "\" y2=\"" +
         Px(kTop + h) + "\"/>";
  }
  o += "</g>";
  for (const double v : xt.values) {
    o += "<text class=\"ax\" x=\"" + Px(X(v)) + "\" y=\"" + Px(kTop + h + 15) +
         "\" text-anchor=\"middle\">" + FormatFixed(v, xt.decimals) + "</text>";
  }
  o += "<text class=\"ax\" x=\"" + Px(left + w / 2) + "\" y=\"" + Px(kTop + h + 33) +
       "\" text-anchor=\"middle\">" + EscapeXml(x_label_) + "</text>";
  double y = kTop;
  for (const BandRow& r : rows_) {
    y += r.gap_before_px;
    o += "<text class=\"ax\" x=\"" + Px(left - 6) + "\" y=\"" + Px(y + kRowH - 3) +
         "\" text-anchor=\"end\">" + EscapeXml(r.label) + "</text>";
    o += "<g stroke=\"none\">";
    const std::size_t n = std::min(r.t.size(), r.value.size());
    std::size_t i = 0;
    while (i < n) {
      std::size_t j = i + 1;
      while (j < n && r.value[j] == r.value[i]) ++j;
      const double t0 = r.t[i], t1 = j < n ? r.t[j] : std::max(r.t_end, r.t[n - 1]);
      const int c = r.value[i];
      const std::string color =
          c >= 0 && static_cast<std::size_t>(c) < colors_.size() ? colors_[c] : "#000";
      const double x0 = X(t0), x1 = X(t1);
      if (x1 > x0) {
        o += "<rect x=\"" + Px(x0) + "\" y=\"" + Px(y) + "\" width=\"" +
             FormatFixed(std::max(x1 - x0, 0.3), 2) + "\" height=\"" + Px(kRowH) + "\" fill=\"" +
             color + "\"/>";
      }
      i = j;
    }
    o += "</g>";
    y += kRowH + kRowGap;
  }
  o += "<rect x=\"" + Px(left) + "\" y=\"" + Px(kTop) + "\" width=\"" + Px(w) + "\" height=\"" +
       Px(h) + "\" fill=\"none\" stroke=\"#888\"/>";
  o += legend_svg;
  o += "</svg>";
  return o;
}

}  // namespace hilrig::report
