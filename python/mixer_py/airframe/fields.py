"""Typed, strict reading of one TOML table: every key checked, unknown keys refused.

Each reader names the file, the rotor and the key in its error, so that a typo or a
bad value gives one clear message (docs/airframe-format.md).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..common.errors import AirframeError, did_you_mean
from ..common.numbers import value_number
from .model import Vector

_MISSING: Any = object()


@dataclass
class TableReader:
    """Reads the keys of one TOML table and remembers which were used."""

    data: dict[str, Any]
    path: str
    section: str = ""
    rotor_index: int | None = None
    rotor_name: str | None = None
    used: set[str] = field(default_factory=set)

    def error(self, key: str | None, message: str) -> AirframeError:
        full_key = f"{self.section}.{key}" if self.section and key else key or self.section
        return AirframeError(
            self.path,
            message,
            key=full_key or None,
            rotor_index=self.rotor_index,
            rotor_name=self.rotor_name,
        )

    def has(self, key: str) -> bool:
        return key in self.data

    def value(self, key: str, default: Any) -> Any:
        self.used.add(key)
        if key in self.data:
            return self.data[key]
        if default is _MISSING:
            raise self.error(key, "missing required key")
        return default

    def number(
        self,
        key: str,
        default: Any = _MISSING,
        *,
        positive: bool = False,
        non_negative: bool = False,
    ) -> float:
        """A finite number (int or float, within the float range); bool is refused."""
        raw = self.value(key, default)  # outside the try: its own error names the key
        try:
            value = value_number(raw)
        except ValueError as exc:
            raise self.error(key, str(exc)) from None
        if not math.isfinite(value):
            raise self.error(key, f"must be finite, got {value}")
        if positive and value <= 0.0:
            raise self.error(key, f"must be positive, got {value:g}")
        if non_negative and value < 0.0:
            raise self.error(key, f"must not be negative, got {value:g}")
        return value

    def optional_number(self, key: str, **kwargs: bool) -> float | None:
        if key not in self.data:
            self.used.add(key)
            return None
        return self.number(key, **kwargs)

    def vector3(self, key: str, default: Any = _MISSING) -> Vector:
        value = self.value(key, default)
        if not isinstance(value, list) or len(value) != 3:
            raise self.error(key, f"must be an array of 3 numbers, got {value!r}")
        out = []
        for item in value:
            try:
                number = value_number(item)
            except ValueError as exc:
                raise self.error(key, f"must be an array of 3 numbers: {exc}") from None
            if not math.isfinite(number):
                raise self.error(key, f"must hold finite numbers, got {value!r}")
            out.append(number)
        return np.array(out)

    def string(self, key: str, default: Any = _MISSING, choices: Iterable[str] = ()) -> str:
        value = self.value(key, default)
        if not isinstance(value, str):
            raise self.error(key, f"must be a string, got {type(value).__name__} {value!r}")
        allowed = tuple(choices)
        if allowed and value not in allowed:
            raise self.error(key, f"must be one of {', '.join(allowed)}, got {value!r}")
        return value

    def boolean(self, key: str, default: Any = _MISSING) -> bool:
        value = self.value(key, default)
        if not isinstance(value, bool):
            raise self.error(key, f"must be true or false, got {value!r}")
        return value

    def table(self, key: str, default: Any = _MISSING) -> dict[str, Any]:
        value = self.value(key, default)
        if not isinstance(value, dict):
            raise self.error(key, f"must be a table, got {type(value).__name__}")
        return value

    def finish(self, also_allowed: Iterable[str] = (), known: Iterable[str] = ()) -> None:
        """Refuse every key that no reader asked for (typos cannot pass silently), naming
        the closest of the allowed and the known keys (known: every key of this kind of
        table, for the suggestion)."""
        allowed = self.used | set(also_allowed)
        unknown = sorted(k for k in self.data if k not in allowed)
        if unknown:
            hint = did_you_mean(unknown[0], allowed | set(known))
            raise self.error(unknown[0], f"unknown key{hint}")
