"""`mixer-py sim` (open loop) and `mixer-py energy`: results, JSON keys and bad input."""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import AIRFRAMES
from mixer_py import hover_solution, load_airframe
from mixer_py.cli import main

FX6 = AIRFRAMES / "fx6.toml"
SIM_KEYS = {"airframe", "rotor_names", "dt", "attitude", "engine", "speeds_file", "output",
            "steps", "final", "summary"}  # fmt: skip
FINAL_KEYS = {"time", "position", "velocity", "quaternion", "euler_deg", "angular_velocity",
              "rotor_speed"}  # fmt: skip
SUMMARY_KEYS = {"duration", "altitude_change", "min_altitude", "max_altitude",
                "max_displacement", "max_speed", "max_tilt_deg", "max_angular_rate",
                "efficiency", "electrical_energy", "mean_electrical_power",
                "final_shaft_power"}  # fmt: skip
ENERGY_KEYS = {"name", "source_file", "hover_speed", "hover_throttle", "hover_command",
               "shaft_power", "electrical_power", "efficiency", "ideal_power",
               "figure_of_merit", "endurance", "thrust_to_weight", "radius", "pack"}  # fmt: skip


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "mixer_py", *args], capture_output=True, text=True, check=False
    )


def speeds_csv(tmp_path, rows, names=None, name="speeds.csv"):
    names = names or load_airframe(FX6).rotor_names
    path = tmp_path / name
    path.write_text("\n".join([",".join(["t", *names]), *rows]) + "\n")
    return path


def hover_rows(times):
    omega = hover_solution(load_airframe(FX6)).omega
    return [",".join([repr(t), *(repr(w) for w in omega)]) for t in times]


@pytest.mark.parametrize("engine", ["python", "cpp"])
def test_a_hover_speed_run_stays_at_its_altitude(tmp_path, engine):
    path = speeds_csv(tmp_path, hover_rows([0.0, 1.0, 3.0]))
    result = run("sim", str(FX6), "--open-loop", str(path), "--engine", engine, "--json")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert set(report) == SIM_KEYS
    assert set(report["final"]) == FINAL_KEYS and set(report["summary"]) == SUMMARY_KEYS
    assert report["steps"] == 3000 and report["final"]["time"] == 3.0
    assert abs(report["final"]["position"][2]) < 1e-6
    assert abs(report["summary"]["altitude_change"]) < 1e-6
    shaft = report["summary"]["final_shaft_power"]
    assert report["summary"]["electrical_energy"] == pytest.approx(3.0 * shaft / 0.8, rel=1e-9)


def test_yaw_step_in_euler_attitude_and_trajectory_csv(tmp_path):
    airframe = load_airframe(FX6)
    omega = np.array(hover_solution(airframe).omega)
    spin = np.array([r.spin for r in airframe.rotors])
    faster = np.where(spin > 0, 1.03, 0.97) * omega
    rows = [",".join(["0", *(repr(float(w)) for w in omega)]),
            ",".join(["0.5", *(repr(float(w)) for w in faster)])]  # fmt: skip
    path = speeds_csv(tmp_path, rows)
    out = tmp_path / "traj.csv"
    assert main(["sim", str(FX6), "--open-loop", str(path), "--attitude", "euler",
                 "--duration", "1.5", "--dt", "0.002", "--output", str(out)]) == 0  # fmt: skip
    with out.open() as handle:
        table = list(csv.DictReader(handle))
    assert len(table) == 751 and float(table[-1]["t"]) == 1.5
    assert float(table[-1]["r"]) > 0.0  # CW rotors faster: nose left, +yaw rate in FLU
    assert float(table[-1]["omega_mid_right"]) > float(table[-1]["omega_mid_left"])
    assert abs(float(table[250]["r"])) < 1e-12 < float(table[252]["r"])  # step at t = 0.5 s


