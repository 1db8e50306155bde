// Plots (plot.h). Scatter plots: the axes' range from the points (decades on log axes), a
// frame with ticks, the points as 5 px discs, the diagonal, the legend. Bar charts: rows of
// bars from a zero line, ticks at round steps, open-ended bars for lower bounds, the legend.
#include <graspsim/engine/plot.h>

#include <graspsim/planner/error.h>
#include <graspsim/planner/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace gs {
namespace {

void plot_disc(Image& im, double cx, double cy, double r, const std::array<uint8_t, 4>& c) {
  for (int y = static_cast<int>(cy - r); y <= static_cast<int>(cy + r) + 1; ++y)
    for (int x = static_cast<int>(cx - r); x <= static_cast<int>(cx + r) + 1; ++x)
      if (x >= 0 && y >= 0 && x < im.width && y < im.height && (x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r)
        im.set_pixel(x, y, c);
}

void plot_line(Image& im, double x0, double y0, double x1, double y1, const std::array<uint8_t, 4>& c) {
  const int n = static_cast<int>(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) + 1;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    const int x = static_cast<int>(std::lround(x0 + t * (x1 - x0))), y = static_cast<int>(std::lround(y0 + t * (y1 - y0)));
    if (x >= 0 && y >= 0 && x < im.width && y < im.height) im.set_pixel(x, y, c);
  }
}

void plot_rect(Image& im, int x0, int y0, int x1, int y1, const std::array<uint8_t, 4>& c) {
  for (int y = std::max(0, y0); y < std::min(im.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(im.width, x1); ++x) im.set_pixel(x, y, c);
}

// a round tick step (1, 2 or 5 x 10^k) for about `ticks` steps up to hi > 0
double plot_step(double hi, int ticks) {
  const double raw = hi / ticks, decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * decade >= raw) return m * decade;
  return 10.0 * decade;
}

}  // namespace

Image scatter_plot(const std::vector<PlotSeries>& series, const PlotOptions& o) {
  if (o.width < 200 || o.height < 200)
    throw InputError("scatter plot: size " + std::to_string(o.width) + " x " + std::to_string(o.height) +
                     " is below 200 x 200 pixels");
  auto usable = [&](const std::array<double, 2>& p) {
    return std::isfinite(p[0]) && std::isfinite(p[1]) && (!o.log_axes || (p[0] > 0.0 && p[1] > 0.0));
  };
  auto tx = [&](double v) { return o.log_axes ? std::log10(v) : v; };
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const PlotSeries& s : series)
    for (const auto& p : s.xy)
      if (usable(p)) {
        lo = std::min({lo, tx(p[0]), tx(p[1])});
        hi = std::max({hi, tx(p[0]), tx(p[1])});
      }
  if (!(lo <= hi)) throw InputError("scatter plot: no point to plot");
  // one range for both axes (the diagonal stays diagonal): whole decades on log axes
  if (o.log_axes) {
    lo = std::floor(lo);
    hi = std::ceil(hi);
  }
  if (hi - lo < 1e-12) {
    lo -= 0.5;
    hi += 0.5;
  }
  Image im = make_image(o.width, o.height);
  const int left = 90, right = 30, top = 60, bottom = 80;
  const double pw = o.width - left - right, ph = o.height - top - bottom;
  auto px = [&](double v) { return left + (v - lo) / (hi - lo) * pw; };
  auto py = [&](double v) { return top + ph - (v - lo) / (hi - lo) * ph; };
  const std::array<uint8_t, 4> black{0, 0, 0, 255}, grey{190, 190, 190, 255};
  // ticks: the decades on log axes, 5 steps on linear ones
  const int steps = o.log_axes ? static_cast<int>(std::lround(hi - lo)) : 5;
  for (int i = 0; i <= steps; ++i) {
    const double v = lo + (hi - lo) * i / steps;
    plot_line(im, px(v), top, px(v), top + ph, grey);
    plot_line(im, left, py(v), left + pw, py(v), grey);
    const std::string t = o.log_axes ? format_number(std::pow(10.0, v)) : format_number(v);
    draw_text(im, static_cast<int>(px(v)) - 10, top + static_cast<int>(ph) + 8, t, black, 2);
    draw_text(im, 8, static_cast<int>(py(v)) - 6, t, black, 2);
  }
  plot_line(im, left, top, left + pw, top, black);
  plot_line(im, left, top + ph, left + pw, top + ph, black);
  plot_line(im, left, top, left, top + ph, black);
  plot_line(im, left + pw, top, left + pw, top + ph, black);
  if (o.diagonal) plot_line(im, px(lo), py(lo), px(hi), py(hi), {120, 120, 120, 255});
  for (const PlotSeries& s : series)
    for (const auto& p : s.xy)
      if (usable(p)) plot_disc(im, px(tx(p[0])), py(tx(p[1])), 2.5, s.colour);
  draw_text(im, left, 18, o.title, black, 2);
  draw_text(im, left + static_cast<int>(pw / 2) - 4 * static_cast<int>(o.x_label.size()), o.height - 36, o.x_label, black, 2);
  draw_text(im, 8, top - 24, o.y_label, black, 2);
  int ly = top + 10;
  for (const PlotSeries& s : series) {
    plot_disc(im, left + 20, ly + 6, 4, s.colour);
    draw_text(im, left + 32, ly, s.label, black, 2);
    ly += 24;
  }
  return im;
}

