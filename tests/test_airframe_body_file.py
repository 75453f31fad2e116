"""`--body FILE` (airframe/body_file.py): a PX4 geometry or parameter file with a body file
is the native airframe of the same rotors and the same [body] and [propulsion], in every
command that needs a body; without one those commands name --body; the body file is read by
the native reader's code (its errors are in tests/data/bad_inputs/body)."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from conftest import AIRFRAMES, PX4_GEOMETRIES
from mixer_py import load_airframe
from mixer_py.cli import main

BODY = AIRFRAMES / "bodies" / "hummingbird.toml"
PX4_QUAD_X = PX4_GEOMETRIES / "quad_x.toml"
# PX4's quad_x rotors in the native Cartesian form: position [x, -y, -z] of PX4's FRD
# (docs/airframe-format.md), spins as PX4's directions.
PX4_QUAD_X_ROTORS = """
[[rotors]]
name = "front_right"
position = [0.707107, -0.707107, 0.0]
spin = "CCW"
[[rotors]]
name = "rear_left"
position = [-0.707107, 0.707107, 0.0]
spin = "CCW"
[[rotors]]
name = "front_left"
position = [0.707107, 0.707107, 0.0]
spin = "CW"
[[rotors]]
name = "rear_right"
position = [-0.707107, -0.707107, 0.0]
spin = "CW"
"""
AERODYNAMIC = re.compile(r"^(c_D[xyz]|k_d|k_z|k_h|k_flap) = .*$", re.MULTILINE)


def cli_json(capsys: pytest.CaptureFixture[str], *argv: str | Path) -> Any:
    code = main([str(a) for a in argv] + ["--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    return json.loads(out)


def numbers(value: Any) -> list[float]:
    """Every number in a JSON value, in order (names and paths left out)."""
    if isinstance(value, dict):
        return [x for k in sorted(value) if k not in ("name", "source_file")
                for x in numbers(value[k])]  # fmt: skip
    if isinstance(value, list):
        return [x for v in value for x in numbers(v)]
    return [float(value)] if isinstance(value, int | float) and not isinstance(value, bool) else []


@pytest.fixture(scope="module")
def native_of_px4_quad_x(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The body file's tables and PX4 quad_x's rotors, written as one native airframe."""
    path = tmp_path_factory.mktemp("body") / "px4_quad_x_native.toml"
    path.write_text('name = "quad_x"\n' + BODY.read_text() + PX4_QUAD_X_ROTORS)
    return path


