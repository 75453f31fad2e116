// The closed loop's controller for one cycle: the C++ twin of python/mixer_py/sim/
// control_law.py (control_step), which stays the oracle (tests/test_sim_control_law_cpp.py).
// Cascade (docs/simulation.md, "Closed loop"): position P -> limited velocity setpoint ->
// velocity PI -> force (earth frame) -> desired attitude -> tilt-prioritised attitude P ->
// rate PI -> torque = I alpha + omega x I omega, divided by the table scales. Every
// operation is written in the oracle's order, so that without FMA contraction (no
// -march, no -ffast-math) the two agree bit for bit. Quaternions q_world_body [w, x, y, z]
// (docs/conventions.md). Double precision; no heap, no exceptions.
#pragma once

#include <algorithm>
#include <cmath>

#include "mixer_sim/control_model.hpp"

namespace mixer_sim {

namespace control_detail {

template <typename S>
void qmul(const S* a, const S* b, S* out) {  // Hamilton a * b (scalar first)
  out[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  out[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  out[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  out[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

// Would the earth-frame increment (dx, dy) push a saturated axis further?
template <typename S>
bool lateral_saturated(const ControlModel<S>& c, const int* sat, const S* x, S dx, S dy) {
  const S qw = x[6], qx = x[7], qy = x[8], qz = x[9];
  const S hx = 1 - 2 * (qy * qy + qz * qz), hy = 2 * (qx * qy + qw * qz);  // body x, world
  S norm = std::sqrt(hx * hx + hy * hy);  // not hypot: as the oracle
  norm = norm != 0 ? norm : S(1);
  const S along = (hx * dx + hy * dy) / norm, across = (hx * dy - hy * dx) / norm;
  const int* s = c.sat_index;
  if (c.fully_actuated) return sat[s[3]] * along > 0 || sat[s[4]] * across > 0;
  return sat[s[1]] * along > 0 || sat[s[0]] * -across > 0;
}

// Position P -> limited velocity setpoint -> velocity PI -> force in N (earth frame).
template <typename S>
void force(const ControlModel<S>& c, ControlMemory<S>& m, const S* x, const ControlTarget<S>& t,
           S dt, S* f) {
  const ControlGains<S>& g = c.gains;
  S* i = m.velocity_integral;
  const S vz = std::min(std::max(g.position * (t.pz - x[2]) + t.vz, -g.max_descent), g.max_climb);
  S ex = 0, ey = 0;
  if (!t.fixed) {
    S vx = g.position * (t.px - x[0]) + t.vx, vy = g.position * (t.py - x[1]) + t.vy;
    const S speed = std::sqrt(vx * vx + vy * vy);
    if (speed > g.max_speed) vx = vx * g.max_speed / speed, vy = vy * g.max_speed / speed;
    ex = vx - x[3], ey = vy - x[4];
  }
  const S ez = vz - x[5];
  S fx = c.mass * (g.velocity * ex + i[0]), fy = c.mass * (g.velocity * ey + i[1]);
  S fz = c.mass * (g.velocity * ez + i[2] + c.gravity);
  const S least = g.min_thrust * c.mass * c.gravity;
  const bool low = fz < least;
  fz = std::max(fz, least);
  const S limit = std::min(c.lateral_force, fz * std::tan(g.max_tilt));
  const S horizontal = std::sqrt(fx * fx + fy * fy);
  const bool clamped = horizontal > limit;
  if (clamped) fx = fx * limit / horizontal, fy = fy * limit / horizontal;
  if (dt > 0) {
    const S k = g.velocity * g.velocity_integral * dt;
    const S dz = k * ez, dx = k * ex, dy = k * ey;
    if (!(dz * m.saturation[c.sat_index[5]] > 0 || (low && dz < 0))) i[2] += dz;
    if (!((clamped && dx * fx + dy * fy > 0) || lateral_saturated(c, m.saturation, x, dx, dy))) {
      i[0] += dx, i[1] += dy;
    }
  }
  f[0] = t.fixed ? S(0) : fx, f[1] = t.fixed ? S(0) : fy, f[2] = fz;
}

// q_world_body wanted: attitude mode's; level at the yaw (fully actuated); else the
// shortest tilt of e_z onto the force, after the yaw rotation.
template <typename S>
void desired_attitude(const ControlModel<S>& c, const ControlTarget<S>& t, const S* f, S* qd) {
  if (t.fixed) {
    std::copy(t.q_fixed, t.q_fixed + 4, qd);
    return;
  }
  if (c.fully_actuated) {
    qd[0] = t.yaw_c, qd[1] = 0, qd[2] = 0, qd[3] = t.yaw_s;
    return;
  }
  const S n = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  S w = 1.0 + f[2] / n, a = -f[1] / n, b = f[0] / n;  // (1 + e3.z, e3 x z)
  const S k = 1.0 / std::sqrt(w * w + a * a + b * b);
  w = w * k, a = a * k, b = b * k;
  qd[0] = w * t.yaw_c, qd[1] = a * t.yaw_c + b * t.yaw_s, qd[2] = b * t.yaw_c - a * t.yaw_s;
  qd[3] = w * t.yaw_s;
}

// Tilt-prioritised attitude law: body rates (rad/s) turning z onto the desired z axis,
// and the yaw left after that (at most the rate yaw_acceleration can stop).
template <typename S>
void rate_setpoint(const ControlModel<S>& c, const S* q, const S* z, const S* qd, S* rates) {
  const ControlGains<S>& g = c.gains;
  const S qw = q[0], qx = q[1], qy = q[2], qz = q[3], dw = qd[0], dx = qd[1], dy = qd[2];
  const S dz = qd[3];
  const S zd[3] = {2 * (dx * dz + dw * dy), 2 * (dy * dz - dw * dx), 1 - 2 * (dx * dx + dy * dy)};
  const S w = 1.0 + z[0] * zd[0] + z[1] * zd[1] + z[2] * zd[2];  // 1 + cos(tilt error)
  const S cx = z[1] * zd[2] - z[2] * zd[1], cy = z[2] * zd[0] - z[0] * zd[2];
  const S cz = z[0] * zd[1] - z[1] * zd[0];  // z x zd, world frame
  S arc[4], p, q_;
  if (w < 1e-6) {  // upside down: roll over at the rate limit
    arc[0] = 0.0, arc[1] = 1 - 2 * (qy * qy + qz * qz), arc[2] = 2 * (qx * qy + qw * qz);
    arc[3] = 2 * (qx * qz - qw * qy), p = g.max_rate, q_ = 0.0;
  } else {  // R^T (z x zd)
    const S n = std::sqrt(w * w + cx * cx + cy * cy + cz * cz), k = 2.0 * g.attitude / n;
    arc[0] = w / n, arc[1] = cx / n, arc[2] = cy / n, arc[3] = cz / n;
    p = k * ((1 - 2 * (qy * qy + qz * qz)) * cx + 2 * (qx * qy + qw * qz) * cy +
             2 * (qx * qz - qw * qy) * cz);
    q_ = k * (2 * (qx * qy - qw * qz) * cx + (1 - 2 * (qx * qx + qz * qz)) * cy +
              2 * (qy * qz + qw * qx) * cz);
  }
  const S conj[4] = {qw, -qx, -qy, -qz}, arc_conj[4] = {arc[0], -arc[1], -arc[2], -arc[3]};
  S first[4], mix[4];
  qmul(conj, arc_conj, first);
  qmul(first, qd, mix);
  const S pi = S(3.14159265358979323846);  // math.pi
  S yaw = 2.0 * std::atan2(mix[3], mix[0]);  // about z, in (-2 pi, 2 pi]: wrap
  yaw = yaw > pi ? yaw - 2 * pi : (yaw < -pi ? yaw + 2 * pi : yaw);
  const S lim = std::min(g.max_yaw_rate, std::sqrt(2.0 * c.yaw_acceleration * std::abs(yaw)));
  rates[0] = std::min(std::max(p, -g.max_rate), g.max_rate);
  rates[1] = std::min(std::max(q_, -g.max_rate), g.max_rate);
  rates[2] = std::min(std::max(g.yaw_attitude * yaw, -lim), lim);
}

// Rate PI: torque = I (w_r e + integral) + omega x I omega, N*m, body frame.
template <typename S>
void torque(const ControlModel<S>& c, ControlMemory<S>& m, const S* x, const S* rates, S dt,
            S* tau) {
  const ControlGains<S>& g = c.gains;
  S* i = m.rate_integral;
  const S p = x[10], q = x[11], r = x[12];
  const S e[3] = {rates[0] - p, rates[1] - q, rates[2] - r};
  if (dt > 0) {
    const S k = g.rate * g.rate_integral * dt;
    for (int axis = 0; axis < 3; ++axis) {
      if (m.saturation[c.sat_index[axis]] * e[axis] <= 0.0) i[axis] += k * e[axis];
    }
  }
  const S a0 = g.rate * e[0] + i[0], a1 = g.rate * e[1] + i[1], a2 = g.rate * e[2] + i[2];
  const S* j = c.inertia;
  const S hx = j[0] * p + j[1] * q + j[2] * r, hy = j[3] * p + j[4] * q + j[5] * r;
  const S hz = j[6] * p + j[7] * q + j[8] * r;
  tau[0] = j[0] * a0 + j[1] * a1 + j[2] * a2 + q * hz - r * hy;
  tau[1] = j[3] * a0 + j[4] * a1 + j[5] * a2 + r * hx - p * hz;
  tau[2] = j[6] * a0 + j[7] * a1 + j[8] * a2 + p * hy - q * hx;
}

}  // namespace control_detail

// One cycle: x the flat plant state (13 + N: position, velocity, q, omega, ...), dt the
// control period in s (0: no integration); writes M commands (table axis order).
template <typename S>
void control_step(const ControlModel<S>& c, ControlMemory<S>& m, const S* x,
                  const ControlTarget<S>& t, S dt, S* command) {
  namespace d = control_detail;
  S f[3], rates[3], tau[3];
  d::force(c, m, x, t, dt, f);
  const S q[4] = {x[6], x[7], x[8], x[9]};
  const S qw = q[0], qx = q[1], qy = q[2], qz = q[3];
  const S z[3] = {2 * (qx * qz + qw * qy), 2 * (qy * qz - qw * qx), 1 - 2 * (qx * qx + qy * qy)};
  d::desired_attitude(c, t, f, m.desired);
  d::rate_setpoint(c, q, z, m.desired, rates);
  d::torque(c, m, x, rates, dt, tau);
  S b[3] = {0, 0, 0};
  if (c.fully_actuated) {  // R^T F: the body axes' world components are R's columns
    b[0] = (1 - 2 * (qy * qy + qz * qz)) * f[0] + 2 * (qx * qy + qw * qz) * f[1];
    b[0] += 2 * (qx * qz - qw * qy) * f[2];
    b[1] = 2 * (qx * qy - qw * qz) * f[0] + (1 - 2 * (qx * qx + qz * qz)) * f[1];
    b[1] += 2 * (qy * qz + qw * qx) * f[2];
    b[2] = z[0] * f[0] + z[1] * f[1] + z[2] * f[2];
  } else if (t.fixed) {  // attitude mode: hold the altitude when tilted
    b[2] = f[2] / std::max(z[2], S(0.5));
  } else {
    b[2] = z[0] * f[0] + z[1] * f[1] + z[2] * f[2];
  }
  const S physical[6] = {tau[0], tau[1], tau[2], b[0], b[1], b[2]};
  for (int k = 0; k < c.axes; ++k) command[k] = physical[c.source[k]] * c.inverse_scale[k];
}

// The windup flags of the next cycle (sim/controller.py windup_flags): the mixer's
// saturation, or none when no running motor is at a limit.
template <typename S>
void set_windup_flags(const ControlModel<S>& c, ControlMemory<S>& m, const signed char* saturation,
                      const signed char* motor_limit, int rotors) {
  bool limited = false;
  for (int i = 0; i < rotors; ++i) limited = limited || motor_limit[i] == 1 || motor_limit[i] == -1;
  for (int k = 0; k < c.axes; ++k) m.saturation[k] = limited ? saturation[k] : 0;
}

}  // namespace mixer_sim
