#include "pgff/imu/state_layout.h"

#include "pgff/lie/so3.h"

namespace pgff {

NavState Boxplus(const NavState& x, const state::Vec& delta) {
  NavState out = x;
  out.R_world_imu = lie::BoxplusSO3(x.R_world_imu, delta.segment<3>(state::kRot));
  out.p_world_imu += delta.segment<3>(state::kPos);
  out.v_world_imu += delta.segment<3>(state::kVel);
  out.gyro_bias += delta.segment<3>(state::kBg);
  out.accel_bias += delta.segment<3>(state::kBa);
  return out;
}

state::Vec Boxminus(const NavState& a, const NavState& b) {
  state::Vec d;
  d.segment<3>(state::kRot) = lie::BoxminusSO3(a.R_world_imu, b.R_world_imu);
  d.segment<3>(state::kPos) = a.p_world_imu - b.p_world_imu;
  d.segment<3>(state::kVel) = a.v_world_imu - b.v_world_imu;
  d.segment<3>(state::kBg) = a.gyro_bias - b.gyro_bias;
  d.segment<3>(state::kBa) = a.accel_bias - b.accel_bias;
  return d;
}

}  // namespace pgff
