// The calibration file parsers of velodyne_calibration.h. Both formats are machine-written with a fixed
// shape, so a small tag / flow-map scanner reads them; anything unexpected is an InputError naming the
// element.
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>

#include "packets/velodyne_calibration.h"
#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr double kCmToM = 0.01;
constexpr std::size_t kMaxLasers = 128;

double ParseNumber(std::string_view text, const std::string& what, std::string_view element) {
  const std::string copy(text);
  char* end = nullptr;
  const double value = std::strtod(copy.c_str(), &end);
  const std::string_view rest(end, copy.c_str() + copy.size() - end);
  if (end == copy.c_str() || rest.find_first_not_of(" \t\r\n") != std::string_view::npos ||
      !std::isfinite(value)) {
    throw InputError(fmt::format("{}: element {}: expected a number, found '{}'", what, element, text));
  }
  return value;
}

// The text between <tag ...> and </tag> at or after `from`; npos in `found_at` when absent.
std::string_view Element(std::string_view text, std::string_view tag, std::size_t& from) {
  const std::string open = fmt::format("<{}", tag), close = fmt::format("</{}>", tag);
  std::size_t start = text.find(open, from);
  while (start != std::string_view::npos) {
    const char next = start + open.size() < text.size() ? text[start + open.size()] : '\0';
    if (next == '>' || next == ' ') break;
    start = text.find(open, start + 1);
  }
  if (start == std::string_view::npos) {
    from = std::string_view::npos;
    return {};
  }
  const std::size_t body = text.find('>', start);
  const std::size_t end = text.find(close, body);
  if (body == std::string_view::npos || end == std::string_view::npos) {
    from = std::string_view::npos;
    return {};
  }
  from = end + close.size();
  return text.substr(body + 1, end - body - 1);
}

std::string_view RequiredElement(std::string_view text, std::string_view tag, const std::string& what) {
  std::size_t from = 0;
  const std::string_view body = Element(text, tag, from);
  if (from == std::string_view::npos) throw InputError(fmt::format("{}: missing element <{}>", what, tag));
  return body;
}

// The values of the <item> children of `body` (a flat list such as enabled_ or minIntensity_).
std::vector<double> Items(std::string_view body, const std::string& what, std::string_view element) {
  std::vector<double> values;
  std::size_t from = 0;
  for (;;) {
    const std::string_view item = Element(body, "item", from);
    if (from == std::string_view::npos) break;
    if (values.size() >= kMaxLasers) break;
    values.push_back(ParseNumber(item, what, fmt::format("{}/item {}", element, values.size())));
  }
  return values;
}

// An intensity bound of a laser: the unit reports 8-bit intensities, so 0-255 (a double outside int's range
// was undefined behaviour in the cast; found by fuzz_velodyne_calibration, 2026-12-24).
int IntensityBound(double value, const std::string& what, std::size_t laser, std::string_view field) {
  if (!(value >= 0.0 && value <= 255.0))
    throw InputError(fmt::format("{}: laser {}: {} {} is outside 0-255", what, laser, field, value));
  return static_cast<int>(value);
}

VelodyneLaserCalibration ParseXmlLaser(std::string_view px, const std::string& what, std::size_t& id) {
  const auto number = [&](std::string_view tag) {
    const std::string element = fmt::format("points_/px {}/{}", id, tag);
    std::size_t from = 0;
    const std::string_view body = Element(px, tag, from);
    if (from == std::string_view::npos) throw InputError(fmt::format("{}: missing element {}", what, element));
    return ParseNumber(body, what, element);
  };
  const double raw_id = number("id_");
  if (raw_id < 0 || raw_id >= kMaxLasers || raw_id != std::floor(raw_id))
    throw InputError(fmt::format("{}: points_/px {}/id_: expected a laser id in [0, {}), found {}", what,
                                 id, kMaxLasers, raw_id));
  id = static_cast<std::size_t>(raw_id);
  VelodyneLaserCalibration laser;
  laser.rot_correction_rad = number("rotCorrection_") * kDegToRad;
  laser.vert_correction_rad = number("vertCorrection_") * kDegToRad;
  laser.dist_correction_m = number("distCorrection_") * kCmToM;
  laser.dist_correction_x_m = number("distCorrectionX_") * kCmToM;
  laser.dist_correction_y_m = number("distCorrectionY_") * kCmToM;
  laser.vert_offset_correction_m = number("vertOffsetCorrection_") * kCmToM;
  laser.horiz_offset_correction_m = number("horizOffsetCorrection_") * kCmToM;
  laser.focal_distance_m = number("focalDistance_") * kCmToM;
  laser.focal_slope = number("focalSlope_");
  return laser;
}

