"""The steps of `mixer-py sweep`: one key of an airframe file set to each value, the file
read again through its own reader, and a metric of each airframe, on several processes.

A key is a dotted path into the TOML document: `body.mass`, `propulsion.omega_max`,
`rotors.*.gamma_y` (every rotor), `rotors.2.l` (the second rotor, 1-based as in the
error messages) or `rotors.front_left.l` (a rotor by name). The last part may be a key
the file leaves at its default (`gamma_y`); the reader then checks it like any other key.
"""

from __future__ import annotations

import copy
import os
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

from ..airframe import Airframe
from ..airframe.body_file import BODY_FILE_KEYS, native_with_body, px4_with_body
from ..airframe.load import parse_toml, read_text
from ..airframe.native import airframe_from_native
from ..airframe.px4_geometry import airframe_from_px4_geometry, is_px4_geometry
from ..airframe.px4_params import looks_like_px4_params
from ..analysis import acai, actuators, volume
from ..common.errors import AirframeError, did_you_mean
from ..sim.energy import hover_power

# metric -> unit; every metric is a float, or None where it does not exist (no hover)
METRICS = {
    "force_volume": "N^3",
    "torque_volume": "(N*m)^3",
    "acai": "N, N*m",
    "hover_power": "W",
}
NEEDS_BODY = ("acai", "hover_power")
KINDS = {bool: "a boolean", str: "a string", list: "an array", dict: "a table"}


def read_document(path: str | Path) -> dict[str, Any]:
    """The airframe file as a TOML document (native or PX4 geometry; AirframeError else)."""
    text = read_text(path)
    if looks_like_px4_params(path, text):
        raise AirframeError(path, "sweep reads TOML airframe files, not PX4 parameter files")
    return parse_toml(path, text)


def _tables(node: Any, part: str, path: str | Path, key: str) -> list[Any]:
    """The children of node that `part` names: a table's key, or rotors by *, 1-based
    index or name."""
    if isinstance(node, dict):
        if part not in node:
            raise AirframeError(path, f"no {part!r} in the file{did_you_mean(part, node)}",
                                key=key)  # fmt: skip
        return [node[part]]
    if not isinstance(node, list) or not all(isinstance(n, dict) for n in node):
        raise AirframeError(path, f"{part!r}: the path runs through a value, not a table",
                            key=key)  # fmt: skip
    if part == "*":
        return list(node)
    if part.isdigit():
        if not 1 <= int(part) <= len(node):
            raise AirframeError(path, f"no rotor {part} (1 to {len(node)})", key=key)
        return [node[int(part) - 1]]
    named = [n for n in node if n.get("name") == part]
    if not named:
        names = [str(n.get("name")) for n in node]
        raise AirframeError(path, f"no rotor named {part!r}{did_you_mean(part, names)}",
                            key=key)  # fmt: skip
    return named


def set_key(doc: dict[str, Any], key: str, value: float, path: str | Path) -> dict[str, Any]:
    """A copy of doc with `key` set to value in every table it names; AirframeError naming
    the key when the path leads nowhere or to something that is not a number."""
    *parents, last = key.split(".")
    if not last or not all(parents):
        raise AirframeError(path, "want a dotted path such as body.mass or rotors.*.l", key=key)
    changed = copy.deepcopy(doc)
    tables: list[Any] = [changed]
    for part in parents:
        tables = [child for table in tables for child in _tables(table, part, path, key)]
    for table in tables:
        if isinstance(table, list):
            raise AirframeError(path, f"{parents[-1]!r} is a list: name its entries with "
                                f"'*', a 1-based index or a name ({parents[-1]}.*.{last})",
                                key=key)  # fmt: skip
        if not isinstance(table, dict):
            raise AirframeError(path, f"{parents[-1]!r} is a value, not a table", key=key)
        old = table.get(last)
        if old is not None and (isinstance(old, bool) or not isinstance(old, int | float)):
            kind = KINDS.get(type(old), type(old).__name__)
            raise AirframeError(path, f"{last!r} is {kind}, not a number", key=key)
        table[last] = value
    return changed


def airframe_at(
    doc: dict[str, Any], key: str, value: float, path: str | Path,
    body: tuple[dict[str, Any], str] | None = None,
) -> Airframe:  # fmt: skip
    """The airframe of the file with key set to value, through the file's own reader;
    body: a body file's document and path (--body); the key must not be in its tables,
    nor be a PX4 Ct or Cm (the body file's propulsion replaces them)."""
    parts = key.split(".")
    if body is not None and (parts[0] in BODY_FILE_KEYS or parts[-1] in ("Ct", "Cm")):
        raise AirframeError(path, f"with --body {body[1]} the body file's [body], [propulsion] "
                            "and [battery] replace the airframe's (and PX4's Ct, Cm): sweep "
                            "a rotor's geometry, or a native airframe without --body",
                            key=key)  # fmt: skip
    changed = set_key(doc, key, value, path)
    if is_px4_geometry(changed):
        airframe = airframe_from_px4_geometry(changed, path)
        return airframe if body is None else px4_with_body(airframe, body[0], body[1])
    return airframe_from_native(changed, path) if body is None else (
        native_with_body(path, changed, body[0], body[1]))  # fmt: skip


def metric(airframe: Airframe, name: str) -> float | None:
    """One metric of an airframe: attainable-set volumes and ACAI (analysis), electrical
    hover power in W at energy's default efficiency (sim.energy); None without hover."""
    if name == "hover_power":
        try:
            return hover_power(airframe).electrical_power
        except ValueError:  # no hover: the metric does not exist at this step
            return None
    act = actuators(airframe)
    if name == "acai":
        return acai(act)
    return volume(act.attainable((0, 1, 2) if name == "force_volume" else (3, 4, 5)))


def worker_count(steps: int, jobs: int | None) -> int:
    """At most one process per step, never more than the machine's cores."""
    cores = os.cpu_count() or 1
    return max(1, min(steps, cores, jobs if jobs is not None else cores))


def evaluate(
    airframes: Sequence[Airframe],
    name: str,
    jobs: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> list[float | None]:
    """The metric of every airframe, in order: in this process for one worker, else on a
    bounded process pool (worker_count). progress(done, total) after each step."""
    total = len(airframes)
    workers = worker_count(total, jobs)
    if workers == 1:
        results = []
        for done, airframe in enumerate(airframes, start=1):
            results.append(metric(airframe, name))
            if progress is not None:
                progress(done, total)
        return results
    ordered: list[float | None] = [None] * total
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = {pool.submit(metric, a, name): i for i, a in enumerate(airframes)}
        for done, future in enumerate(as_completed(futures), start=1):
            ordered[futures[future]] = future.result()
            if progress is not None:
                progress(done, total)
    return ordered
