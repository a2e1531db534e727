#include "saflip/sim/render/png_io.hpp"

#include <png.h>

#include <cstdio>
#include <memory>

namespace saflip::sim {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f != nullptr) {
      std::fclose(f);
    }
  }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

}  // namespace

bool write_png(const std::string& path, const Image& image, std::string& error) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3U) {
    error = path + ": the image to write is empty or its size does not match its pixels";
    return false;
  }
  File f(std::fopen(path.c_str(), "wb"));
  if (!f) {
    error = path + ": cannot create the file";
    return false;
  }
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  if (png_image_write_to_stdio(&png, f.get(), 0, image.rgb.data(), 0, nullptr) == 0) {
    error = path + ": libpng could not write it: " + png.message;
    png_image_free(&png);
    return false;
  }
  if (std::fflush(f.get()) != 0) {
    error = path + ": write failed";
    return false;
  }
  return true;
}

bool read_png(const std::string& path, Image& image, std::string& error) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&png, path.c_str()) == 0) {
    error = path + ": not a readable PNG: " + png.message;
    return false;
  }
  png.format = PNG_FORMAT_RGB;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgb.assign(PNG_IMAGE_SIZE(png), 0);
  if (png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr) == 0) {
    error = path + ": libpng could not read it: " + png.message;
    png_image_free(&png);
    return false;
  }
  return true;
}

}  // namespace saflip::sim