VelodyneModel ModelFromLaserCount(std::size_t count) {
  if (count == 16) return VelodyneModel::kVlp16;
  if (count == 64) return VelodyneModel::kHdl64e;
  return VelodyneModel::kUnknown;  // 32: HDL-32E or VLP-32C, told apart by the packets' product id
}

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the Velodyne calibration file", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

VelodyneCalibration ParseVelodyneXml(const std::string& text, const std::string& what) {
  const std::string_view db = RequiredElement(text, "DB", what);
  VelodyneCalibration calibration;
  calibration.source = what;
  std::size_t from = 0;
  const std::string_view lsb = Element(db, "distLSB_", from);
  if (from != std::string_view::npos) calibration.distance_resolution_m = ParseNumber(lsb, what, "distLSB_") * kCmToM;
  if (!(calibration.distance_resolution_m > 0.0))
    throw InputError(fmt::format("{}: distLSB_: expected a positive resolution in cm", what));

  const std::vector<double> enabled = Items(RequiredElement(db, "enabled_", what), what, "enabled_");
  std::size_t num_lasers = 0;
  for (double e : enabled) num_lasers += e == 1.0;
  if (num_lasers == 0) throw InputError(fmt::format("{}: enabled_: no laser is enabled", what));

  std::vector<VelodyneLaserCalibration> by_id(kMaxLasers);
  std::vector<bool> seen(kMaxLasers, false);
  const std::string_view points = RequiredElement(db, "points_", what);
  from = 0;
  for (std::size_t index = 0;; ++index) {
    const std::string_view px = Element(points, "px", from);
    if (from == std::string_view::npos) break;
    std::size_t id = index;
    const VelodyneLaserCalibration laser = ParseXmlLaser(px, what, id);
    by_id[id] = laser;
    seen[id] = true;
  }
  const std::vector<double> min_i = Items(RequiredElement(db, "minIntensity_", what), what, "minIntensity_");
  const std::vector<double> max_i = Items(RequiredElement(db, "maxIntensity_", what), what, "maxIntensity_");
  for (std::size_t id = 0; id < num_lasers; ++id) {
    if (!seen[id]) throw InputError(fmt::format("{}: points_: no px with id_ {} ({} lasers enabled)", what, id, num_lasers));
    if (id < min_i.size()) by_id[id].min_intensity = IntensityBound(min_i[id], what, id, "minIntensity_");
    if (id < max_i.size()) by_id[id].max_intensity = IntensityBound(max_i[id], what, id, "maxIntensity_");
    calibration.lasers.push_back(by_id[id]);
  }
  calibration.model = ModelFromLaserCount(num_lasers);
  return calibration;
}

