// Image (straight RGBA8) as a cairo ARGB32 surface (premultiplied), shared by WritePng and
// Canvas::DrawImage. The caller destroys the surface.
#pragma once

#include <cairo.h>

#include "pgff/render/image.h"

namespace pgff::render {

cairo_surface_t* ToCairoSurface(const Image& image);

}  // namespace pgff::render
