"""`mixer-py mix`: CSV in, CSV out, through the C++ mixer; bad input exits 2."""

from __future__ import annotations

import csv
import subprocess
import sys

import numpy as np
import pytest

from conftest import AIRFRAMES
from mixer_py import load_airframe, mixer_tables, reference_mix


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "mixer_py", "mix", *args],
                          capture_output=True, text=True, check=False)  # fmt: skip


@pytest.mark.parametrize(("algorithm", "airmode"), [("clip", 0), ("px4", 1)])
def test_mix_csv_columns_and_values(tmp_path, algorithm, airmode):
    rng = np.random.default_rng(7)
    commands = np.column_stack([rng.uniform(-1, 1, (50, 3)), rng.uniform(0, 1, 50)])
    source = tmp_path / "cmds.csv"
    lines = [",".join(f"{v:.6f}" for v in row) for row in commands]
    source.write_text("roll,pitch,yaw,thrust\n" + "\n".join(lines) + "\n")
    target = tmp_path / "out.csv"
    result = run(str(AIRFRAMES / "quad_x.toml"), "--algorithm", algorithm, "--airmode",
                 str(airmode), "--input", str(source), "--output", str(target))  # fmt: skip
    assert result.returncode == 0, result.stderr
    with target.open() as handle:
        rows = list(csv.DictReader(handle))
    tables = mixer_tables(load_airframe(AIRFRAMES / "quad_x.toml"))
    axes = tables.axes
    assert list(rows[0]) == [*tables.rotor_names, *(f"achieved_{a}" for a in axes),
                             *(f"sat_{a}" for a in axes)]  # fmt: skip
    outputs = np.array([[float(r[n]) for n in tables.rotor_names] for r in rows])
    inputs = np.array([[float(v) for v in line.split(",")]
                       for line in source.read_text().splitlines()[1:]])  # fmt: skip
    expected = reference_mix(tables, inputs, algorithm=algorithm, airmode=airmode)
    np.testing.assert_allclose(outputs, expected.outputs, atol=1e-5)
    saturation = np.array([[int(float(r[f"sat_{a}"])) for a in axes] for r in rows])
    assert np.mean(saturation == expected.saturation) > 0.99


@pytest.mark.parametrize(("header", "message"), [
    ("roll,pitch,yaw,thrust,fx\n0,0,0,0.5,0\n",
     "key 'fx': unknown column (table axes: roll, pitch, yaw, thrust)"),
    ("roll,pitch,yaw\n0,0,0\n", "key 'thrust': missing column"),
    ("roll,pitch,yaw,thrust\n0,0,zero,0.5\n", "key 'yaw': row 2: not a number: 'zero'"),
])  # fmt: skip
def test_mix_bad_input_exits_2_and_writes_nothing(tmp_path, header, message):
    source = tmp_path / "cmds.csv"
    source.write_text(header)
    target = tmp_path / "out.csv"
    result = run(str(AIRFRAMES / "quad_x.toml"), "--input", str(source), "--output", str(target))
    assert result.returncode == 2
    assert result.stderr.strip() == f"mixer-py: error: {source}: {message}"
    assert "Traceback" not in result.stderr
    assert not target.exists()


def write_commands(path, rows):
    path.write_text("roll,pitch,yaw,thrust\n" + "\n".join(",".join(f"{v:.6f}" for v in r)
                                                       for r in rows) + "\n")  # fmt: skip


def read_outputs(path, names):
    with path.open() as handle:
        return np.array([[float(r[n]) for n in names] for r in csv.DictReader(handle)])


