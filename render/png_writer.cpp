#include "render/png_writer.hpp"

#include <png.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>

#include "sim/error.hpp"

namespace tangle::render {

// libpng's "simplified" API reports errors through png_image::message instead of longjmp,
// which keeps setjmp out of C++ code.

void writePng(const std::string& path, const Image& img) {
  if (img.width <= 0 || img.height <= 0)
    throw InputError(path, "", "cannot write an empty image (" + std::to_string(img.width) +
                                   "x" + std::to_string(img.height) + ")");
  if (img.rgb.size() != static_cast<size_t>(img.width) * static_cast<size_t>(img.height) * 3)
    throw InputError(path, "", "image buffer size does not match its width and height");

  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(img.width);
  png.height = static_cast<png_uint_32>(img.height);
  png.format = PNG_FORMAT_RGB;
  // libpng's own "emphasise speed" mode (no row filters, zlib level 3): the same pixels, about
  // 4x less CPU than the default (all filters, level 6) for ~9 % larger files on our frames.
  png.flags = PNG_IMAGE_FLAG_FAST;
  const int ok = png_image_write_to_file(&png, path.c_str(), /*convert_to_8bit=*/0,
                                         img.rgb.data(), /*row_stride=*/img.width * 3,
                                         /*colormap=*/nullptr);
  const std::string message = png.message;
  png_image_free(&png);
  if (!ok) throw InputError(path, "", "cannot write PNG: " + message);
}

void requirePngWritable(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path file(path);
  const fs::path folder = file.has_parent_path() ? file.parent_path() : fs::path(".");
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw InputError(path, "", "cannot write PNG: it is a folder");
  if (!fs::is_directory(folder, ec)) throw InputError(path, "", "cannot write PNG: no folder '" + folder.string() + "'");
  if (::access(folder.c_str(), W_OK) != 0)
    throw InputError(path, "", "cannot write PNG: folder '" + folder.string() + "' is not writable");
}

Image readPng(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    const std::string message = png.message;
    png_image_free(&png);
    throw InputError(path, "", "cannot read PNG: " + message);
  }
  png.format = PNG_FORMAT_RGB;
  Image img;
  img.width = static_cast<int>(png.width);
  img.height = static_cast<int>(png.height);
  img.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, /*background=*/nullptr, img.rgb.data(),
                             /*row_stride=*/0, /*colormap=*/nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw InputError(path, "", "cannot read PNG: " + message);
  }
  png_image_free(&png);
  return img;
}

}  // namespace tangle::render
