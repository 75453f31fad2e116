"""The pybind11 boundary of the C++ mixer (mixer_py._core.Mixer): size dispatch, input
validation (ValueError), dtype handling, and state carried across calls."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from conftest import PX4_QUAD_X_MIX, px4_quad_x_mixer
from mixer_py import _core

AXES6 = ["roll", "pitch", "yaw", "fx", "fy", "thrust"]


@pytest.mark.parametrize("n", range(1, 17))
def test_every_size_and_axis_subset_mixes(n: int) -> None:
    rng = np.random.default_rng(n)
    for m in range(1, 7):
        axes = [AXES6[a] for a in sorted(rng.choice(6, size=m, replace=False))]
        mix = rng.uniform(-1, 1, size=(n, m))
        mixer = _core.Mixer(axes, mix, np.linalg.pinv(mix), -np.ones(n), np.ones(n))
        mixer.algorithm = "clip"
        assert (mixer.rotor_count, mixer.axis_count) == (n, m)
        assert mixer.instance_axes == (4 if m <= 4 else 6)  # Mixer<N, 4> or Mixer<N, 6>
        commands = rng.uniform(0, 0.05, size=(50, m))
        out = mixer.mix_batch(commands)
        assert out.outputs.shape == (50, n) and out.achieved.shape == (50, m)
        np.testing.assert_allclose(out.outputs, commands @ mix.T, atol=1e-6)
        achieved = out.thrust.astype(float) @ np.linalg.pinv(mix).T
        np.testing.assert_allclose(out.achieved, achieved, atol=1e-6)
        if n >= m:  # full column rank: pinv(mix) @ mix = I
            np.testing.assert_allclose(out.achieved, commands, atol=1e-5)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"mix": np.ones((4, 3))}, "mix must have shape"),
        ({"effectiveness": np.ones((4, 3))}, "effectiveness must have shape"),
        ({"output_min": np.zeros(3)}, "output_min must have shape"),
        ({"output_max": np.array([1, 1, 1, np.nan])}, "output_max must be finite"),
        ({"mix": np.full((4, 4), np.inf)}, "mix must be finite"),
        ({"mix": np.full((4, 4), 1e300)}, "mix must be finite"),
        ({"output_min": np.full(4, 2.0)}, "output_min <= output_max"),
        ({"axes": ["pitch", "roll", "yaw", "thrust"]}, "in order"),
        ({"axes": ["roll", "pitch", "yaw", "z"]}, "roll, pitch, yaw, fx, fy, thrust"),
        ({"axes": []}, "axis count M must be in [1, 6]"),
        ({"scales": np.ones(3)}, "scales must have shape"),
    ],
)
def test_bad_tables_raise_value_error(kwargs: dict[str, object], message: str) -> None:
    args: dict[str, object] = {
        "axes": ["roll", "pitch", "yaw", "thrust"],
        "mix": PX4_QUAD_X_MIX,
        "effectiveness": np.linalg.pinv(PX4_QUAD_X_MIX),
        "output_min": np.zeros(4),
        "output_max": np.ones(4),
    }
    args.update(kwargs)
    with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("]", r"\]")):
        _core.Mixer(**args)  # type: ignore[arg-type]


def test_rotor_count_out_of_range_raises() -> None:
    mix = np.ones((17, 1))
    with pytest.raises(ValueError, match=r"N in \[1, 16\]"):
        _core.Mixer(["thrust"], mix, mix.T, np.zeros(17), np.ones(17))


@pytest.mark.parametrize(
    ("name", "value", "message"),
    [
        ("airmode", 3, "airmode must be 0, 1 or 2"),
        ("airmode", -1, "airmode must be 0, 1 or 2"),
        ("algorithm", "wls", "'clip', 'px4', 'px4-ca' or 'prioritized'"),
        ("thrust_model_factor", 1.5, "thrust_model_factor must be in"),
        ("thrust_model_factor", float("nan"), "thrust_model_factor must be in"),
        ("idle", 1.0, "idle must be in"),
        ("slew_rate", -1.0, "slew_rate"),
        ("slew_rate", float("inf"), "slew_rate"),
        ("yaw_headroom", -0.1, "yaw_headroom"),
    ],
)
def test_bad_config_raises_and_keeps_the_old_value(name: str, value: object, message: str) -> None:
    mixer = px4_quad_x_mixer()
    before = getattr(mixer, name)
    with pytest.raises(ValueError, match=message):
        setattr(mixer, name, value)
    assert getattr(mixer, name) == before


def test_config_round_trips_in_float32() -> None:
    mixer = px4_quad_x_mixer(
        algorithm="clip", airmode=2, thrust_model_factor=0.3, idle=0.1, slew_rate=7.5
    )
    assert (mixer.algorithm, mixer.airmode) == ("clip", 2)
    assert mixer.thrust_model_factor == np.float32(0.3) and mixer.idle == np.float32(0.1)
    assert mixer.slew_rate == 7.5 and mixer.yaw_headroom == np.float32(0.15)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda m: m.mix_one(np.zeros(3)), r"shape \(M,\) with M = 4"),
        (lambda m: m.mix_one(np.zeros((1, 4))), r"shape \(M,\)"),
        (lambda m: m.mix_batch(np.zeros(4)), r"shape \(K, M\)"),
        (lambda m: m.mix_batch(np.zeros((5, 5))), r"shape \(K, M\)"),
        (lambda m: m.mix_batch(np.zeros((5, 4)), -0.01), "dt must be finite and >= 0"),
        (lambda m: m.mix_one(np.zeros(4), float("nan")), "dt must be finite"),
        (lambda m: m.mix_one(["a", "b", "c", "d"]), "numeric array"),
        (lambda m: m.set_stopped([True, False]), "N = 4 entries"),
        (lambda m: m.set_stopped(16), r"\[0, 2\*\*N\)"),
    ],
)
def test_bad_calls_raise_value_error(call: Callable[[_core.Mixer], object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        call(px4_quad_x_mixer())


def test_float64_and_float32_commands_agree_and_huge_values_clamp() -> None:
    rng = np.random.default_rng(0)
    commands = rng.uniform(-1.5, 1.5, size=(500, 4))
    a = px4_quad_x_mixer().mix_batch(commands)
    b = px4_quad_x_mixer().mix_batch(commands.astype(np.float32))
    c = px4_quad_x_mixer().mix_batch(np.asfortranarray(commands.astype(np.float32)))
    for x, y in ((a, b), (a, c)):
        for field in x._fields:
            np.testing.assert_array_equal(getattr(x, field), getattr(y, field))
    huge = px4_quad_x_mixer().mix_one(
        [1e300, 0.0, 0.0, 1e300]
    )  # finite: a clamped demand, not invalid
    assert huge.flags == 0 and huge.saturation[0] == 1
    np.testing.assert_array_equal(
        huge.outputs, px4_quad_x_mixer().mix_one([1.0, 0.0, 0.0, 1.0]).outputs
    )
    inf = px4_quad_x_mixer().mix_one([np.inf, 0.0, 0.0, 0.5])
    assert inf.flags == _core.FLAG_INPUT_INVALID and inf.saturation[0] == 0


def test_state_carries_across_calls_and_reset_forgets_it() -> None:
    rng = np.random.default_rng(1)
    commands = rng.uniform(0, 1, size=(400, 4))
    whole = px4_quad_x_mixer(slew_rate=10.0).mix_batch(commands, 0.004)
    split = px4_quad_x_mixer(slew_rate=10.0)
    first, second = split.mix_batch(commands[:150], 0.004), split.mix_batch(commands[150:], 0.004)
    np.testing.assert_array_equal(np.vstack([first.outputs, second.outputs]), whole.outputs)
    one = px4_quad_x_mixer(slew_rate=10.0)
    rows = np.array([one.mix_one(c, 0.004).outputs for c in commands[:20]])
    np.testing.assert_array_equal(rows, whole.outputs[:20])
    split.reset()  # the next cycle is not slew-limited again
    again = split.mix_batch(commands[:1], 0.004)
    np.testing.assert_array_equal(again.outputs, whole.outputs[:1])
    assert np.any(np.abs(whole.outputs[1] - whole.outputs[0]) > 0.039)


def test_set_stopped_accepts_bools_and_bit_masks() -> None:
    mixer = px4_quad_x_mixer()
    mixer.set_stopped([False, True, False, True])
    assert mixer.stopped == [False, True, False, True]
    mixer.set_stopped(np.array([True, False, False, False]))
    assert mixer.stopped == [True, False, False, False]
    mixer.set_stopped(0b0110)
    assert mixer.stopped == [False, True, True, False]
    out = mixer.mix_one([0.0, 0.0, 0.0, 0.6])
    np.testing.assert_array_equal(out.outputs, np.array([0.6, 0.0, 0.0, 0.6], dtype=np.float32))
    np.testing.assert_array_equal(out.motor_limit, [0, 2, 2, 0])
    mixer.reset()  # the stopped mask is an operator setting: reset keeps it
    assert mixer.stopped == [False, True, True, False]


def test_results_are_named_tuples_of_the_documented_dtypes() -> None:
    out = px4_quad_x_mixer().mix_batch(np.zeros((3, 4)))
    assert isinstance(out, tuple) and out._fields == _core.MixOutput._fields
    dtypes = [np.float32] * 4 + [np.int8, np.int8, np.uint32]
    assert [a.dtype for a in out] == dtypes
    assert [a.shape for a in out] == [(3, 4)] * 6 + [(3,)]
    empty = px4_quad_x_mixer().mix_batch(np.zeros((0, 4)))
    assert empty.outputs.shape == (0, 4) and empty.flags.shape == (0,)


def test_stopping_a_motor_is_immediate_and_not_a_slew_event() -> None:
    mixer = px4_quad_x_mixer(algorithm="clip", slew_rate=10.0)  # 0.1 per 10 ms cycle
    hover = np.array([0.0, 0.0, 0.0, 0.5])
    for _ in range(10):
        settled = mixer.mix_one(hover, 0.01)
    assert settled.flags == 0
    mixer.set_stopped([True, False, False, False])
    out = mixer.mix_one(hover, 0.01)  # motor 0: 0.5 -> 0 at once; the others do not move
    np.testing.assert_array_equal(out.outputs, np.array([0.0, 0.5, 0.5, 0.5], dtype=np.float32))
    assert out.flags == 0
    mixer.set_stopped([False] * 4)
    restart = mixer.mix_one(hover, 0.01)  # restarting motor 0 ramps up from 0
    np.testing.assert_allclose(restart.outputs, [0.1, 0.5, 0.5, 0.5], atol=1e-6)
    assert restart.flags == _core.FLAG_SLEW_LIMITED


def test_a_move_of_exactly_one_slew_step_is_not_limited() -> None:
    # float32: 0.18 - 0.06 == 30 * 0.004 == 0.120000005, but 0.18 - 0.120000005 rounds to
    # 0.060000002: clamping to previous - step would land beside the target and flag a limit.
    mixer = px4_quad_x_mixer(algorithm="clip", slew_rate=30.0)
    thrust = np.array([0.06, 0.18, 0.06, 0.18], dtype=np.float32)
    commands = np.zeros((4, 4), dtype=np.float32)
    commands[:, 3] = thrust
    out = mixer.mix_batch(commands, 0.004)
    np.testing.assert_array_equal(out.outputs, np.repeat(thrust[:, None], 4, axis=1))
    np.testing.assert_array_equal(out.flags, [0, 0, 0, 0])


def test_a_result_block_is_reused_only_once_nothing_refers_to_it() -> None:
    # mix_batch takes its last result block again when every array of that result is gone
    # (bind_mixer_run.cpp): a result still held, or a view of one, is never written over.
    rng = np.random.default_rng(7)
    first, second = (rng.uniform(-1.0, 1.0, (64, 4)).astype(np.float32) for _ in range(2))
    mixer = px4_quad_x_mixer()
    expected = {name: px4_quad_x_mixer().mix_batch(c).outputs for name, c in
                (("first", first), ("second", second))}  # fmt: skip
    held = mixer.mix_batch(first)
    view = mixer.mix_batch(first).motor_limit[::2]  # its result dropped, a view kept
    limits = view.copy()
    again = mixer.mix_batch(second)
    assert np.array_equal(held.outputs, expected["first"])
    assert np.array_equal(view, limits)
    assert np.array_equal(again.outputs, expected["second"])
    pointer = again.outputs.ctypes.data
    del again
    reused = mixer.mix_batch(first)  # nothing refers to the last block: taken again
    assert reused.outputs.ctypes.data == pointer
    assert np.array_equal(reused.outputs, expected["first"])
    assert np.array_equal(held.outputs, expected["first"]) and np.array_equal(view, limits)


# Set on a Mixer before its final config: a stale engine (a config set that did not reach it,
# or one that left state behind, e.g. the prioritized tables) would show in the results.
HISTORY = {"algorithm": "prioritized", "airmode": 1, "idle": 0.1, "slew_rate": 1.0,
           "thrust_model_factor": 0.5, "yaw_headroom": 0.5, "budget": 0.2, "yaw_reserve": 0.3,
           "order": ["yaw", "force", "thrust", "attitude"]}  # fmt: skip


@pytest.mark.parametrize("axes", [[*AXES6[:3], "thrust"], AXES6, ["roll", "pitch", "thrust"]])
@pytest.mark.parametrize(
    "config",
    [{"algorithm": "clip", "slew_rate": 0.0}, {"algorithm": "px4", "airmode": 2, "idle": 0.05},
     {"algorithm": "px4-ca", "thrust_model_factor": 0.3},
     {"algorithm": "prioritized", "order": ["thrust", "attitude", "yaw", "force"]}],
    ids=lambda c: c["algorithm"],
)  # fmt: skip
def test_the_mixer_is_built_once_and_every_config_set_reaches_it(
    axes: list[str], config: dict[str, object]
) -> None:
    # The binding builds its Mixer<N, M> in the constructor (mixer_engine.hpp) and applies
    # config sets to it; cycles, masks and resets build none. Whatever the config history,
    # the results equal, bit for bit, those of a Mixer<N, M> built for the final config (the
    # rebuild a set makes while a FailoverMixer shares the engine), with the state carried
    # from mix_one calls into a mix_batch as within one batch.
    rng = np.random.default_rng(len(axes))
    n, m = 8, len(axes)
    mix = rng.uniform(-1, 1, (n, m))
    mix[:, -1] = rng.uniform(0.5, 1.0, n)
    commands = np.column_stack([rng.uniform(-0.6, 0.6, (40, m - 1)), rng.uniform(0.1, 0.9, 40)])

    def make(*settings: dict[str, object]) -> _core.Mixer:
        mixer = _core.Mixer(axes, mix, np.linalg.pinv(mix), np.zeros(n), np.ones(n))
        for values in settings:
            for name, value in values.items():
                setattr(mixer, name, value)
        return mixer

    defaults = make()
    final = {name: getattr(defaults, name) for name in HISTORY} | {"slew_rate": 20.0} | config
    before = _core.Mixer._builds()
    mixer, reference, history = make(HISTORY, final), make(final), make(HISTORY)
    assert _core.Mixer._builds() == before + 3  # the constructors; the sets build none
    shared = _core.FailoverMixer(reference, [reference] * n)
    reference.idle = reference.idle  # shared with `shared`: a Mixer<N, M> built for `final`
    assert _core.Mixer._builds() == before + 4
    del shared
    for mask in (0, 1 << 2):
        for x in (mixer, reference, history):
            x.reset()
            x.set_stopped(mask)
        rows = [mixer.mix_one(c, 0.01) for c in commands[:10]]
        got = {name: np.vstack([getattr(r, name) for r in rows]) for name in rows[0]._fields}
        rest = mixer.mix_batch(commands[10:], 0.01)._asdict()
        want = reference.mix_batch(commands, 0.01)._asdict()
        for name, value in got.items():
            both = np.concatenate([value.reshape(10, -1), rest[name].reshape(30, -1)])
            assert np.array_equal(both, want[name].reshape(40, -1)), (mask, name)
        assert not np.array_equal(history.mix_batch(commands, 0.01).outputs, want["outputs"])
    assert _core.Mixer._builds() == before + 4