def test_mix_prioritized_with_a_failed_rotor_equals_the_reference(tmp_path):
    rng = np.random.default_rng(3)
    commands = np.column_stack([rng.uniform(-1, 1, (40, 3)), rng.uniform(0, 1, 40)])
    source, target = tmp_path / "cmds.csv", tmp_path / "out.csv"
    write_commands(source, commands)
    airframe = AIRFRAMES / "fx6.toml"
    tables = mixer_tables(load_airframe(airframe))
    result = run(str(airframe), "--algorithm", "prioritized", "--budget", "0.5",
                 "--yaw-reserve", "0.2", "--failed", f"{tables.rotor_names[1]},4",
                 "--input", str(source), "--output", str(target))  # fmt: skip
    assert result.returncode == 0, result.stderr
    stopped = np.isin(np.arange(6), [1, 4])
    inputs = np.loadtxt(source, delimiter=",", skiprows=1)
    expected = reference_mix(tables, inputs, algorithm="prioritized", budget=0.5,
                             yaw_reserve=0.2, stopped=stopped)  # fmt: skip
    outputs = read_outputs(target, tables.rotor_names)
    assert np.all(outputs[:, stopped] == 0.0)
    np.testing.assert_allclose(outputs, expected.outputs, atol=1e-4)


def test_mix_defaults_to_prioritized(tmp_path):
    """No --algorithm: prioritized (issue 9), which on these saturating commands differs
    from px4 and equals the reference's prioritized outputs."""
    commands = np.array([[1.0, 1.0, 1.0, 0.1], [0.8, -0.6, -1.0, 0.9], [0.0, 0.0, 1.0, 0.5]])
    source = tmp_path / "cmds.csv"
    write_commands(source, commands)
    tables = mixer_tables(load_airframe(AIRFRAMES / "quad_x.toml"))
    outputs = {}
    for name, options in (("default", []), ("px4", ["--algorithm", "px4"])):
        target = tmp_path / f"{name}.csv"
        result = run(str(AIRFRAMES / "quad_x.toml"), *options, "--input", str(source),
                     "--output", str(target))  # fmt: skip
        assert result.returncode == 0, result.stderr
        outputs[name] = read_outputs(target, tables.rotor_names)
    expected = reference_mix(tables, commands, algorithm="prioritized")
    np.testing.assert_allclose(outputs["default"], expected.outputs, atol=1e-4)
    assert np.abs(outputs["default"] - outputs["px4"]).max() > 0.05


def test_mix_failed_works_for_every_algorithm(tmp_path):
    source, target = tmp_path / "cmds.csv", tmp_path / "out.csv"
    write_commands(source, [[0.2, -0.1, 0.1, 0.5], [0.0, 0.0, 0.0, 0.3]])
    tables = mixer_tables(load_airframe(AIRFRAMES / "quad_x.toml"))
    for algorithm in ("clip", "px4", "px4-ca"):
        result = run(str(AIRFRAMES / "quad_x.toml"), "--algorithm", algorithm, "--failed", "2",
                     "--input", str(source), "--output", str(target))  # fmt: skip
        assert result.returncode == 0, result.stderr
        outputs = read_outputs(target, tables.rotor_names)
        assert np.all(outputs[:, 2] == 0.0) and np.all(outputs[:, [0, 1, 3]] > 0.0)
        target.unlink()


@pytest.mark.parametrize(("options", "message"), [
    (["--failed", "nose"], "{airframe}: no rotor 'nose' (rotors: 0 "),
    (["--failed", "4"], "{airframe}: no rotor '4' (rotors: 0 "),
    (["--failed", "1,1"], "{airframe}: a rotor is named twice in '1,1'"),
    (["--algorithm", "px4", "--budget", "0.5"], "--budget: for --algorithm prioritized only"),
    (["--algorithm", "prioritized", "--budget", "1.5"], "argument --budget: must be in [0, 1]"),
    (["--algorithm", "prioritized", "--yaw-reserve", "x"], "argument --yaw-reserve: not a number"),
])  # fmt: skip
def test_mix_bad_prioritized_options_exit_2(tmp_path, options, message):
    source, target = tmp_path / "cmds.csv", tmp_path / "out.csv"
    write_commands(source, [[0.0, 0.0, 0.0, 0.5]])
    airframe = str(AIRFRAMES / "quad_x.toml")
    result = run(airframe, *options, "--input", str(source), "--output", str(target))
    assert result.returncode == 2
    assert message.format(airframe=airframe) in result.stderr
    errors = [line for line in result.stderr.splitlines() if "error:" in line]
    assert len(errors) == 1 and "Traceback" not in result.stderr  # one error (after usage)
    assert not target.exists()