VelodyneCalibration ParseVelodyneYaml(const std::string& text, const std::string& what) {
  VelodyneCalibration calibration;
  calibration.source = what;
  const std::size_t resolution_at = text.find("distance_resolution:");
  if (resolution_at != std::string::npos) {
    const std::size_t end = text.find('\n', resolution_at);
    calibration.distance_resolution_m =
        ParseNumber(std::string_view(text).substr(resolution_at + 20, end - resolution_at - 20), what,
                    "distance_resolution");
  }
  const std::size_t lasers_at = text.find("lasers:");
  if (lasers_at == std::string::npos) throw InputError(fmt::format("{}: missing key 'lasers'", what));
  std::map<std::size_t, VelodyneLaserCalibration> by_id;
  for (std::size_t open = text.find('{', lasers_at); open != std::string::npos; open = text.find('{', open + 1)) {
    const std::size_t close = text.find('}', open);
    if (close == std::string::npos) throw InputError(fmt::format("{}: lasers: unterminated '{{' at byte {}", what, open));
    std::map<std::string, double> fields;
    std::stringstream entries(text.substr(open + 1, close - open - 1));
    for (std::string entry; std::getline(entries, entry, ',');) {
      const std::size_t colon = entry.find(':');
      if (colon == std::string::npos) continue;
      std::string key = entry.substr(0, colon);
      key.erase(0, key.find_first_not_of(" \t\r\n"));
      key.erase(key.find_last_not_of(" \t\r\n") + 1);
      fields[key] = ParseNumber(entry.substr(colon + 1), what, fmt::format("lasers entry {}/{}", by_id.size(), key));
    }
    const auto get = [&](const char* key, bool required) {
      const auto it = fields.find(key);
      if (it != fields.end()) return it->second;
      if (required) throw InputError(fmt::format("{}: lasers entry {}: missing key '{}'", what, by_id.size(), key));
      return 0.0;
    };
    const double id = get("laser_id", true);
    if (id < 0 || id >= kMaxLasers || id != std::floor(id) || by_id.count(static_cast<std::size_t>(id)))
      throw InputError(fmt::format("{}: lasers entry {}: laser_id {} is not a new id in [0, {})", what, by_id.size(), id, kMaxLasers));
    VelodyneLaserCalibration& laser = by_id[static_cast<std::size_t>(id)];
    laser.rot_correction_rad = get("rot_correction", true);
    laser.vert_correction_rad = get("vert_correction", true);
    laser.dist_correction_m = get("dist_correction", false);
    laser.dist_correction_x_m = get("dist_correction_x", false);
    laser.dist_correction_y_m = get("dist_correction_y", false);
    laser.vert_offset_correction_m = get("vert_offset_correction", false);
    laser.horiz_offset_correction_m = get("horiz_offset_correction", false);
    laser.focal_distance_m = get("focal_distance", false);
    laser.focal_slope = get("focal_slope", false);
    const std::size_t laser_id = static_cast<std::size_t>(id);
    laser.min_intensity =
        IntensityBound(fields.count("min_intensity") ? fields["min_intensity"] : 0, what, laser_id, "min_intensity");
    laser.max_intensity =
        IntensityBound(fields.count("max_intensity") ? fields["max_intensity"] : 255, what, laser_id, "max_intensity");
    open = close;
  }
  for (std::size_t id = 0; id < by_id.size(); ++id) {
    if (!by_id.count(id)) throw InputError(fmt::format("{}: lasers: no entry with laser_id {}", what, id));
    calibration.lasers.push_back(by_id[id]);
  }
  if (calibration.lasers.empty()) throw InputError(fmt::format("{}: lasers: no laser entries", what));
  if (!(calibration.distance_resolution_m > 0.0))
    throw InputError(fmt::format("{}: distance_resolution: expected a positive value in metres", what));
  calibration.model = ModelFromLaserCount(calibration.lasers.size());
  return calibration;
}

VelodyneCalibration ReadVelodyneCalibration(const std::filesystem::path& path) {
  const std::string extension = path.extension().string();
  const std::string text = ReadText(path);
  if (extension == ".xml") return ParseVelodyneXml(text, path.string());
  if (extension == ".yaml" || extension == ".yml") return ParseVelodyneYaml(text, path.string());
  throw InputError(fmt::format("{}: expected a Velodyne calibration .xml (VeloView) or .yaml (ROS)", path.string()));
}

}  // namespace pgff::loaders
