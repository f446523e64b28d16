#include "render/image_io.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <vector>

namespace render {

namespace {

struct FileCloser {
  void operator()(FILE* f) const {
    if (f) std::fclose(f);
  }
};
using File = std::unique_ptr<FILE, FileCloser>;

// libpng reports errors through longjmp by default; an error callback that throws is the
// C++ way (libpng is built to allow it) and keeps the message.
[[noreturn]] void pngError(png_structp png, png_const_charp msg) {
  const auto* path = static_cast<const std::string*>(png_get_error_ptr(png));
  throw RenderError(*path + ": libpng: " + msg);
}
void pngWarning(png_structp, png_const_charp) {}

// libpng's own writer reports a short write as "Write Error"; this one names the system's reason
// (a full disk says "No space left on device").
void pngWrite(png_structp png, png_bytep data, png_size_t length) {
  auto* f = static_cast<FILE*>(png_get_io_ptr(png));
  if (std::fwrite(data, 1, length, f) != length) {
    const std::string reason = std::string("cannot write: ") + std::strerror(errno);
    png_error(png, reason.c_str());
  }
}
void pngFlush(png_structp png) { std::fflush(static_cast<FILE*>(png_get_io_ptr(png))); }

}  // namespace

void writePng(const std::string& path, const Image& image, bool with_alpha) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != size_t(image.width) * image.height * 4)
    throw RenderError(path + ": image is empty or its size does not match its pixels");
  const std::filesystem::path target(path);
  const std::string tmp =
      (target.parent_path() / ("." + target.filename().string() + ".tmp")).string();
  {
    File f(std::fopen(tmp.c_str(), "wb"));
    if (!f) throw RenderError(path + ": cannot write (" + std::strerror(errno) + ")");
    png_structp png = png_create_write_struct(
        PNG_LIBPNG_VER_STRING, const_cast<std::string*>(&path), pngError, pngWarning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!info) {
      png_destroy_write_struct(&png, nullptr);
      throw RenderError(path + ": libpng could not allocate its structures");
    }
    try {
      png_set_write_fn(png, f.get(), pngWrite, pngFlush);
      // Fast filters and compression: frames are written at video rates.
      png_set_compression_level(png, 3);
      png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8,
                   with_alpha ? PNG_COLOR_TYPE_RGBA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                   PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
      png_write_info(png, info);
      std::vector<png_byte> row(size_t(image.width) * 4);
      for (int y = image.height - 1; y >= 0; --y) {  // GL's bottom row last
        const uint8_t* src = image.rgba.data() + size_t(y) * image.width * 4;
        if (with_alpha) {
          std::memcpy(row.data(), src, row.size());
        } else {
          for (int x = 0; x < image.width; ++x)
            std::memcpy(row.data() + size_t(x) * 3, src + size_t(x) * 4, 3);
        }
        png_write_row(png, row.data());
      }
      png_write_end(png, nullptr);
    } catch (...) {
      png_destroy_write_struct(&png, &info);
      f.reset();
      std::remove(tmp.c_str());
      throw;
    }
    png_destroy_write_struct(&png, &info);
    if (std::fflush(f.get()) != 0 || std::ferror(f.get())) {
      const int e = errno;
      f.reset();
      std::remove(tmp.c_str());
      throw RenderError(path + ": write failed (" + std::strerror(e) + ")");
    }
    FILE* raw = f.release();
    if (std::fclose(raw) != 0) {
      const int e = errno;
      std::remove(tmp.c_str());
      throw RenderError(path + ": write failed (" + std::strerror(e) + ")");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw RenderError(path + ": cannot rename the finished file into place (" + ec.message() + ")");
  }
}

Image readPng(const std::string& path) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw RenderError(path + ": cannot read (" + std::strerror(errno) + ")");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, const_cast<std::string*>(&path),
                                           pngError, pngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw RenderError(path + ": libpng could not allocate its structures");
  }
  Image img;
  try {
    png_init_io(png, f.get());
    png_read_info(png, info);
    const png_byte type = png_get_color_type(png, info);
    if (png_get_bit_depth(png, info) != 8 ||
        (type != PNG_COLOR_TYPE_RGB && type != PNG_COLOR_TYPE_RGBA))
      throw RenderError(path + ": not an 8-bit RGB or RGBA PNG");
    if (type == PNG_COLOR_TYPE_RGB) png_set_filler(png, 0xff, PNG_FILLER_AFTER);
    png_read_update_info(png, info);
    img.width = int(png_get_image_width(png, info));
    img.height = int(png_get_image_height(png, info));
    img.rgba.resize(size_t(img.width) * img.height * 4);
    for (int y = img.height - 1; y >= 0; --y)  // file's top row becomes the last (GL) row
      png_read_row(png, img.rgba.data() + size_t(y) * img.width * 4, nullptr);
    png_read_end(png, nullptr);
  } catch (...) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw;
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return img;
}

}  // namespace render
