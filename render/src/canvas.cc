#include "pgff/render/canvas.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cairo_image.h"
#include "pgff/common/error.h"
#include "pgff/render/plot.h"

namespace pgff::render {

namespace fs = std::filesystem;

CanvasFormat FormatFromPath(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".pdf") return CanvasFormat::kPdf;
  if (ext == ".svg") return CanvasFormat::kSvg;
  return CanvasFormat::kPng;
}

struct Canvas::Impl {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  fs::path out;
  bool finished = false;

  void Source(Rgba8 c) { cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, c.a / 255.0); }
  void Font(double size, bool bold) {
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size);
  }
};

Canvas::Canvas(int width, int height, const fs::path& out)
    : width_(width), height_(height), format_(FormatFromPath(out)), impl_(new Impl) {
  impl_->out = out;
  switch (format_) {
    case CanvasFormat::kPng:
      impl_->surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
      break;
    case CanvasFormat::kPdf:
      impl_->surface = cairo_pdf_surface_create(out.c_str(), width, height);
      break;
    case CanvasFormat::kSvg:
      impl_->surface = cairo_svg_surface_create(out.c_str(), width, height);
      break;
  }
  if (cairo_surface_status(impl_->surface) != CAIRO_STATUS_SUCCESS) {
    const std::string why = cairo_status_to_string(cairo_surface_status(impl_->surface));
    cairo_surface_destroy(impl_->surface);
    throw RuntimeError(fmt::format("{}: cannot create the figure ({})", out.string(), why));
  }
  impl_->cr = cairo_create(impl_->surface);
  Fill({255, 255, 255, 255});
}

Canvas::~Canvas() {
  cairo_destroy(impl_->cr);
  cairo_surface_destroy(impl_->surface);
}

void Canvas::Fill(Rgba8 color) {
  impl_->Source(color);
  cairo_paint(impl_->cr);
}

void Canvas::Text(double x, double y, const std::string& text, const TextStyle& style) {
  cairo_t* cr = impl_->cr;
  impl_->Font(style.size, style.bold);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  double dx = 0;
  if (style.align == Align::kCenter) dx = -ext.x_advance / 2;
  if (style.align == Align::kRight) dx = -ext.x_advance;
  const double dy = style.middle ? 0.36 * style.size : 0.0;
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -style.angle_deg * std::numbers::pi / 180.0);
  cairo_move_to(cr, dx, dy);
  impl_->Source(style.color);
  cairo_show_text(cr, text.c_str());
  cairo_restore(cr);
}

double Canvas::TextWidth(const std::string& text, double size, bool bold) {
  impl_->Font(size, bold);
  cairo_text_extents_t ext;
  cairo_text_extents(impl_->cr, text.c_str(), &ext);
  return ext.x_advance;
}

double Canvas::Title(const std::string& title, const std::string& subtitle) {
  Text(width_ / 2.0, 30, title, {.size = 20, .bold = true, .align = Align::kCenter});
  if (subtitle.empty()) return 44;
  Text(width_ / 2.0, 52, subtitle, {.size = 13, .color = {90, 90, 90, 255}, .align = Align::kCenter});
  return 64;
}

void Canvas::PanelLabel(const Rect& panel, int index, const std::string& caption) {
  const std::string label = fmt::format("({})", static_cast<char>('a' + index));
  Text(panel.x + 4, panel.y - 8, label, {.size = 15, .bold = true});
  if (!caption.empty()) Text(panel.x + 34, panel.y - 8, caption, {.size = 14});
}

void Canvas::DrawImage(const Image& image, const Rect& where) {
  if (image.Empty()) return;
  cairo_surface_t* s = ToCairoSurface(image);
  cairo_t* cr = impl_->cr;
  cairo_save(cr);
  cairo_translate(cr, where.x, where.y);
  cairo_scale(cr, where.w / image.width, where.h / image.height);
  cairo_set_source_surface(cr, s, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_GOOD);
  cairo_paint(cr);
  cairo_restore(cr);
  cairo_surface_destroy(s);
}

void Canvas::Colorbar(const Rect& bar, Colormap colormap, ValueRange range, const std::string& label) {
  const int steps = std::max(2, static_cast<int>(bar.h));
  for (int i = 0; i < steps; ++i) {
    const double t = 1.0 - (i + 0.5) / steps;
    FillRect({bar.x, bar.y + bar.h * i / steps, bar.w, bar.h / steps + 0.6}, MapColor(colormap, t));
  }
  StrokeRect(bar, {60, 60, 60, 255}, 0.8);
  const std::vector<double> ticks = NiceTicks(range.min, range.max, 5);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : (range.max - range.min);
  double widest = 0;
  for (double v : ticks) {
    const double y = bar.Bottom() - (v - range.min) / (range.max - range.min) * bar.h;
    Polyline({{bar.Right(), y}, {bar.Right() + 4, y}}, {60, 60, 60, 255}, 0.8);
    const std::string s = FormatTick(v, step);
    Text(bar.Right() + 7, y, s, {.size = 11, .middle = true});
    widest = std::max(widest, TextWidth(s, 11));
  }
  Text(bar.Right() + 14 + widest + 8, bar.y + bar.h / 2, label,
       {.size = 12, .align = Align::kCenter, .middle = true, .angle_deg = 90});
}

