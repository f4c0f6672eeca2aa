#include "pgff/render/colormap.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace pgff::render {

namespace {

struct Stop {
  int index;  ///< position index / 255 in the colormap's 256-entry table
  int r, g, b;
};

// Every 8th entry of the published 256-entry tables (matplotlib's viridis; Google's Turbo, Mikhailov
// 2019), interpolated linearly in between: within 2/255 of the full tables everywhere.
// Viridis: entries k/255 of the 256-entry table, k = {0, 8, ..., 248, 255} (8-bit sRGB).
constexpr Stop kViridis[] = {
    {0, 68, 1, 84},      {8, 71, 13, 96},     {16, 72, 24, 106},   {24, 72, 35, 116},   {32, 71, 45, 123},
    {40, 69, 55, 129},   {48, 66, 64, 134},   {56, 62, 73, 137},   {64, 59, 82, 139},   {72, 55, 91, 141},
    {80, 51, 99, 141},   {88, 47, 107, 142},  {96, 44, 114, 142},  {104, 41, 122, 142}, {112, 38, 130, 142},
    {120, 35, 137, 142}, {128, 33, 145, 140}, {136, 31, 152, 139}, {144, 31, 160, 136}, {152, 34, 167, 133},
    {160, 40, 174, 128}, {168, 50, 182, 122}, {176, 63, 188, 115}, {184, 78, 195, 107}, {192, 94, 201, 98},
    {200, 112, 207, 87}, {208, 132, 212, 75}, {216, 152, 216, 62}, {224, 173, 220, 48}, {232, 194, 223, 35},
    {240, 216, 226, 25}, {248, 236, 229, 27}, {255, 253, 231, 37},
};
// Turbo: entries k/255 of the 256-entry table, k = {0, 8, ..., 248, 255} (8-bit sRGB).
constexpr Stop kTurbo[] = {
    {0, 48, 18, 59},     {8, 57, 42, 115},    {16, 64, 64, 162},   {24, 68, 86, 199},   {32, 70, 107, 227},
    {40, 70, 128, 246},  {48, 66, 148, 255},  {56, 55, 168, 250},  {64, 40, 188, 235},  {72, 28, 205, 216},
    {80, 24, 221, 194},  {88, 31, 233, 175},  {96, 50, 242, 152},  {104, 78, 249, 125}, {112, 109, 254, 98},
    {120, 139, 255, 75}, {128, 164, 252, 60}, {136, 185, 246, 53}, {144, 205, 236, 52}, {152, 223, 223, 55},
    {160, 238, 207, 58}, {168, 248, 190, 57}, {176, 253, 172, 52}, {184, 254, 150, 43}, {192, 251, 126, 33},
    {200, 244, 102, 23}, {208, 235, 80, 14},  {216, 223, 63, 8},   {224, 208, 47, 5},   {232, 190, 33, 2},
    {240, 169, 22, 1},   {248, 146, 11, 1},   {255, 122, 4, 3},
};

template <std::size_t N>
Rgba8 Interpolate(const Stop (&stops)[N], double t) {
  const double x = t * 255.0;
  std::size_t hi = 1;
  while (hi + 1 < N && stops[hi].index < x) ++hi;
  const Stop& a = stops[hi - 1];
  const Stop& b = stops[hi];
  const double f = std::clamp((x - a.index) / (b.index - a.index), 0.0, 1.0);
  auto mix = [f](int ca, int cb) { return static_cast<std::uint8_t>(std::lround(ca + (cb - ca) * f)); };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b), 255};
}

// Cool-warm (Moreland, "Diverging Color Maps for Scientific Visualization", 2009): the end colours are
// interpolated in his Msh space (polar CIELAB) through a white-ish midpoint of M = 88.
using Vec3 = std::array<double, 3>;
constexpr Vec3 kWhiteD65{0.9505, 1.0, 1.089};

double SrgbToLinear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
double LinearToSrgb(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}
double LabF(double t) {
  return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0;
}
double LabFInv(double t) {
  return t > 0.20689 ? t * t * t : (t - 16.0 / 116.0) / 7.787;
}

Vec3 SrgbToMsh(const Vec3& srgb) {
  const double r = SrgbToLinear(srgb[0]), g = SrgbToLinear(srgb[1]), b = SrgbToLinear(srgb[2]);
  const double x = 0.4124 * r + 0.3576 * g + 0.1805 * b;
  const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  const double z = 0.0193 * r + 0.1192 * g + 0.9505 * b;
  const double fx = LabF(x / kWhiteD65[0]), fy = LabF(y / kWhiteD65[1]), fz = LabF(z / kWhiteD65[2]);
  const double L = 116.0 * fy - 16.0, A = 500.0 * (fx - fy), B = 200.0 * (fy - fz);
  const double M = std::sqrt(L * L + A * A + B * B);
  return {M, M > 0 ? std::acos(L / M) : 0.0, std::atan2(B, A)};
}

