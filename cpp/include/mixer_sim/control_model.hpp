// The data of the closed loop's controller in C++ (control_law.hpp runs its cycle): the
// twin of python/mixer_py/sim/controller.py (ControllerGains, Controller, Target,
// ControllerMemory). Constant model separate from mutable memory; sizes fixed (at most the
// six physical axes). Units in the comments; quaternions q_world_body [w, x, y, z]
// (docs/conventions.md).
#pragma once

namespace mixer_sim {

// sim/controller.py ControllerGains: bandwidths in 1/s, limits in rad, rad/s, m/s.
template <typename S>
struct ControlGains {
  S rate, rate_integral, attitude, yaw_attitude, velocity, velocity_integral, position;
  S max_tilt, max_rate, max_yaw_rate, max_speed, max_climb, max_descent, min_thrust;
};

// sim/controller.py Controller. source: per table axis (M of them) the physical axis
// (roll, pitch, yaw, fx, fy, thrust) and 1 / scale; sat_index: the table position of each
// physical axis (-1: absent).
template <typename S>
struct ControlModel {
  S mass, gravity;  // kg, m/s^2
  S inertia[9];     // kg*m^2, body frame, row-major
  ControlGains<S> gains;
  int axes;  // M
  int source[6];
  S inverse_scale[6];
  int sat_index[6];
  bool fully_actuated;
  S lateral_force, yaw_acceleration;  // N; rad/s^2
};

// sim/controller.py Target: p*, v* (m, m/s, earth), cos and sin of half the yaw, and the
// attitude of attitude mode when `fixed`.
template <typename S>
struct ControlTarget {
  S px, py, pz, vx, vy, vz, yaw_c, yaw_s;
  bool fixed;
  S q_fixed[4];
};

// sim/controller.py ControllerMemory; saturation: the windup flags (table order) in use.
template <typename S>
struct ControlMemory {
  S velocity_integral[3] = {0, 0, 0};  // m/s^2, earth
  S rate_integral[3] = {0, 0, 0};      // rad/s^2, body
  S desired[4] = {1, 0, 0, 0};         // q_world_body
  int saturation[6] = {0, 0, 0, 0, 0, 0};
};

}  // namespace mixer_sim