void Canvas::Legend(double x, double y, const std::vector<LegendEntry>& entries, double size) {
  if (entries.empty()) return;
  double widest = 0;
  for (const LegendEntry& e : entries) widest = std::max(widest, TextWidth(e.label, size));
  const double row = size * 1.6, pad = 8, mark = 26;
  const Rect box{x, y, pad * 3 + mark + widest, pad * 2 + row * entries.size() - (row - size)};
  FillRect(box, {255, 255, 255, 225});
  StrokeRect(box, {150, 150, 150, 255}, 0.8);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double cy = y + pad + size / 2 + row * i;
    const double x0 = x + pad;
    switch (e.mark) {
      case LegendMark::kLine:
        Polyline({{x0, cy}, {x0 + mark, cy}}, e.color, 2.5);
        break;
      case LegendMark::kDashedLine:
        Polyline({{x0, cy}, {x0 + mark, cy}}, e.color, 2.0, true);
        break;
      case LegendMark::kDisc:
        Disc(x0 + mark / 2, cy, size * 0.38, e.color, {40, 40, 40, 255});
        break;
      case LegendMark::kBox:
        FillRect({x0 + 4, cy - size * 0.4, mark - 8, size * 0.8}, e.color);
        break;
    }
    Text(x0 + mark + pad, cy, e.label, {.size = size, .middle = true});
  }
}

void Canvas::ScaleBar(double x, double y, double metres_per_px, double max_px, Rgba8 color) {
  if (!(metres_per_px > 0)) return;
  const double max_m = max_px * metres_per_px;
  double length = std::pow(10.0, std::floor(std::log10(max_m)));
  for (double f : {5.0, 2.0, 1.0}) {
    if (f * length <= max_m) {
      length *= f;
      break;
    }
  }
  const double px = length / metres_per_px;
  FillRect({x - 6, y - 22, px + 12, 30}, {255, 255, 255, 200});
  FillRect({x, y - 3, px, 6}, color);
  FillRect({x + px / 2, y - 3, px / 2, 6}, {255, 255, 255, 255});
  StrokeRect({x, y - 3, px, 6}, color, 1.0);
  const std::string text =
      length >= 1000 ? fmt::format("{:g} km", length / 1000) : fmt::format("{:g} m", length);
  Text(x + px / 2, y - 8, text, {.size = 12, .align = Align::kCenter});
}

void Canvas::Polyline(const std::vector<Eigen::Vector2d>& points, Rgba8 color, double width, bool dashed) {
  if (points.size() < 2) return;
  cairo_t* cr = impl_->cr;
  cairo_save(cr);
  cairo_move_to(cr, points[0].x(), points[0].y());
  for (std::size_t i = 1; i < points.size(); ++i) cairo_line_to(cr, points[i].x(), points[i].y());
  impl_->Source(color);
  cairo_set_line_width(cr, width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  if (dashed) {
    const double dash[] = {6.0, 4.0};
    cairo_set_dash(cr, dash, 2, 0);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

void Canvas::FillRect(const Rect& r, Rgba8 color) {
  impl_->Source(color);
  cairo_rectangle(impl_->cr, r.x, r.y, r.w, r.h);
  cairo_fill(impl_->cr);
}

void Canvas::StrokeRect(const Rect& r, Rgba8 color, double width) {
  impl_->Source(color);
  cairo_set_line_width(impl_->cr, width);
  cairo_rectangle(impl_->cr, r.x, r.y, r.w, r.h);
  cairo_stroke(impl_->cr);
}

void Canvas::Disc(double x, double y, double radius, Rgba8 fill, Rgba8 outline) {
  cairo_t* cr = impl_->cr;
  cairo_new_sub_path(cr);
  cairo_arc(cr, x, y, radius, 0, 2 * std::numbers::pi);
  impl_->Source(fill);
  if (outline.a > 0) {
    cairo_fill_preserve(cr);
    impl_->Source(outline);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  } else {
    cairo_fill(cr);
  }
}

void Canvas::Clip(const Rect& r) {
  cairo_save(impl_->cr);
  cairo_rectangle(impl_->cr, r.x, r.y, r.w, r.h);
  cairo_clip(impl_->cr);
}

void Canvas::ResetClip() {
  cairo_restore(impl_->cr);
}

void Canvas::Finish() {
  if (impl_->finished) return;
  impl_->finished = true;
  cairo_status_t status = cairo_status(impl_->cr);
  if (status == CAIRO_STATUS_SUCCESS) {
    if (format_ == CanvasFormat::kPng) {
      status = cairo_surface_write_to_png(impl_->surface, impl_->out.c_str());
    } else {
      cairo_surface_finish(impl_->surface);
      status = cairo_surface_status(impl_->surface);
    }
  }
  if (status != CAIRO_STATUS_SUCCESS) {
    throw RuntimeError(
        fmt::format("{}: cannot write the figure ({})", impl_->out.string(), cairo_status_to_string(status)));
  }
}

}  // namespace pgff::render
