// Plots as images (benchmark and report figures), drawn with image.h: scatter plots (points in
// data coordinates on linear or log10 axes, a y = x diagonal) and horizontal bar charts (a
// value per category and series), with tick labels, a title and axis labels.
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

struct BarSeries {
  std::string label;                       // the legend's text
  std::array<uint8_t, 4> colour{0, 0, 0, 255};
  std::vector<double> values;              // one per category (>= 0; non-finite: no bar)
  std::vector<bool> at_least;              // per category (or empty): the value is a lower
                                           // bound (a load held to its cap), drawn open-ended
};

struct BarPlotOptions {
  int width = 800;        // pixels, >= 300
  int row_height = 30;    // pixels per category, >= 12
  std::string title, x_label;
};

// a horizontal bar chart: one row per category (its name on the left), one bar per series in
// the row, the x axis linear from 0 to the largest value. Throws InputError for a width below
// 300 or a row height below 12 pixels, no category, a series whose values are not one per
// category, or a negative value
Image bar_plot(const std::vector<std::string>& categories, const std::vector<BarSeries>& series,
               const BarPlotOptions& options = {});

}  // namespace gs
