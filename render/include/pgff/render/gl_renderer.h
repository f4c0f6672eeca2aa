// Offscreen OpenGL drawing through OSMesa (Mesa llvmpipe, no display needed). Antialiasing is
// supersampling: the scene is drawn at `supersample` times the size and box-filtered down, so point and
// line sizes are given in final pixels. GL stays inside gl_renderer.cc (no GL or Open3D headers here).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "pgff/render/camera.h"
#include "pgff/render/image.h"

namespace pgff::render {

struct RendererOptions {
  int width_px = 800;
  int height_px = 600;
  int supersample = 2;  ///< 1 = no antialiasing; 2-4 typical
  Rgba8 background{255, 255, 255, 255};
};

enum class MarkerShape { kDisc, kSquare };

/// One OSMesa context with its own framebuffer. Not thread-safe; one renderer per thread.
class OffscreenRenderer {
 public:
  /// Throws pgff::RuntimeError when OSMesa cannot create the context (message names the size).
  explicit OffscreenRenderer(const RendererOptions& options);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  const RendererOptions& options() const { return options_; }
  /// GL_RENDERER and GL_VERSION of the context, e.g. "llvmpipe ... / 4.5 (Compatibility Profile) ...".
  std::string GlDescription() const;

  void SetCamera(const Camera& camera);
  void Clear();

  /// Round points with depth test. `colors` has one entry per point or one for all; `sizes_px` is empty
  /// (uniform `size_px`), or one diameter in final pixels per point.
  void DrawPoints(const std::vector<Eigen::Vector3f>& points, const std::vector<Rgba8>& colors,
                  float size_px = 2.0f, const std::vector<float>& sizes_px = {});
  /// A polyline drawn over the points (no depth test), width in final pixels.
  void DrawLineStrip(const std::vector<Eigen::Vector3f>& points, Rgba8 color, float width_px = 2.0f);
  /// Separate segments (pairs of points), e.g. loop edges.
  void DrawLines(const std::vector<Eigen::Vector3f>& endpoints, Rgba8 color, float width_px = 1.5f);
  /// Markers over everything, with a darker outline.
  void DrawMarkers(const std::vector<Eigen::Vector3f>& points, Rgba8 color, float size_px = 8.0f,
                   MarkerShape shape = MarkerShape::kDisc);

  /// The final (downsampled) image.
  Image Read() const;

 private:
  struct Impl;
  RendererOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pgff::render
