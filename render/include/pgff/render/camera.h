// Cameras for the offscreen renderer: an orthographic top view (x right, y up, looking down -z) and a
// perspective view from an azimuth/elevation preset, both fitted to the data's bounds. Project() gives
// the pixel of a world point in the final image (x right, y down, pixel centres at +0.5).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace pgff::render {

struct Bounds3 {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-1e300);

  void Extend(const Eigen::Vector3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  bool Valid() const { return (max.array() >= min.array()).all(); }
  Eigen::Vector3d Center() const { return 0.5 * (min + max); }
  Eigen::Vector3d Size() const { return max - min; }
};

Bounds3 BoundsOf(const std::vector<Eigen::Vector3f>& points);

/// A world rectangle shown by a top view: x in [x_min, x_max], y in [y_min, y_max].
struct TopViewWindow {
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  double MetresPerPixel(int width_px) const { return (x_max - x_min) / width_px; }
};

/// The smallest window around the bounds' x/y with the image's aspect ratio, plus a margin (share of the
/// larger extent on each side).
TopViewWindow FitTopView(const Bounds3& bounds, int width_px, int height_px, double margin = 0.05);

struct Camera {
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();        ///< world -> eye
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();  ///< eye -> clip
  int width_px = 1;
  int height_px = 1;
  bool orthographic = true;

  /// Pixel (x right, y down) of a world point; nullopt when it is behind a perspective camera.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_world) const;
};

/// Looks straight down at the window; z from z_min to z_max is kept (higher z drawn on top).
Camera TopViewCamera(const TopViewWindow& window, int width_px, int height_px, double z_min = -1e4,
                     double z_max = 1e4);

struct PerspectivePreset {
  double azimuth_deg = -60.0;   ///< around +z, 0 = looking along +y
  double elevation_deg = 35.0;  ///< above the x-y plane
  double fov_y_deg = 40.0;
  double margin = 1.05;  ///< > 1 leaves room around the bounding sphere
};

/// A perspective camera on the preset's direction, at the distance where the bounds' sphere fits.
Camera FitPerspective(const Bounds3& bounds, int width_px, int height_px,
                      const PerspectivePreset& preset = {});

}  // namespace pgff::render
