#include "png_writer.h"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hfx/atomic_file.h"

namespace hfx::cli {

namespace {

struct PngError {
  char message[256] = "";
};

void on_error(png_structp png, png_const_charp msg) {
  auto* e = static_cast<PngError*>(png_get_error_ptr(png));
  std::snprintf(e->message, sizeof e->message, "%s", msg);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

// The libpng part, kept free of C++ objects with destructors: longjmp skips them.
bool encode(FILE* out, int width, int height, const uint8_t* rgb, PngError& err) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, on_error, on_warning);
  if (!png) {
    std::snprintf(err.message, sizeof err.message, "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(err.message, sizeof err.message, "out of memory");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, out);
  // Slices are large flat areas: the Up filter and a fast zlib level compress them
  // almost as well as the defaults at a fraction of the time (the defaults made writing a
  // 1024^2 slice slower than computing it).
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  png_set_compression_level(png, 3);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y)
    png_write_row(png, const_cast<png_bytep>(rgb + static_cast<size_t>(y) * width * 3));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

bool write_png_rgb(const std::string& path, int width, int height, const uint8_t* rgb, std::string& error) {
  if (width <= 0 || height <= 0) {
    error = "the image is empty";
    return false;
  }
  try {
    AtomicFile file(path);
    FILE* out = std::fopen(file.temp_path().c_str(), "wb");
    if (!out) {
      error = "cannot write '" + path + "': " + std::strerror(errno);
      return false;
    }
    PngError err;
    bool ok = encode(out, width, height, rgb, err);
    if (!ok) error = "cannot write '" + path + "': " + err.message;
    if (std::fclose(out) != 0 && ok) {
      ok = false;
      error = "cannot write '" + path + "': " + std::strerror(errno);
    }
    if (!ok) return false;  // the temporary file goes with `file`
    file.commit();
    return true;
  } catch (const FileError& e) {
    error = e.what();
    return false;
  }
}

}  // namespace hfx::cli
