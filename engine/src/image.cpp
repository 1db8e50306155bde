// PNG I/O through libpng's simplified API, box downsampling, bitmap text, contact sheets.
#include <graspsim/engine/image.h>
#include <graspsim/planner/error.h>

#include <png.h>
#include <stb/stb_easy_font.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace gs {
namespace {

std::string quoted(const std::string& s) { return "'" + s + "'"; }

void require_valid(const Image& image, const char* what) {
  if (!image.valid()) {
    throw InputError(std::string(what) + ": image is not valid (width " +
                     std::to_string(image.width) + ", height " + std::to_string(image.height) +
                     ", " + std::to_string(image.rgba.size()) + " bytes; expected 4 * w * h > 0)");
  }
}

// stb_easy_font indexes a table with (c - 32) for c in [32, 127): map anything else to '?'
std::string printable(const std::string& text) {
  std::string out = text;
  for (char& c : out) {
    const auto u = static_cast<unsigned char>(c);
    if (c != '\n' && (u < 32 || u > 126)) c = '?';
  }
  return out;
}

// removes a file if it exists, ignoring errors (used on failure paths only)
void remove_quietly(const std::string& path) {
  std::error_code ec;
  std::filesystem::remove(path, ec);
}

}  // namespace

Image make_image(int width, int height, const std::array<uint8_t, 4>& fill) {
  if (width <= 0 || height <= 0) {
    throw InputError("make_image: size must be positive, got " + std::to_string(width) + " x " +
                     std::to_string(height));
  }
  Image image;
  image.width = width;
  image.height = height;
  image.rgba.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    std::copy(fill.begin(), fill.end(), image.rgba.begin() + static_cast<std::ptrdiff_t>(i));
  }
  return image;
}

void write_png(const Image& image, const std::string& path) {
  if (!image.valid()) {
    throw InputError("write_png " + quoted(path) + ": image is not valid (width " +
                     std::to_string(image.width) + ", height " + std::to_string(image.height) +
                     ", " + std::to_string(image.rgba.size()) + " bytes)");
  }
  if (path.empty()) throw InputError("write_png: empty path ''");

  // create missing parent directories
  const std::filesystem::path target(path);
  const std::filesystem::path parent = target.parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec) {
      throw InputError("write_png " + quoted(path) + ": cannot create directory " +
                       quoted(parent.string()) + ": " + ec.message());
    }
  }

  // write the tmp file, close it, then rename it onto the target
  const std::string tmp = path + ".tmp";
  std::FILE* file = std::fopen(tmp.c_str(), "wb");
  if (file == nullptr) {
    const std::string reason = std::strerror(errno);
    throw InputError("write_png " + quoted(path) + ": cannot open " + quoted(tmp) +
                     " for writing: " + reason);
  }
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  // libpng's fast write (its zlib's fast level and simple filters): the compression took half
  // of a plan's picture time (perf, the YCB mug: zlib + libpng 12% of the whole run)
  png.flags = PNG_IMAGE_FLAG_FAST;
  const int ok = png_image_write_to_stdio(&png, file, 0, image.rgba.data(),
                                          static_cast<png_int_32>(image.width) * 4, nullptr);
  const std::string png_message = png.message;
  png_image_free(&png);
  const bool flushed = std::fflush(file) == 0;
  const bool closed = std::fclose(file) == 0;
  if (!ok || !flushed || !closed) {
    remove_quietly(tmp);
    throw InputError("write_png " + quoted(path) + ": writing " + quoted(tmp) + " failed: " +
                     (ok ? std::string("flush/close error") : png_message));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    remove_quietly(tmp);
    throw InputError("write_png " + quoted(path) + ": cannot rename " + quoted(tmp) +
                     " onto it: " + ec.message());
  }
}

Image read_png(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    const std::string message = png.message;
    png_image_free(&png);
    throw InputError("read_png " + quoted(path) + ": " + message);
  }
  png.format = PNG_FORMAT_RGBA;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgba.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgba.data(),
                             static_cast<png_int_32>(image.width) * 4, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw InputError("read_png " + quoted(path) + ": " + message);
  }
  png_image_free(&png);
  return image;
}

Image downsample(const Image& image, int factor) {
  require_valid(image, "downsample");
  if (factor < 1) throw InputError("downsample: factor must be >= 1, got " + std::to_string(factor));
  if (image.width % factor != 0 || image.height % factor != 0) {
    throw InputError("downsample: size " + std::to_string(image.width) + " x " +
                     std::to_string(image.height) + " is not a multiple of factor " +
                     std::to_string(factor));
  }
  if (factor == 1) return image;
  Image out;
  out.width = image.width / factor;
  out.height = image.height / factor;
  out.rgba.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 4);
  const unsigned n = static_cast<unsigned>(factor * factor);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      unsigned sum[4] = {0, 0, 0, 0};
      for (int dy = 0; dy < factor; ++dy) {
        const std::size_t row = image.offset(x * factor, y * factor + dy);
        for (int dx = 0; dx < factor; ++dx) {
          for (int c = 0; c < 4; ++c) {
            sum[c] += image.rgba[row + static_cast<std::size_t>(dx * 4 + c)];
          }
        }
      }
      const std::size_t o = out.offset(x, y);
      for (int c = 0; c < 4; ++c) {
        out.rgba[o + static_cast<std::size_t>(c)] = static_cast<uint8_t>((sum[c] + n / 2) / n);
      }
    }
  }
  return out;
}

std::array<int, 2> text_size(const std::string& text, int scale) {
  if (text.empty()) return {0, 0};
  std::string s = printable(text);
  return {stb_easy_font_width(s.data()) * scale, stb_easy_font_height(s.data()) * scale};
}

