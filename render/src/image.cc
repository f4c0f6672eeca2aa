#include "pgff/render/image.h"

#include <cairo.h>
#include <fmt/format.h>

#include <cstdlib>

#include "cairo_image.h"
#include "pgff/common/error.h"

namespace pgff::render {

Image Downsample(const Image& image, int factor) {
  PGFF_CHECK(factor >= 1 && image.width % factor == 0 && image.height % factor == 0,
             "image {}x{} is not a multiple of {}", image.width, image.height, factor);
  if (factor == 1) return image;
  Image out(image.width / factor, image.height / factor);
  const int n = factor * factor;
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      int r = 0, g = 0, b = 0, a = 0;
      for (int dy = 0; dy < factor; ++dy) {
        const Rgba8* row = &image.At(x * factor, y * factor + dy);
        for (int dx = 0; dx < factor; ++dx) {
          r += row[dx].r;
          g += row[dx].g;
          b += row[dx].b;
          a += row[dx].a;
        }
      }
      auto avg = [n](int sum) { return static_cast<std::uint8_t>((sum + n / 2) / n); };
      out.At(x, y) = {avg(r), avg(g), avg(b), avg(a)};
    }
  }
  return out;
}

std::size_t CountPixelsUnlike(const Image& image, Rgba8 background, int tolerance) {
  std::size_t count = 0;
  for (const Rgba8& p : image.pixels) {
    if (std::abs(p.r - background.r) > tolerance || std::abs(p.g - background.g) > tolerance ||
        std::abs(p.b - background.b) > tolerance || std::abs(p.a - background.a) > tolerance) {
      ++count;
    }
  }
  return count;
}

cairo_surface_t* ToCairoSurface(const Image& image) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, image.width, image.height);
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < image.height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < image.width; ++x) {
      const Rgba8& p = image.At(x, y);
      auto pm = [&p](std::uint8_t c) { return static_cast<std::uint32_t>((c * p.a + 127) / 255); };
      row[x] = (static_cast<std::uint32_t>(p.a) << 24) | (pm(p.r) << 16) | (pm(p.g) << 8) | pm(p.b);
    }
  }
  cairo_surface_mark_dirty(surface);
  return surface;
}

void WritePng(const std::filesystem::path& path, const Image& image) {
  cairo_surface_t* surface = ToCairoSurface(image);
  const cairo_status_t status = cairo_surface_write_to_png(surface, path.c_str());
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    throw RuntimeError(
        fmt::format("{}: cannot write PNG ({})", path.string(), cairo_status_to_string(status)));
  }
}

Image ReadPng(const std::filesystem::path& path) {
  cairo_surface_t* surface = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
    const std::string why = cairo_status_to_string(cairo_surface_status(surface));
    cairo_surface_destroy(surface);
    throw InputError(fmt::format("{}: cannot read PNG ({})", path.string(), why));
  }
  cairo_surface_t* argb = surface;
  if (cairo_image_surface_get_format(surface) != CAIRO_FORMAT_ARGB32) {
    argb = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, cairo_image_surface_get_width(surface),
                                      cairo_image_surface_get_height(surface));
    cairo_t* cr = cairo_create(argb);
    cairo_set_source_surface(cr, surface, 0, 0);
    cairo_paint(cr);
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
  }
  cairo_surface_flush(argb);
  Image image(cairo_image_surface_get_width(argb), cairo_image_surface_get_height(argb));
  const unsigned char* data = cairo_image_surface_get_data(argb);
  const int stride = cairo_image_surface_get_stride(argb);
  for (int y = 0; y < image.height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < image.width; ++x) {
      const std::uint32_t v = row[x];
      const std::uint32_t a = v >> 24;
      auto un = [a](std::uint32_t c) {
        return static_cast<std::uint8_t>(a == 0 ? 0 : (c * 255 + a / 2) / a);
      };
      image.At(x, y) = {un((v >> 16) & 0xff), un((v >> 8) & 0xff), un(v & 0xff),
                        static_cast<std::uint8_t>(a)};
    }
  }
  cairo_surface_destroy(argb);
  return image;
}

}  // namespace pgff::render