Rgba8 MshToRgba(const Vec3& msh) {
  const double L = msh[0] * std::cos(msh[1]);
  const double A = msh[0] * std::sin(msh[1]) * std::cos(msh[2]);
  const double B = msh[0] * std::sin(msh[1]) * std::sin(msh[2]);
  const double fy = (L + 16.0) / 116.0, fx = fy + A / 500.0, fz = fy - B / 200.0;
  const double x = kWhiteD65[0] * LabFInv(fx), y = kWhiteD65[1] * LabFInv(fy), z = kWhiteD65[2] * LabFInv(fz);
  const double r = 3.2406 * x - 1.5372 * y - 0.4986 * z;
  const double g = -0.9689 * x + 1.8758 * y + 0.0415 * z;
  const double b = 0.0557 * x - 0.2040 * y + 1.0570 * z;
  auto to8 = [](double c) { return static_cast<std::uint8_t>(std::lround(255.0 * LinearToSrgb(c))); };
  return {to8(r), to8(g), to8(b), 255};
}

double AdjustHue(const Vec3& saturated, double m_unsaturated) {
  const auto [m, s, h] = saturated;
  if (m >= m_unsaturated) return h;
  const double spin = s * std::sqrt(m_unsaturated * m_unsaturated - m * m) / (m * std::sin(s));
  return h > -std::numbers::pi / 3 ? h + spin : h - spin;
}

Rgba8 CoolWarm(double t) {
  static const Vec3 kCool = SrgbToMsh({59 / 255.0, 76 / 255.0, 192 / 255.0});
  static const Vec3 kWarm = SrgbToMsh({180 / 255.0, 4 / 255.0, 38 / 255.0});
  Vec3 a = kCool, b = kWarm;
  const double m_mid = std::max({a[0], b[0], 88.0});
  double s = t;
  if (s < 0.5) {
    b = {m_mid, 0.0, 0.0};
    s = 2.0 * s;
  } else {
    a = {m_mid, 0.0, 0.0};
    s = 2.0 * s - 1.0;
  }
  if (a[1] < 0.05 && b[1] > 0.05) a[2] = AdjustHue(b, a[0]);
  if (b[1] < 0.05 && a[1] > 0.05) b[2] = AdjustHue(a, b[0]);
  return MshToRgba({(1 - s) * a[0] + s * b[0], (1 - s) * a[1] + s * b[1], (1 - s) * a[2] + s * b[2]});
}

}  // namespace

std::string_view ColormapName(Colormap colormap) {
  switch (colormap) {
    case Colormap::kViridis:
      return "viridis";
    case Colormap::kTurbo:
      return "turbo";
    case Colormap::kCoolWarm:
      return "coolwarm";
  }
  return "?";
}

std::optional<Colormap> ParseColormap(std::string_view name) {
  for (Colormap c : {Colormap::kViridis, Colormap::kTurbo, Colormap::kCoolWarm}) {
    if (ColormapName(c) == name) return c;
  }
  return std::nullopt;
}

Rgba8 MapColor(Colormap colormap, double t) {
  if (std::isnan(t)) return {128, 128, 128, 255};
  t = std::clamp(t, 0.0, 1.0);
  switch (colormap) {
    case Colormap::kViridis:
      return Interpolate(kViridis, t);
    case Colormap::kTurbo:
      return Interpolate(kTurbo, t);
    case Colormap::kCoolWarm:
      return CoolWarm(t);
  }
  return {};
}

ValueRange PercentileRange(const std::vector<float>& values, double lower_percent, double upper_percent) {
  std::vector<float> finite;
  finite.reserve(values.size());
  for (float v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  if (finite.empty()) return {0.0, 1.0};
  auto at = [&finite](double percent) {
    const auto k =
        static_cast<std::size_t>(std::clamp(percent / 100.0, 0.0, 1.0) * (finite.size() - 1) + 0.5);
    std::nth_element(finite.begin(), finite.begin() + static_cast<std::ptrdiff_t>(k), finite.end());
    return static_cast<double>(finite[k]);
  };
  ValueRange range{at(lower_percent), at(upper_percent)};
  if (range.max <= range.min) {
    const double eps = std::max(1e-6, 1e-6 * std::abs(range.min));
    range.min -= eps;
    range.max += eps;
  }
  return range;
}

std::vector<Rgba8> ColorizeValues(const std::vector<float>& values, Colormap colormap, ValueRange range) {
  // A 1024-entry table: MapColor per point would dominate a million-point map.
  constexpr int kTable = 1024;
  std::array<Rgba8, kTable> table;
  for (int i = 0; i < kTable; ++i) table[i] = MapColor(colormap, i / (kTable - 1.0));
  const double scale = (kTable - 1) / (range.max - range.min);
  std::vector<Rgba8> colors(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      colors[i] = {128, 128, 128, 255};
      continue;
    }
    const double x = std::clamp((values[i] - range.min) * scale, 0.0, kTable - 1.0);
    colors[i] = table[static_cast<std::size_t>(x + 0.5)];
  }
  return colors;
}

}  // namespace pgff::render
