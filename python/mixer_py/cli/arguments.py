"""Argument types of the command line: each turns a bad value into a usage error."""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence


def positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f"must be finite and > 0, got {text!r}")
    return value


def non_negative(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(value) and value >= 0.0):
        raise argparse.ArgumentTypeError(f"must be finite and >= 0, got {text!r}")
    return value


def fraction(text: str) -> float:
    value = positive(text)
    if value > 1.0:
        raise argparse.ArgumentTypeError(f"must be in (0, 1], got {text!r}")
    return value


def factor(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"must be in [0, 1], got {text!r}")
    return value


def channels(text: str) -> list[int]:
    try:
        values = [int(c) for c in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"want comma-separated integers, got {text!r}") from None
    if any(c < 0 for c in values):
        raise argparse.ArgumentTypeError(f"channels are >= 0, got {text!r}")
    return values


def rotors(text: str) -> list[str]:
    """ROTOR[,ROTOR...]: rotor names or 0-based indices, resolved later by rotor_indices."""
    tokens = [token.strip() for token in text.split(",")]
    if not all(tokens):
        raise argparse.ArgumentTypeError(f"want comma-separated rotor names or indices, got "
                                         f"{text!r}")  # fmt: skip
    return tokens


def rotor_indices(names: Sequence[str], tokens: Sequence[str], where: str) -> list[int]:
    """The 0-based index of each token (a rotor name, or a 0-based index) among `names`;
    ValueError naming `where` (the airframe file) and the known rotors otherwise."""
    indices = []
    for token in tokens:
        if token in names:
            indices.append(list(names).index(token))
        elif token.isdigit() and int(token) < len(names):
            indices.append(int(token))
        else:
            known = ", ".join(f"{i} {n}" for i, n in enumerate(names))
            raise ValueError(f"{where}: no rotor {token!r} (rotors: {known})")
    if len(set(indices)) != len(indices):
        raise ValueError(f"{where}: a rotor is named twice in {','.join(tokens)!r}")
    return indices


def add_body_argument(parser: argparse.ArgumentParser) -> None:
    """`--body FILE`: a body file ([body], [propulsion], [battery]; airframe/body_file.py)
    giving a PX4 file its mass and propulsion, or replacing a native airframe's."""
    parser.add_argument(
        "--body", metavar="FILE",
        help="body file (mass, inertia, propulsion; docs/airframe-format.md): needed for PX4 "
        "geometry and parameter files, replaces a native airframe's body",
    )  # fmt: skip
