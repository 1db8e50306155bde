// Tests of the plots (plot.h): a scatter plot's points land where their log coordinates put
// them, in their series' colour; a bar chart's bars end where their values put them, a lower
// bound is drawn open-ended, a missing value draws no bar; bad sizes, empty plots and values
// that do not match the categories are refused.
#include <graspsim/engine/plot.h>
#include <graspsim/planner/error.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace gs {
namespace {

// pixels of exactly this colour in the image
int count_colour(const Image& im, const std::array<uint8_t, 4>& c) {
  int n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) n += im.pixel(x, y) == c;
  return n;
}

TEST(Plot, PointsAreDrawnInTheirColourOnLogAxes) {
  PlotSeries red{"red", {220, 0, 0, 255}, {{1.0, 1.0}, {10.0, 100.0}}};
  PlotSeries blue{"blue", {0, 0, 220, 255}, {{0.1, 0.2}, {-1.0, 5.0}, {std::nan(""), 1.0}}};  // 2 skipped
  PlotOptions o;
  o.width = o.height = 400;
  const Image im = scatter_plot({red, blue}, o);
  ASSERT_EQ(im.width, 400);
  ASSERT_EQ(im.height, 400);
  // the range is whole decades 0.1 .. 100 (3 decades) on both axes; the plot box is
  // x 90 .. 370, y 60 .. 320 (margins of plot.cpp): (1, 1) lies a third of the way along both
  const int x = static_cast<int>(std::lround(90 + 280.0 / 3)), y = static_cast<int>(std::lround(60 + 260.0 - 260.0 / 3));
  EXPECT_EQ(im.pixel(x, y), red.colour);
  EXPECT_GT(count_colour(im, red.colour), 2 * 9);    // two discs and a legend disc
  EXPECT_GT(count_colour(im, blue.colour), 9);       // one disc and a legend disc (two skipped)
  EXPECT_LT(count_colour(im, blue.colour), count_colour(im, red.colour));
}

TEST(Plot, BadInputIsRefused) {
  PlotSeries s{"s", {0, 0, 0, 255}, {{1.0, 1.0}}};
  PlotOptions small;
  small.width = 100;
  EXPECT_THROW(scatter_plot({s}, small), InputError);
  PlotSeries none{"none", {0, 0, 0, 255}, {{-1.0, 2.0}, {0.0, 1.0}}};  // nothing positive on log axes
  EXPECT_THROW(scatter_plot({none}), InputError);
  EXPECT_THROW(scatter_plot({}), InputError);
}

// the rightmost column of colour c in row y, or -1
int last_of(const Image& im, int y, const std::array<uint8_t, 4>& c) {
  for (int x = im.width - 1; x >= 0; --x)
    if (im.pixel(x, y) == c) return x;
  return -1;
}

TEST(Plot, BarsEndWhereTheirValuesPutThem) {
  BarSeries a{"a", {220, 0, 0, 255}, {10.0, 5.0, std::nan("")}, {false, true, false}};
  BarSeries b{"b", {0, 0, 220, 255}, {2.5, 20.0, 1.0}, {}};
  BarPlotOptions o;
  o.width = 600;
  o.row_height = 30;
  const Image im = bar_plot({"one", "two", "three"}, {a, b}, o);
  // the axis runs 0 .. 20 (the largest value, a round step) from the left margin (the widest
  // label + 20) to width - 40; bars sit from y = top + row * 30 + 3, 12 px per series
  const int left = text_size("three", 2)[0] + 20, top = 50 + 24 * 2;
  const double pw = 600 - left - 40;
  auto end_of = [&](int row, int series, const BarSeries& s) {
    return last_of(im, top + row * 30 + 3 + series * 12 + 5, s.colour);
  };
  EXPECT_NEAR(end_of(0, 0, a), left + 10.0 / 20.0 * pw - 1, 1.5);
  EXPECT_NEAR(end_of(0, 1, b), left + 2.5 / 20.0 * pw - 1, 1.5);
  EXPECT_NEAR(end_of(1, 1, b), left + pw - 1, 1.5);
  // the lower bound: its bar stops short of the value and dots follow it
  const int lb = end_of(1, 0, a);
  EXPECT_GT(lb, left + 5.0 / 20.0 * pw);  // the dots lie beyond the value
  EXPECT_EQ(im.pixel(static_cast<int>(left + 5.0 / 20.0 * pw) - 2, top + 30 + 3 + 5), (std::array<uint8_t, 4>{255, 255, 255, 255}));
  // no bar for the missing value: series a's colour only in the legend on that row
  EXPECT_EQ(end_of(2, 0, a), -1);
}

TEST(Plot, BadBarsAreRefused) {
  BarSeries s{"s", {0, 0, 0, 255}, {1.0, 2.0}, {}};
  EXPECT_THROW(bar_plot({"x"}, {s}), InputError);          // two values for one category
  EXPECT_THROW(bar_plot({}, {}), InputError);               // no category
  BarSeries negative{"n", {0, 0, 0, 255}, {-1.0}, {}};
  EXPECT_THROW(bar_plot({"x"}, {negative}), InputError);
  BarPlotOptions narrow;
  narrow.width = 200;
  EXPECT_THROW(bar_plot({"x"}, {}, narrow), InputError);
}

}  // namespace
}  // namespace gs
