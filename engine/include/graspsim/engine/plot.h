// Scatter plots as images (for benchmark figures): points in data coordinates on linear or
// log10 axes, a y = x diagonal, tick labels, a title and axis labels, drawn with image.h.
#pragma once

#include <graspsim/engine/image.h>

#include <array>
#include <string>
#include <vector>

namespace gs {

struct PlotSeries {
  std::string label;                       // the legend's text
  std::array<uint8_t, 4> colour{0, 0, 0, 255};
  std::vector<std::array<double, 2>> xy;   // points (x, y); non-finite ones are skipped
};

struct PlotOptions {
  int width = 800, height = 800;  // pixels, >= 200 each
  bool log_axes = true;           // log10 on both axes: every point must be > 0 (others skipped)
  bool diagonal = true;           // the line y = x
  std::string title, x_label, y_label;
};

// the plot of `series` (at least one finite point in all). Throws InputError for a size below
// 200 pixels or no point to plot
Image scatter_plot(const std::vector<PlotSeries>& series, const PlotOptions& options = {});

}  // namespace gs
