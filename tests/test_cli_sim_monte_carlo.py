"""`mixer-py sim AIRFRAME --scenario NAME --monte-carlo N --seed S` (cli/sim_monte_carlo.py):
the same seed prints the same JSON on one or two processes, another seed other runs, the
percentiles are numpy's over the per-run list, and bad options exit 2 with one line."""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest

from conftest import AIRFRAMES
from mixer_py.cli import main
from mixer_py.sim import monte_carlo

FX6 = str(AIRFRAMES / "fx6.toml")
QUICK = ["sim", FX6, "--scenario", "roll_step", "--rate", "250"]  # 2.5 s at 250 Hz


def exit_status(argv: list[str]) -> int:
    """main's status, or argparse's (it exits for a bad option value)."""
    try:
        return main(argv)
    except SystemExit as exc:
        return int(exc.code or 0)


def monte_carlo_json(capsys, *args: str) -> str:
    assert main([*QUICK, "--json", *args]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""  # no progress bar off a terminal
    return captured.out


def test_the_same_seed_gives_the_same_json_on_one_or_two_processes(capsys, monkeypatch):
    monkeypatch.setattr(monte_carlo.os, "cpu_count", lambda: 2)
    one = monte_carlo_json(capsys, "--monte-carlo", "3", "--seed", "4", "--jobs", "1")
    two = monte_carlo_json(capsys, "--monte-carlo", "3", "--seed", "4", "--jobs", "2")
    assert one == two
    other = json.loads(monte_carlo_json(capsys, "--monte-carlo", "3", "--seed", "5"))
    report = json.loads(one)
    assert other["per_run"] != report["per_run"]
    assert report["runs"] == 3 and report["seed"] == 4 and report["scenario"] == "roll_step"
    assert set(report["bounds"]) == set(monte_carlo.BOUNDS)
    for key, found in report["percentiles"].items():
        per_run = [r["metrics"][key] for r in report["per_run"] if r["metrics"][key] is not None]
        assert [found["p5"], found["p50"], found["p95"]] == np.percentile(
            per_run, [5, 50, 95]).tolist()  # fmt: skip
    held = sum(r["metrics"]["attitude_held"] for r in report["per_run"])
    assert report["counts"]["attitude_held"] == {"runs": held, "share": held / 3}
    assert sum(report["status"].values()) == 3


def test_the_text_form_and_the_plot(capsys, tmp_path):
    out = tmp_path / "mc.png"
    assert main([*QUICK, "--monte-carlo", "2", "--plot", str(out)]) == 0
    text = capsys.readouterr().out
    assert "roll_step on " in text and "2 runs, seed 0" in text
    assert "roll_pitch_error_peak_deg" in text and "departed" in text and " of 2 (" in text
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_progress_bar_only_on_a_terminal(capsys, monkeypatch):
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    assert main([*QUICK, "--monte-carlo", "2", "--jobs", "1"]) == 0
    err = capsys.readouterr().err
    assert "\rmixer-py sim roll_step --monte-carlo [" in err and "2/2 runs (100 %)" in err
    assert err.endswith("\r\033[K")


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--monte-carlo", "0"], "--monte-carlo: must be at least 1, got 0"),
        (["--monte-carlo", "-2"], "--monte-carlo: must be at least 1, got -2"),
        (["--monte-carlo", "many"], "--monte-carlo: not an integer: 'many'"),
        (["--monte-carlo", "100001"], "--monte-carlo: at most 100000 runs, got 100001"),
        (["--monte-carlo", "2", "--seed", "-1"], "--seed: must be at least 0, got -1"),
        (["--monte-carlo", "2", "--jobs", "0"], "--jobs: must be at least 1, got 0"),
        (["--seed", "3"], "--seed: for --monte-carlo only"),
        (["--monte-carlo", "2", "--plot", "x.pdf"], "--plot writes .png or .svg files"),
    ],
)
def test_bad_values_exit_2_with_one_line(capsys, args, message):
    assert exit_status([*QUICK, *args]) == 2
    captured = capsys.readouterr()
    assert message in captured.err and "Traceback" not in captured.err
    assert captured.out == ""


def test_monte_carlo_is_for_scenarios(capsys, tmp_path):
    speeds = tmp_path / "speeds.csv"
    speeds.write_text("t," + ",".join(f"m{i}" for i in range(6)) + "\n0" + ",500" * 6 + "\n")
    assert main(["sim", FX6, "--open-loop", str(speeds), "--monte-carlo", "2"]) == 2
    assert "--monte-carlo: for --scenario only" in capsys.readouterr().err
