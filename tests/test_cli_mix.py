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
