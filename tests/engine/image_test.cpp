// Tests for PNG I/O, downsampling, text and contact sheets.
#include <graspsim/engine/image.h>
#include <graspsim/planner/error.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace gs {
namespace {

namespace fs = std::filesystem;

// a fresh scratch directory under $GRASPSIM_TEST_OUT (or the gtest temp dir)
fs::path scratch_dir(const std::string& name) {
  const char* env = std::getenv("GRASPSIM_TEST_OUT");
  const fs::path base = env != nullptr ? fs::path(env) : fs::path(testing::TempDir());
  const fs::path dir = base / "image_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

Image random_image(int w, int h, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  Image image = make_image(w, h);
  for (uint8_t& b : image.rgba) b = static_cast<uint8_t>(byte(rng));
  return image;
}

bool is_dark(const std::array<uint8_t, 4>& p) { return p[0] < 128 && p[1] < 128 && p[2] < 128; }

TEST(ImageTest, MakeImageFillsAndValidates) {
  const Image image = make_image(3, 2, {10, 20, 30, 40});
  EXPECT_TRUE(image.valid());
  EXPECT_EQ(image.rgba.size(), 24u);
  EXPECT_EQ(image.pixel(2, 1), (std::array<uint8_t, 4>{10, 20, 30, 40}));
  EXPECT_THROW(make_image(0, 5), InputError);
  EXPECT_FALSE(Image{}.valid());
}

TEST(ImageTest, PngRoundTripIsExact) {
  const fs::path dir = scratch_dir("roundtrip");
  const Image image = random_image(37, 23, 7);  // odd sizes, random alpha
  const std::string path = (dir / "random.png").string();
  write_png(image, path);
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const Image back = read_png(path);
  EXPECT_EQ(back.width, image.width);
  EXPECT_EQ(back.height, image.height);
  EXPECT_EQ(back.rgba, image.rgba);

  // overwriting an existing file replaces it
  const Image other = random_image(5, 4, 8);
  write_png(other, path);
  EXPECT_EQ(read_png(path).rgba, other.rgba);
}

TEST(ImageTest, WritePngCreatesMissingParentDirectories) {
  const fs::path dir = scratch_dir("parents");
  const std::string path = (dir / "a" / "b" / "c.png").string();
  write_png(make_image(4, 4, {1, 2, 3, 255}), path);
  EXPECT_EQ(read_png(path).pixel(3, 3), (std::array<uint8_t, 4>{1, 2, 3, 255}));
}

TEST(ImageTest, WritePngToUnwritablePathThrowsNamingPathAndLeavesNoFile) {
  const fs::path dir = scratch_dir("unwritable");
  // a regular file where a directory is needed: no user (not even root) can write below it
  const fs::path blocker = dir / "not_a_dir";
  std::ofstream(blocker) << "x";
  const std::string path = (blocker / "sub" / "out.png").string();
  try {
    write_png(make_image(4, 4), path);
    FAIL() << "write_png did not throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));

  // the target itself is an existing directory: the rename fails, the tmp file is removed
  const fs::path target_dir = dir / "is_a_dir.png";
  fs::create_directories(target_dir / "inside");
  EXPECT_THROW(write_png(make_image(2, 2), target_dir.string()), InputError);
  EXPECT_FALSE(fs::exists(target_dir.string() + ".tmp"));
}

TEST(ImageTest, WritePngRejectsInvalidImage) {
  const fs::path dir = scratch_dir("invalid");
  Image bad;
  bad.width = 3;
  bad.height = 3;
  bad.rgba.resize(10);
  EXPECT_THROW(write_png(bad, (dir / "bad.png").string()), InputError);
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
}

TEST(ImageTest, ReadPngErrorsNameThePath) {
  const fs::path dir = scratch_dir("read_errors");
  const std::string missing = (dir / "missing.png").string();
  try {
    read_png(missing);
    FAIL() << "read_png did not throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string text = (dir / "text.png").string();
  std::ofstream(text) << "this is not a png file";
  EXPECT_THROW(read_png(text), InputError);
}

TEST(ImageTest, DownsampleAveragesBlocks) {
  Image image = make_image(4, 2, {0, 0, 0, 255});
  // left 2x2 block: values 0, 10, 20, 30 in red -> mean 15
  image.set_pixel(0, 0, {0, 0, 0, 255});
  image.set_pixel(1, 0, {10, 0, 0, 255});
  image.set_pixel(0, 1, {20, 0, 0, 255});
  image.set_pixel(1, 1, {30, 0, 0, 255});
  // right block all 200 green
  for (int y = 0; y < 2; ++y)
    for (int x = 2; x < 4; ++x) image.set_pixel(x, y, {0, 200, 0, 100});
  const Image small = downsample(image, 2);
  ASSERT_EQ(small.width, 2);
  ASSERT_EQ(small.height, 1);
  EXPECT_EQ(small.pixel(0, 0), (std::array<uint8_t, 4>{15, 0, 0, 255}));
  EXPECT_EQ(small.pixel(1, 0), (std::array<uint8_t, 4>{0, 200, 0, 100}));
  EXPECT_THROW(downsample(make_image(3, 2), 2), InputError);
  EXPECT_THROW(downsample(image, 0), InputError);
}

TEST(ImageTest, DrawTextStaysInsideItsBox) {
  Image image = make_image(100, 40);
  const std::array<int, 2> size = text_size("Hello", 2);
  EXPECT_GT(size[0], 0);
  EXPECT_GT(size[1], 0);
  draw_text(image, 10, 5, "Hello", {0, 0, 0, 255}, 2);
  int inside = 0, outside = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (!is_dark(image.pixel(x, y))) continue;
      const bool in = x >= 10 && x < 10 + size[0] && y >= 5 && y < 5 + size[1];
      (in ? inside : outside) += 1;
    }
  }
  EXPECT_GT(inside, 20);
  EXPECT_EQ(outside, 0);
  // clipping at the border and non-ASCII input do not crash
  draw_text(image, 95, 35, "clipped \xC3\xA9\t", {0, 0, 0, 255}, 3);
  EXPECT_THROW(draw_text(image, 0, 0, "x", {0, 0, 0, 255}, 0), InputError);
}

TEST(ImageTest, ContactSheetLayoutAndLabels) {
  std::vector<Image> tiles;
  for (int i = 0; i < 5; ++i) {
    tiles.push_back(make_image(40, 30, {static_cast<uint8_t>(40 * i), 100, 200, 255}));
  }
  const std::vector<std::string> labels = {"a1", "b2", "", "d4", "e5"};
  const Image sheet = contact_sheet(tiles, labels, 3);
  // 3 columns, 2 rows of cells (40 x (30 + label strip)), padding around and between
  EXPECT_EQ(sheet.width, kSheetPadding + 3 * (40 + kSheetPadding));
  EXPECT_EQ(sheet.height, kSheetPadding + 2 * (30 + kSheetLabelHeight + kSheetPadding));

  for (int i = 0; i < 5; ++i) {
    const int cell_x = kSheetPadding + (i % 3) * (40 + kSheetPadding);
    const int cell_y = kSheetPadding + (i / 3) * (30 + kSheetLabelHeight + kSheetPadding);
    // the tile is copied into its cell
    EXPECT_EQ(sheet.pixel(cell_x + 20, cell_y + 15), tiles[static_cast<std::size_t>(i)].pixel(0, 0))
        << "tile " << i;
    // the label strip has dark pixels exactly when the label is not empty
    int dark = 0;
    for (int y = cell_y + 30; y < cell_y + 30 + kSheetLabelHeight; ++y) {
      for (int x = cell_x; x < cell_x + 40; ++x) dark += is_dark(sheet.pixel(x, y)) ? 1 : 0;
    }
    if (labels[static_cast<std::size_t>(i)].empty()) {
      EXPECT_EQ(dark, 0) << "tile " << i;
    } else {
      EXPECT_GT(dark, 10) << "tile " << i;
    }
  }
  // no labels: no strip
  const Image bare = contact_sheet(tiles, {}, 5);
  EXPECT_EQ(bare.width, kSheetPadding + 5 * (40 + kSheetPadding));
  EXPECT_EQ(bare.height, kSheetPadding + 30 + kSheetPadding);
}

TEST(ImageTest, ContactSheetShortensLongLabelsToTheirCell) {
  const std::vector<Image> tiles(2, make_image(30, 20, {255, 255, 255, 255}));
  const Image sheet = contact_sheet(tiles, {"a very long label that cannot fit", "ok"}, 2);
  // nothing dark in the gap between the two cells or in the left padding
  for (int y = 0; y < sheet.height; ++y) {
    for (int x = 0; x < kSheetPadding; ++x) EXPECT_FALSE(is_dark(sheet.pixel(x, y)));
    for (int x = kSheetPadding + 30; x < 2 * kSheetPadding + 30; ++x) {
      EXPECT_FALSE(is_dark(sheet.pixel(x, y))) << x << "," << y;
    }
  }
}

TEST(ImageTest, ContactSheetRejectsBadInput) {
  const std::vector<Image> tiles(2, make_image(8, 8));
  EXPECT_THROW(contact_sheet({}, {}, 2), InputError);
  EXPECT_THROW(contact_sheet(tiles, {"only one"}, 2), InputError);
  EXPECT_THROW(contact_sheet(tiles, {"a", "b"}, 0), InputError);
  EXPECT_THROW(contact_sheet({make_image(8, 8), Image{}}, {}, 2), InputError);
}

}  // namespace
}  // namespace gs
