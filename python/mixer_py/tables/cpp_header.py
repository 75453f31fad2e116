"""The C++ header form of a table set: `mixer::MixerTables<N, M>` (cpp/include/mixer/tables.hpp),
constexpr, plus the airframe's identity (name, content hash, generator version).

Floats are printed with 9 significant digits of their float32 value, so that each
literal is exactly the float the table holds (docs/mixer.md section 1).
"""

from __future__ import annotations

import re
import textwrap

import numpy as np

from .model import MixerTables

CPP_AXIS = {"roll": "Roll", "pitch": "Pitch", "yaw": "Yaw", "fx": "ForceX", "fy": "ForceY",
            "thrust": "Thrust"}  # fmt: skip
_KEYWORDS = """
alignas alignof and and_eq asm auto bitand bitor bool break case catch char char8_t char16_t
char32_t class co_await co_return co_yield compl concept const consteval constexpr constinit
const_cast continue decltype default delete do double dynamic_cast else enum explicit export
extern false float for friend goto if inline int long mutable namespace new noexcept not
not_eq nullptr operator or or_eq private protected public register reinterpret_cast requires
return short signed sizeof static static_assert static_cast struct switch template this
thread_local throw true try typedef typeid typename union unsigned using virtual void
volatile wchar_t while xor xor_eq
"""
CPP_KEYWORDS = frozenset(_KEYWORDS.split())
INDENT = "    "


def cpp_identifier(name: str) -> str:
    """A valid, unreserved C++ identifier made of the name: lowercase, [a-z0-9_] only."""
    text = re.sub(r"_+", "_", re.sub(r"[^a-z0-9_]", "_", name.lower())).strip("_")
    if not text:
        text = "airframe"
    if text[0].isdigit():
        text = "airframe_" + text
    return text + "_" if text in CPP_KEYWORDS else text


def cpp_float(value: float) -> str:
    """A float literal for the float32 nearest to value: 9 significant digits, `f` suffix."""
    text = f"{float(np.float32(value)) + 0.0:.9g}"  # + 0.0 prints -0 as 0
    if not any(c in text for c in ".e"):
        text += ".0"
    return text + "f"


def cpp_string(text: str) -> str:
    """A C++ string literal; non-ASCII, quotes, backslashes and ? are escaped (octal)."""
    out = []
    for byte in text.encode("utf-8"):
        char = chr(byte)
        printable = 0x20 <= byte < 0x7F and char not in '"\\?'
        out.append(char if printable else f"\\{byte:03o}")
    return '"' + "".join(out) + '"'


def _row(values: np.ndarray) -> str:
    return "{" + ", ".join(cpp_float(v) for v in values) + "}"


def _matrix(rows: np.ndarray, labels: tuple[str, ...], what: str) -> list[str]:
    lines = [f"{INDENT}// {what}", f"{INDENT}{{"]
    for row, label in zip(rows, labels, strict=True):
        lines.append(f"{INDENT * 2}{_row(row)},  // {cpp_string(label)[1:-1]}")
    return [*lines, f"{INDENT}}},"]


def _table_initializer(tables: MixerTables) -> list[str]:
    n, m = len(tables.rotor_names), len(tables.axes)
    axes = ", ".join(f"mixer::Axis::{CPP_AXIS[a]}" for a in tables.axes)
    return [
        f"inline constexpr mixer::MixerTables<{n}, {m}> tables{{",
        f"{INDENT}// axes (command columns, in order)",
        f"{INDENT}{{{axes}}},",
        *_matrix(tables.mix, tables.rotor_names, "mix[rotor][axis]: motor output per command unit"),
        *_matrix(tables.effectiveness, tables.axes,
                 "effectiveness[axis][rotor]: command units per unit of motor output"),
        f"{INDENT}// output_min, output_max (normalized thrust)",
        f"{INDENT}{_row(tables.output_min)},",
        f"{INDENT}{_row(tables.output_max)},",
        f"{INDENT}// scales: N*m (roll, pitch, yaw) or N (fx, fy, thrust) per command unit",
        f"{INDENT}{_row(tables.scales)},",
        "};",
    ]  # fmt: skip


def _failure_initializer(tables: MixerTables, failure: tuple[MixerTables, ...]) -> list[str]:
    """failure_tables[i]: rotor i failed (tables.failure_tables), for mixer::FailoverMixer."""
    n, m = len(tables.rotor_names), len(tables.axes)
    lines = ["// failure_tables[i]: rotor i failed, the others' pseudo-inverse with the healthy",
             "// scales (docs/mixer.md section 6); for mixer::FailoverMixer (mixer/failover.hpp).",
             f"inline constexpr mixer::MixerTables<{n}, {m}> failure_tables[{n}] = {{"]  # fmt: skip
    for name, table in zip(tables.rotor_names, failure, strict=True):
        body = _table_initializer(table)[1:-1]
        lines += [f"{INDENT}{{  // {cpp_string(name)[1:-1]} failed",
                  *(INDENT + line for line in body), f"{INDENT}}},"]  # fmt: skip
    return [*lines, "};", ""]


def cpp_header(
    tables: MixerTables, content_hash: str, generator_version: str,
    failure: tuple[MixerTables, ...] = (),
) -> str:  # fmt: skip
    """The header text. content_hash: sha256 hex of the airframe file's bytes; failure: the
    failure tables (one per rotor, tables.failure_tables) or () for none."""
    n = len(tables.rotor_names)
    names = ", ".join(cpp_string(name) for name in tables.rotor_names)
    note = textwrap.wrap(tables.note, 92, break_on_hyphens=False)
    strings = {"airframe_name": tables.airframe, "content_hash": content_hash,
               "generator_version": generator_version, "normalization": tables.normalization,
               "frame": tables.frame, "note": tables.note}  # fmt: skip
    return "\n".join([
        f"// Mixer tables of the airframe {cpp_string(tables.airframe)[1:-1]}, generated by",
        f"// mixer-py generate (mixer_py {generator_version}): do not edit, regenerate.",
        f"// Airframe file sha256: {content_hash}",
        f"// Normalization {tables.normalization}, frame {tables.frame}; axes "
        f"{', '.join(tables.axes)}.",
        "// Specification: docs/mixer.md section 1; frames and signs: docs/conventions.md.",
        *(f"// {line}" for line in note),
        "#pragma once",
        "",
        '#include "mixer/tables.hpp"',
        "",
        f"namespace mixer_tables::{cpp_identifier(tables.airframe)} {{",
        "",
        *_table_initializer(tables),
        "",
        *(_failure_initializer(tables, failure) if failure else []),
        f"static_assert(tables.rotor_count == {n}, \"rotor count\");",
        f"static_assert(tables.axis_count == {len(tables.axes)}, \"axis count\");",
        "",
        f"inline constexpr const char* rotor_names[{n}] = {{{names}}};",
        *(f"inline constexpr const char* {key} = {cpp_string(value)};"
          for key, value in strings.items()),
        f"inline constexpr int rank = {tables.rank};",
        "",
        f"}}  // namespace mixer_tables::{cpp_identifier(tables.airframe)}",
        "",
    ])  # fmt: skip