void draw_text(Image& image, int x, int y, const std::string& text,
               const std::array<uint8_t, 4>& rgba, int scale) {
  require_valid(image, "draw_text");
  if (scale < 1) throw InputError("draw_text: scale must be >= 1, got " + std::to_string(scale));
  if (text.empty()) return;
  std::string s = printable(text);

  // stb_easy_font emits axis-aligned quads (4 vertices of 16 bytes) in font units
  std::vector<char> buffer(s.size() * 300 + 64);
  const int quads = stb_easy_font_print(0.0f, 0.0f, s.data(), nullptr, buffer.data(),
                                        static_cast<int>(buffer.size()));
  const float alpha = static_cast<float>(rgba[3]) / 255.0f;
  for (int q = 0; q < quads; ++q) {
    float xs[4], ys[4];
    for (int v = 0; v < 4; ++v) {
      std::memcpy(&xs[v], buffer.data() + (q * 4 + v) * 16, sizeof(float));
      std::memcpy(&ys[v], buffer.data() + (q * 4 + v) * 16 + 4, sizeof(float));
    }
    // quad corners are integral font units: fill [x0, x1) x [y0, y1) scaled
    const int x0 = x + static_cast<int>(*std::min_element(xs, xs + 4)) * scale;
    const int x1 = x + static_cast<int>(*std::max_element(xs, xs + 4)) * scale;
    const int y0 = y + static_cast<int>(*std::min_element(ys, ys + 4)) * scale;
    const int y1 = y + static_cast<int>(*std::max_element(ys, ys + 4)) * scale;
    for (int py = std::max(y0, 0); py < std::min(y1, image.height); ++py) {
      for (int px = std::max(x0, 0); px < std::min(x1, image.width); ++px) {
        const std::size_t o = image.offset(px, py);
        for (int c = 0; c < 3; ++c) {
          const float dst = image.rgba[o + static_cast<std::size_t>(c)];
          const float src = rgba[static_cast<std::size_t>(c)];
          image.rgba[o + static_cast<std::size_t>(c)] =
              static_cast<uint8_t>(src * alpha + dst * (1.0f - alpha) + 0.5f);
        }
        const float dst_a = image.rgba[o + 3];
        image.rgba[o + 3] = static_cast<uint8_t>(rgba[3] + dst_a * (1.0f - alpha) + 0.5f);
      }
    }
  }
}

Image contact_sheet(const std::vector<Image>& tiles, const std::vector<std::string>& labels,
                    int columns) {
  if (tiles.empty()) throw InputError("contact_sheet: tiles is empty");
  if (!labels.empty() && labels.size() != tiles.size()) {
    throw InputError("contact_sheet: labels has " + std::to_string(labels.size()) +
                     " entries but tiles has " + std::to_string(tiles.size()) +
                     " (give one label per tile, or none)");
  }
  if (columns < 1) {
    throw InputError("contact_sheet: columns must be >= 1, got " + std::to_string(columns));
  }
  int cell_w = 0, cell_h = 0;
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    if (!tiles[i].valid()) {
      throw InputError("contact_sheet: tile " + std::to_string(i) + " is not a valid image (" +
                       std::to_string(tiles[i].width) + " x " + std::to_string(tiles[i].height) +
                       ")");
    }
    cell_w = std::max(cell_w, tiles[i].width);
    cell_h = std::max(cell_h, tiles[i].height);
  }
  const int n = static_cast<int>(tiles.size());
  const int cols = std::min(columns, n);
  const int rows = (n + cols - 1) / cols;
  const int strip = labels.empty() ? 0 : kSheetLabelHeight;
  const int pitch_x = cell_w + kSheetPadding;
  const int pitch_y = cell_h + strip + kSheetPadding;
  Image sheet = make_image(kSheetPadding + cols * pitch_x, kSheetPadding + rows * pitch_y,
                           {255, 255, 255, 255});

  for (int i = 0; i < n; ++i) {
    const Image& tile = tiles[static_cast<std::size_t>(i)];
    const int cell_x = kSheetPadding + (i % cols) * pitch_x;
    const int cell_y = kSheetPadding + (i / cols) * pitch_y;
    const int ox = cell_x + (cell_w - tile.width) / 2;
    const int oy = cell_y + (cell_h - tile.height) / 2;
    for (int y = 0; y < tile.height; ++y) {
      std::copy_n(tile.rgba.begin() + static_cast<std::ptrdiff_t>(tile.offset(0, y)),
                  tile.width * 4,
                  sheet.rgba.begin() + static_cast<std::ptrdiff_t>(sheet.offset(ox, oy + y)));
    }
    if (labels.empty()) continue;

    // label: scale 2 if it fits the cell, else scale 1, else shortened with "..."
    std::string label = labels[static_cast<std::size_t>(i)];
    int scale = 2;
    if (text_size(label, 2)[0] > cell_w) scale = 1;
    if (text_size(label, 1)[0] > cell_w) {
      while (!label.empty() && text_size(label + "...", 1)[0] > cell_w) label.pop_back();
      label += "...";
    }
    const std::array<int, 2> size = text_size(label, scale);
    // stb_easy_font glyphs occupy roughly the top 8 of a 12-unit line: centre those
    const int glyph_h = 8 * scale;
    const int tx = cell_x + (cell_w - size[0]) / 2;
    const int ty = cell_y + cell_h + (strip - glyph_h) / 2;
    draw_text(sheet, tx, ty, label, {0, 0, 0, 255}, scale);
  }
  return sheet;
}

}  // namespace gs