Image bar_plot(const std::vector<std::string>& categories, const std::vector<BarSeries>& series,
               const BarPlotOptions& o) {
  if (o.width < 300 || o.row_height < 12)
    throw InputError("bar plot: width " + std::to_string(o.width) + " and row height " + std::to_string(o.row_height) +
                     " must be at least 300 and 12 pixels");
  if (categories.empty()) throw InputError("bar plot: no category");
  double hi = 0.0;
  for (const BarSeries& s : series) {
    if (s.values.size() != categories.size() || (!s.at_least.empty() && s.at_least.size() != categories.size()))
      throw InputError("bar plot: series '" + s.label + "' has " + std::to_string(s.values.size()) + " values for " +
                       std::to_string(categories.size()) + " categories");
    for (double v : s.values) {
      if (v < 0.0) throw InputError("bar plot: series '" + s.label + "' has a negative value " + format_number(v));
      if (std::isfinite(v)) hi = std::max(hi, v);
    }
  }
  if (!(hi > 0.0)) hi = 1.0;
  const double step = plot_step(hi, 5);
  hi = std::ceil(hi / step - 1e-9) * step;
  int label_w = 0;
  for (const std::string& c : categories) label_w = std::max(label_w, text_size(c, 2)[0]);
  const int left = label_w + 20, right = 40, top = 50 + 24 * static_cast<int>(series.size()), bottom = 60;
  const int rows = static_cast<int>(categories.size());
  Image im = make_image(o.width, top + rows * o.row_height + bottom);
  const double pw = o.width - left - right;
  if (pw < 50) throw InputError("bar plot: width " + std::to_string(o.width) + " leaves no room beside the labels");
  auto px = [&](double v) { return left + v / hi * pw; };
  const std::array<uint8_t, 4> black{0, 0, 0, 255}, grey{200, 200, 200, 255};
  const int ph = rows * o.row_height;
  for (double v = 0.0; v <= hi + 1e-9 * hi; v += step) {
    plot_line(im, px(v), top, px(v), top + ph, grey);
    draw_text(im, static_cast<int>(px(v)) - 8, top + ph + 8, format_number(v), black, 2);
  }
  plot_line(im, left, top, left, top + ph, black);
  plot_line(im, left, top + ph, left + pw, top + ph, black);
  const int n = std::max<int>(1, static_cast<int>(series.size()));
  const int bar_h = std::max(3, (o.row_height - 6) / n);
  for (int r = 0; r < rows; ++r) {
    const int y0 = top + r * o.row_height + 3;
    draw_text(im, 8, y0 + o.row_height / 2 - 10, categories[static_cast<size_t>(r)], black, 2);
    for (int k = 0; k < static_cast<int>(series.size()); ++k) {
      const BarSeries& s = series[static_cast<size_t>(k)];
      const double v = s.values[static_cast<size_t>(r)];
      if (!std::isfinite(v)) continue;
      const int y = y0 + k * bar_h, x1 = static_cast<int>(std::lround(px(v)));
      plot_rect(im, left + 1, y, x1, y + bar_h - 1, s.colour);
      // a lower bound: open at its end (a gap and three dots beyond it)
      if (!s.at_least.empty() && s.at_least[static_cast<size_t>(r)]) {
        plot_rect(im, x1 - 4, y, x1, y + bar_h - 1, {255, 255, 255, 255});
        for (int d = 0; d < 3; ++d) plot_disc(im, x1 + 4 + 6 * d, y + bar_h / 2.0, 1.5, s.colour);
      }
    }
  }
  draw_text(im, 8, 14, o.title, black, 2);
  draw_text(im, left + static_cast<int>(pw / 2) - 4 * static_cast<int>(o.x_label.size()), top + ph + 34, o.x_label, black, 2);
  int ly = 44;
  for (const BarSeries& s : series) {
    plot_rect(im, left, ly, left + 24, ly + 12, s.colour);
    draw_text(im, left + 32, ly - 2, s.label, black, 2);
    ly += 24;
  }
  return im;
}

}  // namespace gs