def bad(result: subprocess.CompletedProcess[str], *needles: str) -> None:
    assert result.returncode == 2
    assert "Traceback" not in result.stderr and result.stdout == ""
    # one message (argparse errors print the usage above it, as for every subcommand)
    assert [line for line in result.stderr.splitlines() if "error:" in line] == [
        result.stderr.strip().splitlines()[-1]
    ]
    for needle in needles:
        assert needle in result.stderr


def test_missing_rotor_column(tmp_path):
    names = load_airframe(FX6).rotor_names
    path = speeds_csv(tmp_path, ["0,1,2,3,4,5"], names=names[:5])
    bad(run("sim", str(FX6), "--open-loop", str(path)), str(path), "'rear_left'", "missing")


def test_non_numeric_value(tmp_path):
    path = speeds_csv(tmp_path, ["0,500,500,500,500,500,500", "1,500,fast,500,500,500,500"])
    bad(run("sim", str(FX6), "--open-loop", str(path)), str(path), "'mid_left'", "'fast'")


@pytest.mark.parametrize(
    ("rows", "names", "needle"),
    [
        (["0,1,2,3,4,5,6,7"], [*load_airframe(FX6).rotor_names, "typo"], "'typo'"),
        (["1,500,500,500,500,500,500", "0.5,500,500,500,500,500,500"], None, "'t'"),
        (["0,500,500,500,500,500,inf"], None, "'rear_left'"),
        (["0,500,500"], None, "row 2"),
        ([], None, "data row"),
    ],
)
def test_other_bad_tables(tmp_path, rows, names, needle):
    path = speeds_csv(tmp_path, rows, names=names)
    bad(run("sim", str(FX6), "--open-loop", str(path)), str(path), needle)


def test_bad_options_and_files(tmp_path):
    path = speeds_csv(tmp_path, hover_rows([0.0, 0.1]))
    bad(run("sim", str(FX6), "--open-loop", str(tmp_path / "none.csv")), "none.csv")
    bad(run("sim", str(FX6), "--open-loop", str(path), "--dt", "-1"), "--dt")
    bad(run("sim", str(FX6), "--open-loop", str(path), "--engine", "cpp", "--attitude", "euler"),
        "quaternion")  # fmt: skip
    bad(run("sim", str(tmp_path / "no.toml"), "--open-loop", str(path)), "no.toml")
    bad(run("energy", str(FX6), "--usable", "1.5"), "--usable")


def test_energy_compares_fx6_and_nfx6():
    result = run("energy", str(FX6), str(AIRFRAMES / "nfx6.toml"), "--json")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert set(report) == {"radius", "battery", "airframes"}
    fx6, nfx6 = report["airframes"]
    assert set(fx6) == ENERGY_KEYS and (fx6["name"], nfx6["name"]) == ("fx6", "nfx6")
    tilt = (1 / math.cos(math.radians(20.0))) ** 1.5
    assert nfx6["shaft_power"] / fx6["shaft_power"] == pytest.approx(tilt, rel=1e-9)
    assert fx6["pack"]["cells"] == 4 and fx6["radius"] == [0.1] * 6  # fx6.toml's own
    assert report["radius"] is None
    # the battery flags replace the pack by a constant-voltage battery
    flags = run("energy", str(FX6), "--battery-mah", "5000", "--json")
    constant = json.loads(flags.stdout)
    only = constant["airframes"][0]
    assert only["pack"] is None
    assert only["endurance"] == pytest.approx(
        constant["battery"]["usable_energy"] / only["electrical_power"]
    )
    assert fx6["endurance"] != pytest.approx(only["endurance"], rel=1e-3)
    assert 0.4 < fx6["figure_of_merit"] < 0.85
    text = run("energy", str(FX6), str(AIRFRAMES / "nfx6.toml")).stdout
    assert text.splitlines()[1].startswith("fx6") and text.splitlines()[2].startswith("nfx6")


def test_help_lists_the_new_commands():
    result = run("--help")
    assert "sim" in result.stdout and "energy" in result.stdout
    assert run("sim", "--help").returncode == 0
