// Text and JSON forms of an InspectReport (inspect.h).
#include <fmt/format.h>

#include "pgff/loaders/inspect.h"

namespace pgff::loaders {

namespace {

std::string YesNo(bool value, const std::string& detail) {
  if (!value) return "no";
  return detail.empty() ? "yes" : fmt::format("yes ({})", detail);
}

std::string ImuLine(const InspectReport& r) {
  if (!r.info.has_imu) return "no";
  return fmt::format("{} samples, {:.1f} Hz, {} gaps (longest {:.3f} s)", r.imu_samples, r.imu_rate_hz,
                     r.imu_gaps, r.imu_longest_gap_s);
}

}  // namespace

std::string FormatInspectText(const InspectReport& r) {
  const SequenceInfo& i = r.info;
  std::string out;
  const auto line = [&out](const char* key, const std::string& value) {
    out += fmt::format("{:<16}{}\n", key, value);
  };
  line("input:", i.path);
  line("format:", i.lidar_model.empty() ? i.format : fmt::format("{} ({})", i.format, i.lidar_model));
  for (const std::string& stream : i.streams) line("stream:", stream);
  line("frames:", fmt::format("{}{}", r.frames, r.stopped.empty() ? "" : " (stopped early, see below)"));
  line("duration:", fmt::format("{:.3f} s", r.duration_s));
  line("scan rate:", r.frames < 2 ? std::string("n/a (one frame)")
                                  : fmt::format("{:.2f} Hz ({} gaps)", r.scan_rate_hz, r.frame_gaps));
  line("points/scan:", fmt::format("min {} / median {} / max {} ({} in total)", r.points_min, r.points_median,
                                   r.points_max, r.points_total));
  line("NaN/inf points:", fmt::format("{} in {} frames", r.non_finite_points, r.frames_with_non_finite));
  line("point time:", YesNo(i.has_point_time, i.point_time_note));
  line("sweep:", fmt::format("{:.4f} .. {:.4f} s", r.sweep_min_s, r.sweep_max_s));
  line("IMU:", ImuLine(r));
  if (r.accel_mean_first_s) {
    const Eigen::Vector3d& a = *r.accel_mean_first_s;
    line("accel (1st s):",
         fmt::format("mean ({:.3f}, {:.3f}, {:.3f}) m/s^2, norm {:.3f}", a.x(), a.y(), a.z(), a.norm()));
  }
  const Eigen::Matrix4d& T = i.T_imu_lidar.matrix();
  line("T_imu_lidar:", fmt::format("t = ({:.4f}, {:.4f}, {:.4f}) m{}; {}", T(0, 3), T(1, 3), T(2, 3),
                                   i.T_imu_lidar.linear().isIdentity(1e-12) ? ", R = I" : "",
                                   i.extrinsic_known ? "from the input"
                                                     : "not in the input: the preset / config's is used"));
  line("ground truth:", i.has_ground_truth
                            ? fmt::format("{} of {} frames, path {:.1f} m", r.frames_with_ground_truth,
                                          r.frames, r.ground_truth_path_m)
                            : "no");
  if (!i.ground_truth_note.empty()) line("", i.ground_truth_note);
  for (const std::string& w : r.warnings) out += fmt::format("warning: {}\n", w);
  return out;
}

nlohmann::json InspectToJson(const InspectReport& r) {
  const SequenceInfo& i = r.info;
  nlohmann::json j;
  j["input"] = i.path;
  j["format"] = i.format;
  j["lidar_model"] = i.lidar_model;
  j["frames"] = r.frames;
  j["duration_s"] = r.duration_s;
  j["scan_rate_hz"] = r.scan_rate_hz;
  j["frame_gaps"] = r.frame_gaps;
  j["points_per_scan"] = {
      {"min", r.points_min}, {"median", r.points_median}, {"max", r.points_max}, {"total", r.points_total}};
  j["non_finite_points"] = r.non_finite_points;
  j["point_time"] = {{"present", i.has_point_time},
                     {"note", i.point_time_note},
                     {"frames_with_time", r.frames_with_point_time},
                     {"sweep_min_s", r.sweep_min_s},
                     {"sweep_max_s", r.sweep_max_s}};
  j["imu"] = {{"present", i.has_imu},
              {"samples", r.imu_samples},
              {"rate_hz", r.imu_rate_hz},
              {"gaps", r.imu_gaps},
              {"longest_gap_s", r.imu_longest_gap_s},
              {"frames_without_imu", r.frames_without_imu}};
  if (r.accel_mean_first_s) {
    j["imu"]["accel_mean_first_s"] = {r.accel_mean_first_s->x(), r.accel_mean_first_s->y(),
                                      r.accel_mean_first_s->z()};
  }
  std::vector<double> T;
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) T.push_back(i.T_imu_lidar.matrix()(row, col));
  }
  j["T_imu_lidar"] = T;
  j["extrinsic_from_input"] = i.extrinsic_known;
  j["streams"] = i.streams;
  j["ground_truth"] = {{"present", i.has_ground_truth},
                       {"frames", r.frames_with_ground_truth},
                       {"path_length_m", r.ground_truth_path_m},
                       {"note", i.ground_truth_note}};
  j["warnings"] = r.warnings;
  j["stopped"] = r.stopped;
  return j;
}

}  // namespace pgff::loaders
