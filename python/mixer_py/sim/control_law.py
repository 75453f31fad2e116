"""The controller's law for one cycle, in plain floats (the closed loop's hot path).

Cascade (docs/simulation.md, "Closed loop"): position P -> limited velocity setpoint ->
velocity PI -> force (earth frame) -> desired attitude -> tilt-prioritised attitude P ->
rate PI -> torque = I alpha + omega x I omega; the physical wrench is divided by the table
scales. Integrators do not move the way the mixer reports their axis saturated. The data
types are in controller.py; frames and quaternions (q_world_body, [w, x, y, z]):
docs/conventions.md. Plain floats because numpy's per-call cost on 3-vectors dominates.
The closed loop runs this law's C++ twin (mixer_sim/control_law.hpp), which repeats every
operation in this order and so agrees bit for bit; hence sqrt(x*x + y*y) and not
math.hypot, whose rounding differs between CPython and the C library.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..airframe import Vector
from .controller import Controller, ControllerMemory, Quaternion, Setpoint, Target
from .rotation import quaternion_from_euler
from .vehicle import VehicleState


def control(
    controller: Controller,
    state: VehicleState,
    setpoint: Setpoint,
    memory: ControllerMemory | None = None,
    saturation: Sequence[int] | None = None,
    dt: float = 0.0,
) -> Vector:
    """The normalized mixer command (table axis order, unclamped: the mixer clamps)."""
    q = state.attitude if state.representation == "quaternion" else (
        quaternion_from_euler(state.attitude))  # fmt: skip
    flat = [*state.position.tolist(), *state.velocity.tolist(), *np.asarray(q).tolist(),
            *state.angular_velocity.tolist()]  # fmt: skip
    memory = ControllerMemory() if memory is None else memory
    flags = (0,) * len(controller.tables.axes) if saturation is None else saturation
    return np.array(control_step(controller, memory, flat, Target.of(setpoint), flags, dt))


def control_step(
    c: Controller,
    memory: ControllerMemory,
    x: Sequence[float],
    target: Target,
    saturation: Sequence[int],
    dt: float,
) -> list[float]:
    """One cycle in plain floats: x is the flat plant state (plant.STATE_LAYOUT), saturation
    the previous cycle's flags (windup_flags), dt the control period in s (0: no integration)."""
    fx, fy, fz = _force(c, memory, x, target, saturation, dt)
    qw, qx, qy, qz = x[6], x[7], x[8], x[9]
    z = (2 * (qx * qz + qw * qy), 2 * (qy * qz - qw * qx), 1 - 2 * (qx * qx + qy * qy))
    desired = _desired_attitude(c, target, fx, fy, fz)
    memory.desired = desired
    tx, ty, tz = _torque(c, memory, x, _rate_setpoint(c, (qw, qx, qy, qz), z, desired),
                         saturation, dt)  # fmt: skip
    if c.fully_actuated:  # R^T F: the body axes' world components are R's columns
        bx = (1 - 2 * (qy * qy + qz * qz)) * fx + 2 * (qx * qy + qw * qz) * fy
        bx += 2 * (qx * qz - qw * qy) * fz
        by = 2 * (qx * qy - qw * qz) * fx + (1 - 2 * (qx * qx + qz * qz)) * fy
        by += 2 * (qy * qz + qw * qx) * fz
        bz = z[0] * fx + z[1] * fy + z[2] * fz
    elif target.q_fixed is not None:  # attitude mode: hold the altitude when tilted
        bx, by, bz = 0.0, 0.0, fz / max(z[2], 0.5)
    else:
        bx, by, bz = 0.0, 0.0, z[0] * fx + z[1] * fy + z[2] * fz
    physical = (tx, ty, tz, bx, by, bz)
    return [physical[k] * inverse_scale for k, inverse_scale in c.source]


