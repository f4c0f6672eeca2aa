#include "pgff/render/camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace pgff::render {

Bounds3 BoundsOf(const std::vector<Eigen::Vector3f>& points) {
  Bounds3 bounds;
  for (const Eigen::Vector3f& p : points) {
    if (p.allFinite()) bounds.Extend(p.cast<double>());
  }
  return bounds;
}

TopViewWindow FitTopView(const Bounds3& bounds, int width_px, int height_px, double margin) {
  Eigen::Vector3d lo = bounds.Valid() ? bounds.min : Eigen::Vector3d(-1, -1, 0);
  Eigen::Vector3d hi = bounds.Valid() ? bounds.max : Eigen::Vector3d(1, 1, 0);
  double w = std::max(hi.x() - lo.x(), 1e-3);
  double h = std::max(hi.y() - lo.y(), 1e-3);
  const double pad = margin * std::max(w, h);
  w += 2 * pad;
  h += 2 * pad;
  const double aspect = static_cast<double>(width_px) / height_px;
  if (w / h < aspect) {
    w = h * aspect;
  } else {
    h = w / aspect;
  }
  const double cx = 0.5 * (lo.x() + hi.x()), cy = 0.5 * (lo.y() + hi.y());
  return {cx - w / 2, cx + w / 2, cy - h / 2, cy + h / 2};
}

std::optional<Eigen::Vector2d> Camera::Project(const Eigen::Vector3d& p_world) const {
  const Eigen::Vector4d clip = projection * view * p_world.homogeneous();
  if (!orthographic && clip.w() <= 0) return std::nullopt;
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  return Eigen::Vector2d((ndc.x() + 1.0) * 0.5 * width_px, (1.0 - ndc.y()) * 0.5 * height_px);
}

Camera TopViewCamera(const TopViewWindow& w, int width_px, int height_px, double z_min, double z_max) {
  Camera camera;
  camera.width_px = width_px;
  camera.height_px = height_px;
  camera.orthographic = true;
  // Eye frame = world frame seen from above: x right, y up, depth = -z (glOrtho with near = -z_max).
  const double n = -z_max, f = -z_min;
  Eigen::Matrix4d& P = camera.projection;
  P.setZero();
  P(0, 0) = 2.0 / (w.x_max - w.x_min);
  P(1, 1) = 2.0 / (w.y_max - w.y_min);
  P(2, 2) = -2.0 / (f - n);
  P(0, 3) = -(w.x_max + w.x_min) / (w.x_max - w.x_min);
  P(1, 3) = -(w.y_max + w.y_min) / (w.y_max - w.y_min);
  P(2, 3) = -(f + n) / (f - n);
  P(3, 3) = 1.0;
  return camera;
}

namespace {

Eigen::Matrix4d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d f = (target - eye).normalized();
  Eigen::Vector3d s = f.cross(up);
  if (s.norm() < 1e-9) s = f.cross(Eigen::Vector3d::UnitY());
  s.normalize();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
  V.block<1, 3>(0, 0) = s.transpose();
  V.block<1, 3>(1, 0) = u.transpose();
  V.block<1, 3>(2, 0) = -f.transpose();
  V(0, 3) = -s.dot(eye);
  V(1, 3) = -u.dot(eye);
  V(2, 3) = f.dot(eye);
  return V;
}

Eigen::Matrix4d PerspectiveMatrix(double fov_y_rad, double aspect, double n, double f) {
  const double t = 1.0 / std::tan(fov_y_rad / 2);
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = t / aspect;
  P(1, 1) = t;
  P(2, 2) = -(f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 2) = -1.0;
  return P;
}

}  // namespace

Camera FitPerspective(const Bounds3& bounds, int width_px, int height_px, const PerspectivePreset& preset) {
  const Eigen::Vector3d center = bounds.Valid() ? bounds.Center() : Eigen::Vector3d::Zero();
  const double radius = std::max(bounds.Valid() ? 0.5 * bounds.Size().norm() : 1.0, 1e-3);
  const double deg = std::numbers::pi / 180.0;
  const double az = preset.azimuth_deg * deg, el = preset.elevation_deg * deg;
  const double aspect = static_cast<double>(width_px) / height_px;
  const double fov_y = preset.fov_y_deg * deg;
  const double fov_min = aspect >= 1.0 ? fov_y : 2.0 * std::atan(std::tan(fov_y / 2) * aspect);
  // Direction from the target to the eye: azimuth 0 puts the eye on -y looking along +y.
  const Eigen::Vector3d back(std::sin(az) * std::cos(el), -std::cos(az) * std::cos(el), std::sin(el));
  Camera camera;
  camera.width_px = width_px;
  camera.height_px = height_px;
  camera.orthographic = false;
  auto place = [&](double distance) {
    camera.view = LookAt(center + distance * back, center, Eigen::Vector3d::UnitZ());
    camera.projection = PerspectiveMatrix(fov_y, aspect, std::max(distance - 2 * radius, distance * 1e-3),
                                          distance + 2 * radius);
  };
  // The bounding sphere always fits; flat data (a scan, a map) fits much closer: bisect the distance at
  // which the box's eight corners are just inside the image, shrunk by the margin.
  double far = preset.margin * radius / std::sin(fov_min / 2), near = 0.05 * far;
  auto fits = [&](double distance) {
    place(distance);
    for (int c = 0; c < 8 && bounds.Valid(); ++c) {
      const Eigen::Vector3d p((c & 1) ? bounds.max.x() : bounds.min.x(),
                              (c & 2) ? bounds.max.y() : bounds.min.y(),
                              (c & 4) ? bounds.max.z() : bounds.min.z());
      const Eigen::Vector4d clip = camera.projection * camera.view * p.homogeneous();
      if (clip.w() <= 0) return false;
      const double limit = 1.0 / preset.margin;
      if (std::abs(clip.x() / clip.w()) > limit || std::abs(clip.y() / clip.w()) > limit) return false;
    }
    return true;
  };
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (near + far);
    (fits(mid) ? far : near) = mid;
  }
  place(far);
  return camera;
}

}  // namespace pgff::render
