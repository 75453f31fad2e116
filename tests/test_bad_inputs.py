"""Every file of tests/data/bad_inputs/ through the command line, in-process: exit status 2,
one line `mixer-py: error: ...` naming the file (and the rotor, key, column or row the
manifest expects), no traceback, nothing on stdout, no file created or changed, and each
case in under 2 s. The manifest, tests/data/bad_inputs/expected.toml, gives each case's
command line and the pieces its message must hold."""

from __future__ import annotations

import hashlib
import os
import shlex
import shutil
import signal
import time
import tomllib
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from conftest import AIRFRAMES, REPO
from mixer_py.cli import main

DATA = REPO / "tests" / "data" / "bad_inputs"
SHARED = REPO.parent / "shared" / "reference"
CASES: list[dict[str, Any]] = tomllib.loads((DATA / "expected.toml").read_text())["case"]
KINDS = ("native", "px4_geometry", "px4_params", "commands", "speeds", "paired", "ulog",
         "outputs", "body")  # fmt: skip
SECONDS_PER_CASE = 2.0
HANG_GUARD = 20  # s: a case that blocks (a FIFO read) fails instead of hanging the suite


@pytest.fixture(scope="module")
def workspace(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A copy of the corpus (data/), quad_x.toml, an empty out/, a FIFO and a directory."""
    root = tmp_path_factory.mktemp("bad_inputs")
    shutil.copytree(DATA, root / "data", symlinks=True)
    shutil.copy(AIRFRAMES / "quad_x.toml", root / "quad_x.toml")
    (root / "out").mkdir()
    (root / "dir").mkdir()
    os.mkfifo(root / "fifo.toml")
    return root


def snapshot(root: Path) -> dict[str, str]:
    """Every entry under root: a regular file's sha256, a link's target, a FIFO's kind."""
    entries = {}
    for path in sorted(root.rglob("*")):
        name = path.relative_to(root).as_posix()
        if path.is_symlink():
            entries[name] = "link " + os.readlink(path)
        elif path.is_fifo():
            entries[name] = "fifo"
        elif path.is_file():
            entries[name] = hashlib.sha256(path.read_bytes()).hexdigest()
        else:
            entries[name] = "dir"
    return entries


def expand(text: str, file: str) -> str:
    return text.format(file=file, data="data", airframe="quad_x.toml", out="out",
                       shared=SHARED)  # fmt: skip


def case_file(case: dict[str, Any]) -> str:
    file = str(case["file"])
    special = {"<fifo>": "fifo.toml", "<dir>": "dir"}
    if file in special:
        return special[file]
    if file.startswith("/") or file.startswith("{shared}"):
        return expand(file, "")
    return f"data/{file}"


@pytest.fixture
def alarm() -> Iterator[None]:
    def hang(signum: int, frame: object) -> None:
        raise TimeoutError(f"the case ran longer than {HANG_GUARD} s (blocked?)")

    previous = signal.signal(signal.SIGALRM, hang)
    signal.alarm(HANG_GUARD)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, previous)


@pytest.mark.parametrize(
    "case", CASES, ids=[f"{i:03d}-{c['file']}-{c['args'].split()[0]}" for i, c in enumerate(CASES)]
)
def test_bad_input_gets_one_clear_error(case, workspace, monkeypatch, capsys, alarm):
    monkeypatch.chdir(workspace)
    file = case_file(case)
    argv = shlex.split(expand(case["args"], file))
    before = snapshot(workspace)
    start = time.perf_counter()
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse
        code = exc.code
    elapsed = time.perf_counter() - start
    out, err = capsys.readouterr()
    assert code == 2, err
    assert out == ""
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("mixer-py: error: "), err
    named = f"data/{case['names']}" if "names" in case else file
    assert named in lines[0]
    for piece in case["expect"]:
        assert piece in lines[0]
    assert snapshot(workspace) == before  # nothing created, changed or removed
    assert elapsed < SECONDS_PER_CASE


def test_the_corpus_covers_every_kind_and_every_file_has_a_case():
    files = {p.relative_to(DATA).as_posix() for p in DATA.rglob("*")
             if (p.is_file() or p.is_symlink()) and p.name != "expected.toml"}  # fmt: skip
    assert len(files) >= 80
    cased = {c["file"] for c in CASES} | {c["names"] for c in CASES if "names" in c}
    cased |= {word.removeprefix("{data}/") for c in CASES for word in c["args"].split()}
    sidecars = {f for f in files if f.endswith(".json") and f.startswith("paired/")}
    # a sidecar that is not itself the bad file goes with its _paired.csv's case
    assert files - cased - sidecars == set()
    assert {f.split("/")[0] for f in files} == set(KINDS)
    for kind in KINDS:
        assert sum(f.startswith(kind + "/") for f in files) >= 3, kind
    assert {c["file"] for c in CASES} >= {"<fifo>", "<dir>", "/dev/zero"}
