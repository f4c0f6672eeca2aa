#include "alignment_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "../batch/batch_test_util.h"

namespace pgff::test {

namespace {

double AngleDeg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180.0 / std::numbers::pi; }

Eigen::Isometry3d PoseFromRowMajor(const nlohmann::json& m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = m.at(4 * r + c).get<double>();
  return T;
}

// The rotation mean by a few Gauss-Newton steps on SO(3) (the errors are small, one step nearly does).
Eigen::Matrix3d MeanRotation(const std::vector<Eigen::Matrix3d>& Rs) {
  Eigen::Matrix3d M = Rs.front();
  for (int it = 0; it < 5; ++it) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const Eigen::Matrix3d& R : Rs) {
      const Eigen::AngleAxisd aa(M.transpose() * R);
      sum += aa.angle() * aa.axis();
    }
    const Eigen::Vector3d w = sum / static_cast<double>(Rs.size());
    if (w.norm() < 1e-15) break;
    M = M * Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  }
  return M;
}

double SpreadDeg(const std::vector<Eigen::Matrix3d>& Ds, Eigen::Matrix3d* mean) {
  *mean = MeanRotation(Ds);
  double spread = 0.0;
  for (const Eigen::Matrix3d& D : Ds) spread = std::max(spread, AngleDeg(mean->transpose() * D));
  return spread;
}

template <typename F>
void ForCommonPlaces(const SessionPoses& a, const SessionPoses& b, double radius_m, F&& f) {
  for (std::size_t i = 0; i < a.est.Size(); i += 10) {
    for (std::size_t j = 0; j < b.est.Size(); j += 10) {
      if ((a.gt.poses[i].translation() - b.gt.poses[j].translation()).norm() <= radius_m) f(i, j);
    }
  }
}

}  // namespace

SessionPoses LidarFramePoses(const Trajectory& est, const Trajectory& gt, const std::filesystem::path& sim_dir) {
  const nlohmann::json manifest = ReadJsonText(sim_dir / "manifest.json");
  const Eigen::Isometry3d T_nominal = PoseFromRowMajor(manifest.at("T_imu_lidar"));
  const nlohmann::json& errors = manifest.value("platform_errors", nlohmann::json::object());
  const Eigen::Isometry3d T_true =
      errors.contains("T_imu_lidar_true") ? PoseFromRowMajor(errors["T_imu_lidar_true"]) : T_nominal;
  std::map<TimeNs, std::size_t> gt_index;
  for (std::size_t k = 0; k < gt.Size(); ++k) gt_index[gt.stamps_ns[k]] = k;
  SessionPoses out;
  for (std::size_t i = 0; i < est.Size(); ++i) {
    const auto it = gt_index.find(est.stamps_ns[i]);
    if (it == gt_index.end()) continue;
    out.est.stamps_ns.push_back(est.stamps_ns[i]);
    out.est.poses.push_back(est.poses[i] * T_nominal);
    out.gt.stamps_ns.push_back(est.stamps_ns[i]);
    out.gt.poses.push_back(gt.poses[it->second] * T_true);
  }
  EXPECT_GT(out.est.Size(), 0u) << "no estimated pose has a ground-truth stamp in " << sim_dir;
  return out;
}

AlignmentError CommonPlaceError(const SessionPoses& a, const SessionPoses& b, double radius_m) {
  AlignmentError e;
  double sum_sq = 0.0, sum_sq_deg = 0.0;
  std::vector<Eigen::Matrix3d> Da, Db;
  ForCommonPlaces(a, b, radius_m, [&](std::size_t i, std::size_t j) {
    const Eigen::Isometry3d err = (a.gt.poses[i].inverse() * b.gt.poses[j]).inverse() *
                                  (a.est.poses[i].inverse() * b.est.poses[j]);
    e.max_m = std::max(e.max_m, err.translation().norm());
    const double angle_deg = AngleDeg(err.linear());
    e.max_deg = std::max(e.max_deg, angle_deg);
    sum_sq_deg += angle_deg * angle_deg;
    sum_sq += err.translation().squaredNorm();
    ++e.places;
    Da.push_back(a.est.poses[i].linear() * a.gt.poses[i].linear().transpose());
    Db.push_back(b.est.poses[j].linear() * b.gt.poses[j].linear().transpose());
  });
  if (e.places == 0) return e;
  e.rms_m = std::sqrt(sum_sq / e.places);
  e.rms_deg = std::sqrt(sum_sq_deg / e.places);
  Eigen::Matrix3d mean_a, mean_b;
  e.spread_a_deg = SpreadDeg(Da, &mean_a);
  e.spread_b_deg = SpreadDeg(Db, &mean_b);
  e.rigid_deg = AngleDeg(mean_a.transpose() * mean_b);
  return e;
}

double RotationErrorSpreadDeg(const SessionPoses& a, const SessionPoses& b, double radius_m) {
  std::vector<Eigen::Matrix3d> Da;
  ForCommonPlaces(a, b, radius_m, [&](std::size_t i, std::size_t) {
    Da.push_back(a.est.poses[i].linear() * a.gt.poses[i].linear().transpose());
  });
  if (Da.empty()) return 0.0;
  Eigen::Matrix3d mean;
  return SpreadDeg(Da, &mean);
}

}  // namespace pgff::test
