"""C++ builds shared by the tests and started early (tests/conftest.py).

A build is a compiler command; the same command is run once per session, its program kept
in pytest's temporary folder under a name made from the command. Inputs the tests write
(generated headers, planted copies of the headers) are staged first: copied to a folder
named by their content, so that equal inputs give equal commands. Builds run in a pool as
wide as the machine, at a lower priority, while the Python-only tests run: a test module's
prebuild(names) starts the builds its selected tests will ask for, and each test waits for
its own.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import shutil
import signal
import subprocess
import tempfile
import threading
import time
from collections.abc import Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path

Built = tuple[subprocess.CompletedProcess[str], Path]
# below the tests' own priority: a build takes the time they leave idle, and a test that
# measures (a fuzzer's time bound, a time limit) runs as fast as it would alone
NICENESS = 10
NICE = ["nice", "-n", str(NICENESS)] if shutil.which("nice") else []

_pool = ThreadPoolExecutor(max_workers=os.cpu_count() or 2, thread_name_prefix="build")
_builds: dict[tuple[str, ...], Future[Built]] = {}
_lock = threading.Lock()
_running: dict[tuple[str, ...], int] = {}  # a running build's process group
_wanted: set[tuple[str, ...]] = set()  # builds a test has waited for
_keys: dict[Future[Built], tuple[str, ...]] = {}
_waiting = 0  # tests waiting for a build (0 or 1: the tests run one at a time)
_root: list[Path] = []  # the session's build folder, set by tests/conftest.py


def start_session(root: Path) -> None:
    _root[:] = [root]


def end_session() -> None:
    """No test is left to wait: the queued builds are dropped, the running ones stopped."""
    _pool.shutdown(wait=False, cancel_futures=True)
    with _lock:
        groups = list(_running.values())
    for pid in groups:
        with contextlib.suppress(OSError):
            os.killpg(pid, signal.SIGKILL)
    _pool.shutdown(wait=True)


def scratch() -> Path:
    """A new folder for a prebuild's inputs."""
    return Path(tempfile.mkdtemp(prefix="prebuild", dir=_root[0]))


def _digest(path: Path) -> str:
    files = sorted(p for p in path.rglob("*") if p.is_file()) if path.is_dir() else [path]
    sha = hashlib.sha256()
    for file in files:
        sha.update(str(file.relative_to(path) if path.is_dir() else file.name).encode())
        sha.update(hashlib.sha256(file.read_bytes()).digest())
    return sha.hexdigest()[:20]


def stage(path: Path) -> Path:
    """A copy of the file or folder `path` at a place named by its content."""
    target = _root[0] / "inputs" / _digest(path) / path.name
    with _lock:
        if not target.exists():
            if path.is_dir():
                shutil.copytree(path, target)
            else:
                target.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(path, target)
    return target


def _run(key: tuple[str, ...], output: Path | None, timeout: float) -> Built:
    folder = output.parent if output else _root[0]
    folder.mkdir(parents=True, exist_ok=True)
    with _lock:
        nice = [] if _waiting else NICE
    full = [*nice, *key[:-1], *(["-o", str(output)] if output else [])]
    # its own process group: the compiler's children are reniced with it (_hurry)
    with subprocess.Popen(full, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                          process_group=0) as process:  # fmt: skip
        with _lock:
            _running[key] = process.pid
            hurried = nice and _waiting  # a test began to wait since it started
        if hurried:
            _renice([process.pid], 0)
        try:
            out, err = _communicate(key, process, timeout)
        finally:
            with _lock:
                _running.pop(key, None)
    return subprocess.CompletedProcess(full, process.returncode, out, err), output or folder


def _communicate(
    key: tuple[str, ...], process: subprocess.Popen[str], timeout: float
) -> tuple[str, str]:
    """The build's output; its time bound counts from when a test first waits for it."""
    deadline: float | None = None
    while True:
        if deadline is None and key in _wanted:
            deadline = time.monotonic() + timeout
        try:
            left = 1.0 if deadline is None else max(0.0, deadline - time.monotonic())
            return process.communicate(timeout=left)
        except subprocess.TimeoutExpired:
            if deadline is not None and time.monotonic() >= deadline:
                os.killpg(process.pid, signal.SIGKILL)
                process.communicate()
                raise


def _renice(groups: list[int], value: int) -> None:
    for pid in groups:
        with contextlib.suppress(OSError):  # gone, or not allowed to raise it back
            os.setpriority(os.PRIO_PGRP, pid, value)


def _key(command: Sequence[str | Path], name: str | None) -> tuple[str, ...]:
    return (*map(str, command), name or "")


def start(command: Sequence[str | Path], name: str | None, timeout: float = 300) -> Future[Built]:
    """Run the compiler command (with `-o <folder>/name` when name is given) unless the
    same one has run or is running in this session."""
    key = _key(command, name)
    with _lock:
        if key not in _builds:
            folder = _root[0] / hashlib.sha256("\0".join(key).encode()).hexdigest()[:20]
            output = folder / name if name else None
            _builds[key] = _pool.submit(_run, key, output, timeout)
            _keys[_builds[key]] = key
        return _builds[key]


def wait(future: Future[Built]) -> Built:
    """A test waits for a build: while it does, no test runs, and every build runs at the
    tests' own priority; the build's time bound counts from now."""
    global _waiting
    with _lock:
        _wanted.add(_keys[future])
        _waiting += 1
        groups = list(_running.values())
    _renice(groups, 0)
    try:
        return future.result()
    finally:
        with _lock:
            _waiting -= 1
            groups = list(_running.values()) if not _waiting else []
        _renice(groups, NICENESS)


def build(command: Sequence[str | Path], name: str | None, timeout: float = 300) -> Built:
    """start(), waited for: the compiler's result and the program's path."""
    return wait(start(command, name, timeout))
