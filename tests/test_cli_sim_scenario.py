"""`mixer-py sim AIRFRAME --scenario NAME`: stable JSON keys, bad input, the figure."""

from __future__ import annotations

import json
import os
import pty
import subprocess
import sys

from conftest import AIRFRAMES
from mixer_py.cli import main
from mixer_py.sim.metrics import METRIC_KEYS

QUAD = str(AIRFRAMES / "quad_x.toml")
REPORT_KEYS = ["scenario", "description", "airframe", "airframe_file", "algorithm", "rate",
               "duration", "wind", "flown", "status", "status_text", "metrics",
               "steps"]  # fmt: skip
DOCUMENTED_METRICS = [
    "roll_pitch_error_rms_deg", "roll_pitch_error_peak_deg", "yaw_error_rms_deg",
    "yaw_error_peak_deg", "position_error_final", "position_error_rms",
    "position_error_peak_held", "altitude_loss", "max_tilt_deg", "saturation_time", "energy",
    "mean_power", "tilt_held", "heading_held", "attitude_held", "altitude_held", "departed",
    "battery_charge_final", "battery_voltage_final", "battery_voltage_min", "omega_max_final",
]  # fmt: skip
STEP_KEYS = ["axis", "time", "target_deg", "settle_time", "overshoot_pct"]
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "mixer_py", "sim", *args],
        capture_output=True, text=True, check=False,
    )  # fmt: skip


def test_hover_json_has_the_stable_keys_in_order():
    result = run(QUAD, "--scenario", "hover", "--json")
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""  # no progress bar when stderr is not a terminal
    report = json.loads(result.stdout)
    assert list(report) == REPORT_KEYS
    assert list(report["metrics"]) == DOCUMENTED_METRICS == list(METRIC_KEYS)
    assert report["airframe"] == "quad_x" and report["algorithm"] == "prioritized"  # default
    assert report["status"] == "COMPLETED" and report["flown"] == report["duration"] == 8.0
    assert report["metrics"]["position_error_peak_held"] < 0.01 and report["steps"] == []
    assert 0.99 < report["metrics"]["battery_charge_final"] < 1.0  # quad_x's 3S 2200 mAh


def test_algorithm_and_rate_reach_the_run(capsys):
    code = main(["sim", QUAD, "--scenario", "roll_step", "--algorithm", "clip", "--rate", "500",
                 "--json"])  # fmt: skip
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    assert report["algorithm"] == "clip" and report["rate"] == 500.0
    (step,) = report["steps"]
    assert list(step) == STEP_KEYS and step["axis"] == "roll"


def test_text_output_names_the_scenario_and_the_outcome(capsys):
    assert main(["sim", QUAD, "--scenario", "pitch_step"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("pitch_step on quad_x (prioritized, 1000 Hz): the scenario ran to "
                          "its end")  # fmt: skip
    assert "attitude_held" in out and "step pitch to 15 deg" in out


def one_line_error(result: subprocess.CompletedProcess[str], *needles: str) -> None:
    assert result.returncode == 2 and result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in result.stderr, result.stderr
    for needle in needles:
        assert needle in lines[0]


def test_unknown_scenario_exits_2_with_one_line_naming_it():
    one_line_error(run(QUAD, "--scenario", "barrel_roll"), "unknown scenario 'barrel_roll'")


def test_bad_airframe_exits_2_with_one_line(tmp_path):
    one_line_error(run(str(tmp_path / "none.toml"), "--scenario", "hover"), "none.toml")
    bare = tmp_path / "bare.toml"
    bare.write_text((AIRFRAMES / "quad_x.toml").read_text().replace("[body]", "[unused]"))
    one_line_error(run(str(bare), "--scenario", "hover"), "bare.toml", "body")


def test_scenario_and_open_loop_exclude_each_other(tmp_path):
    result = run(QUAD, "--scenario", "hover", "--open-loop", str(tmp_path / "s.csv"))
    assert result.returncode == 2 and "not allowed with" in result.stderr
    one_line_error(run(QUAD, "--scenario", "hover", "--dt", "0.01"), "--dt", "--open-loop")
    one_line_error(run(QUAD, "--open-loop", "s.csv", "--plot", "x.png"), "--plot")
    assert run(QUAD, "--scenario", "hover", "--rate", "2000").returncode == 2


def test_plot_writes_a_png(tmp_path):
    out = tmp_path / "roll.png"
    assert main(["sim", QUAD, "--scenario", "roll_step", "--plot", str(out), "--json"]) == 0
    data = out.read_bytes()
    assert data.startswith(PNG_SIGNATURE) and len(data) > 10_000


def test_plot_to_an_unwritable_place_exits_2(tmp_path):
    one_line_error(
        run(QUAD, "--scenario", "roll_step", "--plot", str(tmp_path / "no" / "x.png")), "x.png"
    )


def test_a_terminal_gets_a_progress_bar_on_stderr_and_stdout_stays_clean():
    primary, secondary = pty.openpty()
    try:
        result = subprocess.run(
            [sys.executable, "-m", "mixer_py", "sim", QUAD, "--scenario", "roll_step", "--json"],
            stdout=subprocess.PIPE, stderr=secondary, text=True, check=False,
        )  # fmt: skip
        os.close(secondary)
        shown = b""
        while chunk := _read(primary):
            shown += chunk
    finally:
        os.close(primary)
    assert result.returncode == 0 and json.loads(result.stdout)["scenario"] == "roll_step"
    text = shown.decode()
    assert "\rmixer-py sim roll_step [" in text and "%" in text
    assert text.endswith("\r\x1b[K")  # the bar is cleared at the end


def _read(fd: int) -> bytes:
    try:
        return os.read(fd, 4096)
    except OSError:  # EIO: the other side is closed
        return b""