def _force(
    c: Controller, m: ControllerMemory, x: Sequence[float], t: Target, sat: Sequence[int],
    dt: float,
) -> tuple[float, float, float]:  # fmt: skip
    """Position P -> limited velocity setpoint -> velocity PI -> force in N (earth frame)."""
    g, i, mass = c.gains, m.velocity_integral, c.mass
    vz = min(max(g.position * (t.pz - x[2]) + t.vz, -g.max_descent), g.max_climb)
    ex = ey = 0.0
    if t.q_fixed is None:
        vx, vy = g.position * (t.px - x[0]) + t.vx, g.position * (t.py - x[1]) + t.vy
        speed = math.sqrt(vx * vx + vy * vy)  # not hypot: see the module docstring
        if speed > g.max_speed:
            vx, vy = vx * g.max_speed / speed, vy * g.max_speed / speed
        ex, ey = vx - x[3], vy - x[4]
    ez = vz - x[5]
    fx, fy = mass * (g.velocity * ex + i[0]), mass * (g.velocity * ey + i[1])
    fz = mass * (g.velocity * ez + i[2] + c.gravity)
    low = fz < g.min_thrust * mass * c.gravity
    fz = max(fz, g.min_thrust * mass * c.gravity)
    limit = min(c.lateral_force, fz * math.tan(g.max_tilt))
    horizontal = math.sqrt(fx * fx + fy * fy)
    clamped = horizontal > limit
    if clamped:
        fx, fy = fx * limit / horizontal, fy * limit / horizontal
    if dt > 0.0:
        k = g.velocity * g.velocity_integral * dt
        dz, dx, dy = k * ez, k * ex, k * ey
        thrust = sat[c.sat_index[5]]
        if not (dz * thrust > 0.0 or (low and dz < 0.0)):
            i[2] += dz
        if not ((clamped and dx * fx + dy * fy > 0.0) or _lateral_saturated(c, x, dx, dy, sat)):
            i[0] += dx
            i[1] += dy
    return (fx, fy, fz) if t.q_fixed is None else (0.0, 0.0, fz)


def _lateral_saturated(
    c: Controller, x: Sequence[float], dx: float, dy: float, sat: Sequence[int]
) -> bool:
    """Would the earth-frame increment (dx, dy) push a saturated axis further? Fully
    actuated: fx, fy; flat: +x (heading frame) needs +pitch, +y needs -roll."""
    qw, qx, qy, qz = x[6], x[7], x[8], x[9]
    hx, hy = 1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy + qw * qz)  # body x in the world
    norm = math.sqrt(hx * hx + hy * hy) or 1.0
    along, across = (hx * dx + hy * dy) / norm, (hx * dy - hy * dx) / norm
    s = c.sat_index
    if c.fully_actuated:
        return sat[s[3]] * along > 0.0 or sat[s[4]] * across > 0.0
    return sat[s[1]] * along > 0.0 or sat[s[0]] * -across > 0.0


def _desired_attitude(c: Controller, t: Target, fx: float, fy: float, fz: float) -> Quaternion:
    """q_world_body wanted: attitude mode's; level at the yaw (fully actuated); else the
    shortest tilt of e_z onto the force, after the yaw rotation."""
    if t.q_fixed is not None:
        return t.q_fixed
    if c.fully_actuated:
        return (t.yaw_c, 0.0, 0.0, t.yaw_s)
    n = math.sqrt(fx * fx + fy * fy + fz * fz)
    w, a, b = 1.0 + fz / n, -fy / n, fx / n  # (1 + e3.z, e3 x z): fz > 0, so w > 1
    k = 1.0 / math.sqrt(w * w + a * a + b * b)
    w, a, b = w * k, a * k, b * k
    return (w * t.yaw_c, a * t.yaw_c + b * t.yaw_s, b * t.yaw_c - a * t.yaw_s, w * t.yaw_s)