@pytest.fixture(scope="module")
def quad_x_params(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """airframes/quad_x.toml exported as PX4 parameters, and quad_x without its
    aerodynamic terms (a body file has none): the same vehicle."""
    root = tmp_path_factory.mktemp("params")
    params = root / "quad_x.params"
    argv = ["export", str(AIRFRAMES / "quad_x.toml"), "--to", "px4-params", "-o", str(params)]
    assert main(argv) == 0
    native = root / "quad_x_still_air.toml"
    native.write_text(AERODYNAMIC.sub("", (AIRFRAMES / "quad_x.toml").read_text()))
    return params, native


def test_px4_geometry_with_a_body_is_the_native_airframe(native_of_px4_quad_x):
    px4 = load_airframe(PX4_QUAD_X, BODY)
    native = load_airframe(native_of_px4_quad_x)
    assert px4.source_format == "px4-geometry" and px4.body is not None
    assert native.body is not None
    assert px4.body.mass == native.body.mass == 0.68
    np.testing.assert_array_equal(px4.body.inertia, native.body.inertia)
    for a, b in zip(px4.rotors, native.rotors, strict=True):
        np.testing.assert_allclose(a.position, b.position, rtol=0, atol=1e-15)
        assert (a.spin, a.k_f, a.k_tau, a.omega_max, a.J_TP, a.motor_time_constant) == (
            b.spin, b.k_f, b.k_tau, b.omega_max, b.J_TP, b.motor_time_constant)  # fmt: skip


@pytest.mark.parametrize("command", ["info", "energy", "analyze"])
def test_px4_geometry_with_a_body_reports_as_the_native_airframe(
    command, native_of_px4_quad_x, capsys
):
    px4 = cli_json(capsys, command, PX4_QUAD_X, "--body", BODY)
    native = cli_json(capsys, command, native_of_px4_quad_x)
    assert len(numbers(px4)) > 5
    np.testing.assert_allclose(numbers(px4), numbers(native), rtol=1e-9, atol=1e-12)


def test_hover_and_energy_equal_airframes_quad_x(capsys):
    """A symmetric X quad hovers at one speed whatever its arm (PX4's 1 m, quad_x's 0.17 m):
    the same hover speeds and energy figures as airframes/quad_x.toml, whose body the body
    file holds."""
    px4 = cli_json(capsys, "info", PX4_QUAD_X, "--body", BODY)
    native = cli_json(capsys, "info", AIRFRAMES / "quad_x.toml")
    np.testing.assert_allclose(px4["hover"]["omega"], native["hover"]["omega"], rtol=1e-9)
    assert px4["thrust_to_weight"] == pytest.approx(native["thrust_to_weight"], rel=1e-9)
    px4 = cli_json(capsys, "energy", PX4_QUAD_X, "--body", BODY)
    native = cli_json(capsys, "energy", AIRFRAMES / "quad_x.toml")
    np.testing.assert_allclose(numbers(px4), numbers(native), rtol=1e-9)


def test_px4_params_with_a_body_are_quad_x(quad_x_params, capsys):
    params, native = quad_x_params
    for command in ("info", "energy", "analyze"):
        px4 = cli_json(capsys, command, params, "--body", BODY)
        assert len(numbers(px4)) > 5
        np.testing.assert_allclose(numbers(px4), numbers(cli_json(capsys, command, native)),
                                   rtol=1e-9, atol=1e-12)  # fmt: skip


def test_sim_hover_with_a_body_flies_as_the_native_airframe(
    native_of_px4_quad_x, quad_x_params, capsys
):
    params, still_air = quad_x_params
    for px4, native in ((PX4_QUAD_X, native_of_px4_quad_x), (params, still_air)):
        flown = cli_json(capsys, "sim", px4, "--body", BODY, "--scenario", "hover")
        expected = cli_json(capsys, "sim", native, "--scenario", "hover")
        assert flown["status"] == expected["status"]
        for metric in ("position_error_rms", "position_error_final", "altitude_loss",
                       "mean_power"):  # fmt: skip
            assert flown["metrics"][metric] == pytest.approx(
                expected["metrics"][metric], rel=1e-9
            ), metric


@pytest.mark.parametrize("command", [["energy"], ["sim", "--scenario", "hover"]])
def test_without_a_body_a_px4_file_names_the_option(command, capsys):
    code = main([*command, str(PX4_QUAD_X)])
    err = capsys.readouterr().err
    assert code == 2 and str(PX4_QUAD_X) in err and "give --body FILE" in err


def test_a_body_file_replaces_a_native_airframe_s_body(tmp_path, capsys):
    heavy = tmp_path / "heavy.toml"
    heavy.write_text(BODY.read_text().replace("mass = 0.68", "mass = 0.9"))
    airframe = load_airframe(AIRFRAMES / "quad_x.toml", heavy)
    plain = load_airframe(AIRFRAMES / "quad_x.toml")
    assert airframe.body is not None and airframe.body.mass == 0.9
    assert airframe.body.c_Dx == 0.0  # the whole [body] is the body file's
    assert airframe.rotors[0].k_d == plain.rotors[0].k_d  # propulsion keys not given stay
    info = cli_json(capsys, "info", AIRFRAMES / "quad_x.toml", "--body", heavy)
    ratio = np.array(info["hover"]["omega"]) / np.array(cli_json(capsys, "info",
                                                                 AIRFRAMES / "quad_x.toml")
                                                        ["hover"]["omega"])  # fmt: skip
    np.testing.assert_allclose(ratio, np.sqrt(0.9 / 0.68), rtol=1e-12)


def test_a_px4_file_with_unequal_rotors_is_refused_with_a_body(tmp_path):
    odd = tmp_path / "odd.toml"
    odd.write_text(
        PX4_QUAD_X.read_text().replace(
            'name     = "front_left"', 'name     = "front_left"\nCt = 2.0'
        )
    )
    with pytest.raises(ValueError, match=r"rotor 3 \('front_left'\): key 'Ct': PX4's Ct and Cm"):
        load_airframe(odd, BODY)


def test_sweep_with_a_body_is_the_sweep_of_the_airframe_with_that_body(tmp_path, capsys):
    heavy_body = tmp_path / "heavy.toml"
    heavy_body.write_text(BODY.read_text().replace("mass = 0.68", "mass = 0.9"))
    heavy_quad = tmp_path / "quad_x_heavy.toml"
    text = (AIRFRAMES / "quad_x.toml").read_text()
    heavy_quad.write_text(AERODYNAMIC.sub("", text).replace("mass = 0.68", "mass = 0.9"))
    sweep = ["sweep", "--param", "rotors.*.l", "--from", "0.1", "--to", "0.3", "--steps", "3",
             "--metric", "acai", "--jobs", "1"]  # fmt: skip
    with_body = cli_json(capsys, *sweep[:1], AIRFRAMES / "quad_x.toml", *sweep[1:],
                         "--body", heavy_body)  # fmt: skip
    native = cli_json(capsys, *sweep[:1], heavy_quad, *sweep[1:])
    assert len(set(with_body["results"])) == 3  # the metric moves with the arm
    np.testing.assert_allclose(with_body["results"], native["results"], rtol=1e-9)
    code = main([*sweep[:1], str(PX4_QUAD_X), *sweep[1:2], "rotors.*.Ct", *sweep[3:],
                 "--body", str(BODY)])  # fmt: skip
    assert code == 2 and "key 'rotors.*.Ct'" in capsys.readouterr().err
