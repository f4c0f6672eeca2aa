// 2D figure composition with cairo and DejaVu fonts: text, titles, panel labels (a)(b)..., rendered
// images, colorbars with units, legends and scale bars. PNG, PDF or SVG by the output file's extension
// (PDF/SVG keep text and plots as vectors; rendered 3D panels are embedded as images). Units: pixels
// (points for PDF/SVG), origin top-left, y down.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "pgff/render/colormap.h"
#include "pgff/render/image.h"

namespace pgff::render {

struct Rect {
  double x = 0, y = 0, w = 0, h = 0;
  double Right() const { return x + w; }
  double Bottom() const { return y + h; }
  Rect Inset(double d) const { return {x + d, y + d, w - 2 * d, h - 2 * d}; }
};

enum class CanvasFormat { kPng, kPdf, kSvg };
/// .pdf -> PDF, .svg -> SVG, anything else -> PNG.
CanvasFormat FormatFromPath(const std::filesystem::path& path);

enum class Align { kLeft, kCenter, kRight };

struct TextStyle {
  double size = 13.0;
  bool bold = false;
  Rgba8 color{30, 30, 30, 255};
  Align align = Align::kLeft;
  bool middle = false;     ///< y is the vertical middle of the text instead of its baseline
  double angle_deg = 0.0;  ///< counter-clockwise rotation about (x, y)
};

enum class LegendMark { kLine, kDashedLine, kDisc, kBox };

struct LegendEntry {
  std::string label;
  Rgba8 color;
  LegendMark mark = LegendMark::kLine;
};

class Canvas {
 public:
  /// PDF and SVG open `out` now; PNG writes it in Finish(). Throws pgff::RuntimeError.
  Canvas(int width, int height, const std::filesystem::path& out);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  CanvasFormat format() const { return format_; }

  void Fill(Rgba8 color);
  void Text(double x, double y, const std::string& text, const TextStyle& style = {});
  double TextWidth(const std::string& text, double size, bool bold = false);
  /// Bold title centred at the top, with an optional smaller subtitle under it; returns the y below them.
  double Title(const std::string& title, const std::string& subtitle = "");
  /// "(a)", "(b)", ... at the top-left corner of a panel, index 0 = (a).
  void PanelLabel(const Rect& panel, int index, const std::string& caption = "");
  void DrawImage(const Image& image, const Rect& where);
  /// Vertical colour bar with ticks on its right and a rotated "label [unit]".
  void Colorbar(const Rect& bar, Colormap colormap, ValueRange range, const std::string& label);
  /// A framed legend whose top-left corner is (x, y).
  void Legend(double x, double y, const std::vector<LegendEntry>& entries, double size = 12.0);
  /// A bar of a round length (1, 2, 5 x 10^k m) no longer than max_px, left end at (x, y).
  void ScaleBar(double x, double y, double metres_per_px, double max_px = 160.0,
                Rgba8 color = {20, 20, 20, 255});

  void Polyline(const std::vector<Eigen::Vector2d>& points, Rgba8 color, double width, bool dashed = false);
  void FillRect(const Rect& rect, Rgba8 color);
  void StrokeRect(const Rect& rect, Rgba8 color, double width = 1.0);
  void Disc(double x, double y, double radius, Rgba8 fill, Rgba8 outline = {0, 0, 0, 0});
  /// Clips later drawing to the rectangle until ResetClip().
  void Clip(const Rect& rect);
  void ResetClip();

  /// Writes the PNG / completes the PDF or SVG. Throws pgff::RuntimeError.
  void Finish();

 private:
  struct Impl;
  int width_, height_;
  CanvasFormat format_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pgff::render
