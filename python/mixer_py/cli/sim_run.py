"""What the runs of `mixer-py sim` share (open loop, scenario, Monte-Carlo): the options
given of a set, one error line for a run that fails, and the report printed as JSON or text.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

from .base import fail


def given_options(args: argparse.Namespace, names: Iterable[str]) -> list[str]:
    """The options among names (argparse destinations) that were given, as `--the-option`."""
    return [f"--{n.replace('_', '-')}" for n in names if getattr(args, n) is not None]


@dataclass
class Outcome:
    """What a run block ended with: None while it has not failed, else the exit status."""

    failed: int | None = None


@contextmanager
def run_errors(output: str | None) -> Iterator[Outcome]:
    """A run's bad input (ValueError) as its message, an output file it cannot write
    (OSError) as `OUTPUT: cannot write: why`: one line on stderr, printed as the block ends
    (inside any block around it: a progress bar is cleared after it), the exit status in the
    Outcome."""
    outcome = Outcome()
    try:
        yield outcome
    except ValueError as exc:
        outcome.failed = fail(str(exc))
    except OSError as exc:
        outcome.failed = fail(f"{output}: cannot write: {exc.strerror or exc}")


def print_report(args: argparse.Namespace, report: dict[str, Any],
                 text: Callable[[dict[str, Any]], str]) -> int:  # fmt: skip
    """The report as JSON (--json) or as text; exit status 0."""
    print(json.dumps(report, indent=2) if args.json else text(report))
    return 0