def _rate_setpoint(
    c: Controller, q: Quaternion, z: tuple[float, float, float], qd: Quaternion
) -> tuple[float, float, float]:
    """Tilt-prioritised attitude law, body rates in rad/s: p, q turn the body z axis the
    shortest way onto the desired one (gain attitude); r turns the yaw error left after
    that (gain yaw_attitude, at most the rate that yaw_acceleration can stop). A yaw
    error thus never turns the tilt correction, and the axes match the mixer's."""
    g, (qw, qx, qy, qz), (dw, dx, dy, dz) = c.gains, q, qd
    zd = (2 * (dx * dz + dw * dy), 2 * (dy * dz - dw * dx), 1 - 2 * (dx * dx + dy * dy))
    w = 1.0 + z[0] * zd[0] + z[1] * zd[1] + z[2] * zd[2]  # 1 + cos(tilt error)
    cx, cy = z[1] * zd[2] - z[2] * zd[1], z[2] * zd[0] - z[0] * zd[2]
    cz = z[0] * zd[1] - z[1] * zd[0]  # z x zd = sin(tilt error) * axis, world frame
    if w < 1e-6:  # upside down: no shortest rotation; roll over at the rate limit
        arc, p, q_ = (0.0, 1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy + qw * qz),
                      2 * (qx * qz - qw * qy)), g.max_rate, 0.0  # fmt: skip
    else:  # R^T (z x zd): body x and y axes (columns of R) dotted with it
        n = math.sqrt(w * w + cx * cx + cy * cy + cz * cz)
        arc, k = (w / n, cx / n, cy / n, cz / n), 2.0 * g.attitude / n
        p = k * ((1 - 2 * (qy * qy + qz * qz)) * cx + 2 * (qx * qy + qw * qz) * cy
                 + 2 * (qx * qz - qw * qy) * cz)  # fmt: skip
        q_ = k * (2 * (qx * qy - qw * qz) * cx + (1 - 2 * (qx * qx + qz * qz)) * cy
                  + 2 * (qy * qz + qw * qx) * cz)  # fmt: skip
    mix = _qmul(_qmul((qw, -qx, -qy, -qz), (arc[0], -arc[1], -arc[2], -arc[3])), qd)
    yaw = 2.0 * math.atan2(mix[3], mix[0])  # about z, in (-2 pi, 2 pi]: wrap
    yaw = yaw - 2 * math.pi if yaw > math.pi else (yaw + 2 * math.pi if yaw < -math.pi else yaw)
    lim = min(g.max_yaw_rate, math.sqrt(2.0 * c.yaw_acceleration * abs(yaw)))
    rate = g.max_rate
    return (min(max(p, -rate), rate), min(max(q_, -rate), rate),
            min(max(g.yaw_attitude * yaw, -lim), lim))  # fmt: skip


def _torque(
    c: Controller, m: ControllerMemory, x: Sequence[float], rates: tuple[float, float, float],
    sat: Sequence[int], dt: float,
) -> tuple[float, float, float]:  # fmt: skip
    """Rate PI: torque = I (w_r e + integral) + omega x I omega, N*m, body frame."""
    g, i, s = c.gains, m.rate_integral, c.sat_index
    p, q, r = x[10], x[11], x[12]
    e0, e1, e2 = rates[0] - p, rates[1] - q, rates[2] - r
    if dt > 0.0:
        k = g.rate * g.rate_integral * dt
        for axis, error in ((0, e0), (1, e1), (2, e2)):
            if sat[s[axis]] * error <= 0.0:
                i[axis] += k * error
    a0, a1, a2 = g.rate * e0 + i[0], g.rate * e1 + i[1], g.rate * e2 + i[2]
    j = c.inertia
    hx, hy, hz = j[0] * p + j[1] * q + j[2] * r, j[3] * p + j[4] * q + j[5] * r, (
        j[6] * p + j[7] * q + j[8] * r)  # fmt: skip
    return (j[0] * a0 + j[1] * a1 + j[2] * a2 + q * hz - r * hy,
            j[3] * a0 + j[4] * a1 + j[5] * a2 + r * hx - p * hz,
            j[6] * a0 + j[7] * a1 + j[8] * a2 + p * hy - q * hx)  # fmt: skip


def _qmul(a: Sequence[float], b: Sequence[float]) -> Quaternion:
    """Hamilton product a * b (scalar first)."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)  # fmt: skip
