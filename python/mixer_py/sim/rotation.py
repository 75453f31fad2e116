"""Attitude: unit quaternions and the paper's Euler angles (eqs. 2-6).

Conventions (docs/conventions.md): quaternions are scalar-first Hamilton `[w, x, y, z]`
and mean q_world_body; `R_world_body` maps body (FLU) vectors into the z-up earth frame.
Euler angles `[roll, pitch, yaw]` (rad) are the paper's Z-Y-X sequence: eq. 2 gives
R_world_body = R^T(yaw, Z) R^T(pitch, Y) R^T(roll, X), with the frame rotations of
eqs. 3-5, i.e. the active rotations Rz(yaw) Ry(pitch) Rx(roll).
"""

from __future__ import annotations

import math

import numpy as np

from ..airframe import Vector


def cross(a: Vector, b: Vector) -> Vector:
    """a x b of two 3-vectors (np.cross costs ten times more on this size)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def quaternion_product(a: Vector, b: Vector) -> Vector:
    """Hamilton product a * b of two scalar-first quaternions."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ]
    )


def quaternion_rate(q: Vector, omega_body: Vector) -> Vector:
    """q_dot = q * [0, omega_B] / 2 for q_world_body and the body rate in rad/s (eq. 1)."""
    return 0.5 * quaternion_product(q, np.array([0.0, *omega_body]))


def rotation_from_quaternion(q: Vector) -> Vector:
    """R_world_body (3x3) of a unit quaternion q_world_body."""
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def rotation_from_euler(euler: Vector) -> Vector:
    """R_world_body of [roll, pitch, yaw] in rad: Rz(yaw) Ry(pitch) Rx(roll) (eq. 2)."""
    cr, sr = math.cos(euler[0]), math.sin(euler[0])
    cp, sp = math.cos(euler[1]), math.sin(euler[1])
    cy, sy = math.cos(euler[2]), math.sin(euler[2])
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def euler_rate_matrix(euler: Vector) -> Vector:
    """Omega_B (3x3): [roll, pitch, yaw]_dot = Omega_B omega_B (eq. 1).

    The inverse of eq. 6's Omega_B^-1 = [[1, 0, -s_p], [0, c_r, s_r c_p], [0, -s_r, c_r c_p]];
    singular at pitch = +-90 deg (1 / cos(pitch)).
    """
    cr, sr = math.cos(euler[0]), math.sin(euler[0])
    cp, tp = math.cos(euler[1]), math.tan(euler[1])
    return np.array([[1.0, sr * tp, cr * tp], [0.0, cr, -sr], [0.0, sr / cp, cr / cp]])


def quaternion_from_euler(euler: Vector) -> Vector:
    """q_world_body of [roll, pitch, yaw] in rad: qz(yaw) * qy(pitch) * qx(roll)."""
    cr, sr = math.cos(euler[0] / 2), math.sin(euler[0] / 2)
    cp, sp = math.cos(euler[1] / 2), math.sin(euler[1] / 2)
    cy, sy = math.cos(euler[2] / 2), math.sin(euler[2] / 2)
    return np.array(
        [
            cy * cp * cr + sy * sp * sr,
            cy * cp * sr - sy * sp * cr,
            cy * sp * cr + sy * cp * sr,
            sy * cp * cr - cy * sp * sr,
        ]
    )


def euler_from_quaternion(q: Vector) -> Vector:
    """[roll, pitch, yaw] in rad (pitch in [-90, 90] deg) of a unit q_world_body."""
    w, x, y, z = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - x * z))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.array([roll, pitch, yaw])
