// Scatter plots (plot.h): the axes' range from the points (decades on log axes), a frame with
// ticks, the points as 5 px discs, the diagonal, the legend.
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

}  // namespace gs
