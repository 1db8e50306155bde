// 8-bit RGBA images: the renderer's output, PNG files, contact sheets.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gs {

/// An 8-bit RGBA image, rows stored top to bottom (row 0 is the top row), 4 bytes per pixel
/// (r, g, b, a; straight, not premultiplied alpha; sRGB-encoded as written to PNG).
/// Invariant for a valid image: width > 0, height > 0, rgba.size() == 4 * width * height.
/// A default-constructed Image is empty (0 x 0) and is not valid input to the functions below.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;

  /// True when width and height are positive and rgba has exactly 4 * width * height bytes.
  bool valid() const {
    return width > 0 && height > 0 &&
           rgba.size() == static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4;
  }

  /// Byte offset of pixel (x, y) in rgba; x in [0, width), y in [0, height) (y = 0 is the top).
  std::size_t offset(int x, int y) const {
    return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
            static_cast<std::size_t>(x)) * 4;
  }

  /// The pixel at column x, row y (row 0 = top). Precondition: valid() and (x, y) inside.
  std::array<uint8_t, 4> pixel(int x, int y) const {
    const std::size_t o = offset(x, y);
    return {rgba[o], rgba[o + 1], rgba[o + 2], rgba[o + 3]};
  }

  /// Overwrites the pixel at column x, row y. Precondition: valid() and (x, y) inside.
  void set_pixel(int x, int y, const std::array<uint8_t, 4>& value) {
    const std::size_t o = offset(x, y);
    for (int c = 0; c < 4; ++c) rgba[o + static_cast<std::size_t>(c)] = value[static_cast<std::size_t>(c)];
  }
};

/// An image of width x height pixels, every pixel set to fill (r, g, b, a).
/// @throws InputError if width or height is not positive.
Image make_image(int width, int height, const std::array<uint8_t, 4>& fill = {255, 255, 255, 255});

/// Writes image as an 8-bit RGBA PNG at path. Atomic: the data goes to path + ".tmp", which is
/// renamed onto path only after it was written and closed successfully, so readers never see a
/// partial file. Missing parent directories are created.
/// @throws InputError naming path if the image is not valid(), a parent directory cannot be
///         created, or the file cannot be written or renamed; no file is left behind then
///         (neither path nor path + ".tmp").
void write_png(const Image& image, const std::string& path);

/// Reads a PNG file (any bit depth / colour type) and converts it to 8-bit RGBA.
/// @throws InputError naming path if the file is missing or not a readable PNG.
Image read_png(const std::string& path);

/// Box-filters image down by an integer factor per axis (factor x factor pixels become one, all
/// four channels averaged with rounding). Used for supersampling antialiasing.
/// @throws InputError if factor < 1, the image is not valid(), or its width or height is not a
///         multiple of factor.
Image downsample(const Image& image, int factor);

/// Draws text into image with the stb_easy_font bitmap font (ASCII, '\n' starts a new line),
/// top-left corner of the text at pixel (x, y), each font unit drawn as scale x scale pixels,
/// in colour rgba (alpha-blended onto the image). Pixels outside the image are clipped.
/// @throws InputError if scale < 1 or the image is not valid().
void draw_text(Image& image, int x, int y, const std::string& text,
               const std::array<uint8_t, 4>& rgba = {0, 0, 0, 255}, int scale = 1);

/// Size in pixels of text drawn by draw_text at scale: {width, height}. {0, 0} for empty text.
std::array<int, 2> text_size(const std::string& text, int scale = 1);

/// Lays tiles out in a grid of the given number of columns (row-major, tiles[0] top left) on a
/// white background, with labels[i] written in black, centred under tiles[i] (labels too wide
/// for their cell are shortened and end with "..."). Every cell has the size of the largest
/// tile plus a label strip; smaller tiles are centred in their cell.
/// Layout (pixels): padding kSheetPadding around and between cells, label strip height
/// kSheetLabelHeight below each tile.
/// @param labels  one per tile, or empty for no labels (no label strip then).
/// @param columns number of columns, >= 1 (fewer are used if there are fewer tiles).
/// @throws InputError if tiles is empty, any tile is not valid(), labels is neither empty nor
///         of tiles.size(), or columns < 1.
Image contact_sheet(const std::vector<Image>& tiles, const std::vector<std::string>& labels,
                    int columns);

/// Contact sheet layout constants (pixels).
inline constexpr int kSheetPadding = 8;
inline constexpr int kSheetLabelHeight = 28;

}  // namespace gs
