"""The C++ px4 algorithm against PX4's published legacy quad-X behaviour
(MultirotorMixer: mix_airmode_disabled / _rp / _rpy, mix_yaw; docs/mixer.md section 3).

Table: PX4's quad_x, motors front_right, rear_left, front_left, rear_right; axes roll,
pitch, yaw, thrust; effectiveness = pinv(mix). Expected outputs are worked out by hand from
the algorithm in the comments (r = 0.707107, col(thrust) = 1, col(yaw) = [1, 1, -1, -1]).
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.typing import NDArray

from conftest import px4_quad_x_mixer
from mixer_py import _core

R = 0.707107  # the entries of PX4_QUAD_X_MIX, for the worked cases below
ROLL, PITCH, YAW, THRUST = range(4)


def quad_x(algorithm: str = "px4", airmode: int = 0) -> _core.Mixer:
    mixer: _core.Mixer = px4_quad_x_mixer(algorithm=algorithm, airmode=airmode)
    return mixer


def command(
    roll: float = 0.0, pitch: float = 0.0, yaw: float = 0.0, thrust: float = 0.0
) -> NDArray[np.float64]:
    return np.array([roll, pitch, yaw, thrust])


def test_full_yaw_at_full_thrust_keeps_30_percent_yaw() -> None:
    # x = 1 + col(yaw) = [2, 2, 0, 0]. mix_yaw: desaturate(yaw, 0, 1.15): k = 1.15 - 2 =
    # -0.85 -> [1.15, 1.15, 0.85, 0.85]; desaturate(thrust, reduce_only): k = -0.15 ->
    # [1, 1, 0.7, 0.7]: PX4's "30 % yaw" at full thrust from the 0.15 headroom.
    out = quad_x().mix_one(command(yaw=1.0, thrust=1.0))
    np.testing.assert_allclose(out.outputs, [1.0, 1.0, 0.7, 0.7], atol=1e-6)
    np.testing.assert_allclose(out.achieved[YAW], 0.15, atol=1e-6)  # E_yaw = [1,1,-1,-1] / 4
    assert out.saturation[YAW] == 1
    np.testing.assert_array_equal(out.motor_limit, [1, 1, 0, 0])


def test_yaw_headroom_is_what_buys_the_yaw() -> None:
    # Headroom 0: desaturate(yaw, 0, 1) takes k = 1 - 2 = -1, all of the yaw: [1, 1, 1, 1].
    mixer = quad_x()
    mixer.yaw_headroom = 0.0
    out = mixer.mix_one(command(yaw=1.0, thrust=1.0))
    np.testing.assert_allclose(out.outputs, [1.0, 1.0, 1.0, 1.0], atol=1e-6)


@pytest.mark.parametrize(
    ("algorithm", "airmode"), [("clip", 0), ("px4", 0), ("px4", 1), ("px4", 2)]
)
def test_collective_sweep_outputs_equal_thrust(algorithm: str, airmode: int) -> None:
    thrust = np.linspace(0.0, 1.0, 101)
    commands = np.zeros((thrust.size, 4))
    commands[:, THRUST] = thrust
    out = quad_x(algorithm, airmode).mix_batch(commands)
    np.testing.assert_allclose(out.outputs, np.repeat(thrust[:, None], 4, axis=1), atol=1e-7)
    np.testing.assert_allclose(out.achieved[:, THRUST], thrust, atol=1e-6)
    assert np.all(out.saturation == 0)


def test_full_roll_at_half_thrust() -> None:
    # x = 0.5 + col(roll) = [-0.207107, 1.207107, 1.207107, -0.207107].
    # desaturate(thrust, reduce_only): k = +0.207107 (motors 0, 3) and -0.207107 (1, 2),
    # k1 = 0, nothing moves. desaturate(roll): every motor gives k = -0.292893 (e.g.
    # (0 + 0.207107) / -0.707107), k1 = -0.292893 -> [0, 1, 1, 0], k2 = 0; pitch and yaw
    # change nothing. Roll 0.707107 of 1 is delivered, thrust 0.5 kept.
    out = quad_x().mix_one(command(roll=1.0, thrust=0.5))
    np.testing.assert_allclose(out.outputs, [0.0, 1.0, 1.0, 0.0], atol=1e-6)
    np.testing.assert_allclose(out.achieved, [R, 0.0, 0.0, 0.5], atol=1e-6)
    np.testing.assert_array_equal(out.saturation, [1, 0, 0, 0])


def test_full_roll_at_full_thrust() -> None:
    # x = 1 + col(roll) = [0.292893, 1.707107, 1.707107, 0.292893].
    # desaturate(thrust, reduce_only): k1 = 1 - 1.707107 = -0.707107 (allowed: a reduction)
    # -> [-0.414214, 1, 1, -0.414214]; second pass k2 = 0.5 * 0.414214 = 0.207107 ->
    # [-0.207107, 1.207107, 1.207107, -0.207107]; desaturate(roll) as at half thrust ->
    # [0, 1, 1, 0]. PX4 trades thrust (1 -> 0.5) to keep 70.7 % of the roll.
    out = quad_x().mix_one(command(roll=1.0, thrust=1.0))
    np.testing.assert_allclose(out.outputs, [0.0, 1.0, 1.0, 0.0], atol=1e-6)
    np.testing.assert_allclose(out.achieved, [R, 0.0, 0.0, 0.5], atol=1e-6)
    np.testing.assert_array_equal(out.saturation, [1, 0, 0, 1])
    # clip, by contrast, keeps the collective and loses more roll: [0.292893, 1, 1, 0.292893]
    clip = quad_x("clip").mix_one(command(roll=1.0, thrust=1.0))
    np.testing.assert_allclose(clip.outputs, [1 - R, 1.0, 1.0, 1 - R], atol=1e-6)


def test_airmode_0_delivers_no_roll_at_zero_collective() -> None:
    # x = 0.5 col(roll) = [-0.353553, 0.353553, 0.353553, -0.353553]; desaturate(thrust,
    # reduce_only): k1 = +0.353553 > 0, refused; desaturate(roll): k1 = -0.5 -> x = 0.
    out = quad_x(airmode=0).mix_one(command(roll=0.5))
    np.testing.assert_allclose(out.outputs, 0.0, atol=1e-7)
    np.testing.assert_allclose(out.achieved[ROLL], 0.0, atol=1e-7)
    assert out.saturation[ROLL] == 1


@pytest.mark.parametrize("airmode", [1, 2])
def test_airmodes_1_and_2_raise_thrust_for_roll(airmode: int) -> None:
    # desaturate(thrust): k1 = +0.353553 -> [0, 0.707107, 0.707107, 0], k2 = 0.
    out = quad_x(airmode=airmode).mix_one(command(roll=0.5))
    np.testing.assert_allclose(out.outputs, [0.0, 2 * 0.353553, 2 * 0.353553, 0.0], atol=1e-6)
    np.testing.assert_allclose(out.achieved, [0.5, 0.0, 0.0, 0.353553], atol=1e-6)
    np.testing.assert_array_equal(out.saturation, [0, 0, 0, -1])  # thrust went up


@pytest.mark.parametrize(("airmode", "delivered"), [(0, 0.0), (1, 0.0), (2, 0.5)])
def test_only_airmode_2_raises_thrust_for_yaw(airmode: int, delivered: float) -> None:
    # Airmodes 0, 1: mix_yaw adds 0.5 col(yaw) = [0.5, 0.5, -0.5, -0.5] and desaturate(yaw)
    # takes k1 = (0 + 0.5) / -1 = -0.5 away. Airmode 2: desaturate(thrust) first, k1 = +0.5
    # -> [1, 1, 0, 0], all of the yaw at thrust 0.5.
    out = quad_x(airmode=airmode).mix_one(command(yaw=0.5))
    np.testing.assert_allclose(out.achieved[YAW], delivered, atol=1e-6)
    np.testing.assert_allclose(out.achieved[THRUST], delivered, atol=1e-6)
    expected = [1.0, 1.0, 0.0, 0.0] if airmode == 2 else [0.0] * 4
    np.testing.assert_allclose(out.outputs, expected, atol=1e-6)


def test_full_roll_at_zero_collective_in_airmode_1() -> None:
    # desaturate(thrust): k1 = 0.707107 -> [0, 1.414214, 1.414214, 0]; k2 = 0.5 (1 - 1.414214)
    # = -0.207107 -> [-0.207107, 1.207107, 1.207107, -0.207107]. mix_yaw (yaw 0): the yaw
    # and thrust gains cancel (+-0.207107, +-0.057107), final clip -> [0, 1, 1, 0].
    out = quad_x(airmode=1).mix_one(command(roll=1.0))
    np.testing.assert_allclose(out.outputs, [0.0, 1.0, 1.0, 0.0], atol=1e-6)
    np.testing.assert_allclose(out.achieved[[ROLL, THRUST]], [R, 0.5], atol=1e-6)
