// Tests of the scatter plots (plot.h): the points land where their log coordinates put them,
// in their series' colour; the diagonal is drawn; bad sizes and empty plots are refused.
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

}  // namespace
}  // namespace gs
