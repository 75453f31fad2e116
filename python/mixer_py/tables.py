"""Mixer tables of an airframe: command axes, mix, effectiveness, limits, scales.

Specification: docs/mixer.md section 1 (native normalization); the PX4 legacy
normalization and the frame option: docs/normalization.md. Frames: docs/conventions.md.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from .airframe import WRENCH_AXES, Airframe, Vector
from .allocation import allocation_matrix
from .analysis import RANK_RTOL, controllable_axes, controllable_directions, rank_info

Frame = Literal["flu", "frd"]
Normalization = Literal["native", "px4", "px4-ca"]
NORMALIZATIONS: tuple[Normalization, ...] = ("native", "px4", "px4-ca")
# Table axis -> wrench row of Gamma_B, in the fixed table order (docs/mixer.md section 1).
AXIS_WRENCH = {"roll": "tau_x", "pitch": "tau_y", "yaw": "tau_z", "fx": "fx", "fy": "fy",
               "thrust": "fz"}  # fmt: skip
TABLE_AXES = tuple(AXIS_WRENCH)
# Sign of each axis in the frd frame relative to flu; thrust stays up-positive.
FRD_SIGN = {"roll": 1.0, "pitch": -1.0, "yaw": -1.0, "fx": 1.0, "fy": -1.0, "thrust": 1.0}
# PX4's generator: B = pinv(A), A rows [roll, pitch, yaw, x, y, z] in FRD; its 4-dof
# table takes -z as the thrust column (upward thrust positive).
PX4_COLUMN = {"roll": 0, "pitch": 1, "yaw": 2, "fx": 3, "fy": 4, "thrust": 5}
PX4_MIN_SCALE = 1e-3  # PX4: column scales below this are replaced by 1
CA_MIN_ENTRY = 1e-3  # PX4 control allocator: entries below this count as zero, then are zeroed
FLT_EPSILON = float(np.finfo(np.float32).eps)
TABLE_DIGITS = 12  # significant digits kept: far above float32, far below LAPACK noise
ATTAINABLE_TOL = 1e-6  # projector entries below this count as zero
PX4_RULE = "roll, pitch, yaw and thrust when attainable, fx and fy when commandable alone"


@dataclass(frozen=True, eq=False)
class MixerTables:
    """One table set (docs/mixer.md section 1), N rotors and M axes.

    mix: N x M, motor output (normalized thrust) per command unit; effectiveness: M x N,
    command units per unit of motor output; output_min, output_max: N, limits of the
    output; scales: M, N*m (roll, pitch, yaw) or N (fx, fy, thrust) per command unit.
    """

    axes: tuple[str, ...]
    mix: Vector
    effectiveness: Vector
    output_min: Vector
    output_max: Vector
    scales: Vector
    rotor_names: tuple[str, ...]
    airframe: str
    frame: Frame
    normalization: Normalization
    rank: int
    note: str

    def __post_init__(self) -> None:
        n, m = len(self.rotor_names), len(self.axes)
        if not set(self.axes) <= set(TABLE_AXES) or len(set(self.axes)) != m:
            raise ValueError(f"{self.airframe}: bad table axes {self.axes}")
        shapes = {"mix": (n, m), "effectiveness": (m, n), "output_min": (n,),
                  "output_max": (n,), "scales": (m,)}  # fmt: skip
        for name, shape in shapes.items():
            array = np.array(getattr(self, name), dtype=np.float64)
            if array.shape != shape or not np.all(np.isfinite(array)):
                raise ValueError(f"{self.airframe}: {name} must be finite, shape {shape}")
            array.setflags(write=False)
            object.__setattr__(self, name, array)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, MixerTables):
            return NotImplemented
        return all(
            np.array_equal(getattr(self, f.name), getattr(other, f.name)) for f in fields(self)
        )

    __hash__ = None  # type: ignore[assignment]


def physical_effectiveness(airframe: Airframe) -> Vector:
    """Gamma_B diag(omega_max^2): wrench (N, N*m; FLU rows) per unit of motor output."""
    omega_max = np.array([r.omega_max for r in airframe.rotors])
    result: Vector = allocation_matrix(airframe) * omega_max**2
    return result


def axis_selector(axes: tuple[str, ...], frame: Frame) -> Vector:
    """S, M x 6: picks and signs the wrench rows of the table axes (docs/mixer.md 1)."""
    selector = np.zeros((len(axes), len(WRENCH_AXES)))
    for k, axis in enumerate(axes):
        sign = FRD_SIGN[axis] if frame == "frd" else 1.0
        selector[k, WRENCH_AXES.index(AXIS_WRENCH[axis])] = sign
    return selector


def attainability(gamma: Vector) -> Vector:
    """The 6 x 6 projector onto the wrenches the rotors can produce."""
    basis = controllable_directions(gamma)
    projector: Vector = basis.T @ basis
    return projector


def choose_axes(gamma: Vector, normalization: Normalization) -> tuple[str, ...]:
    """Native: the axes that can be commanded alone. px4: also roll, pitch, yaw or thrust
    when merely attainable (coupled), as PX4's 4-dof table keeps them."""
    alone = set(controllable_axes(gamma))
    diagonal = np.diag(attainability(gamma))
    chosen = []
    for axis in TABLE_AXES:
        row = WRENCH_AXES.index(AXIS_WRENCH[axis])
        coupled_ok = normalization != "native" and axis not in ("fx", "fy")
        if AXIS_WRENCH[axis] in alone or (coupled_ok and diagonal[row] > ATTAINABLE_TOL):
            chosen.append(axis)
    return tuple(chosen)


def axis_note(gamma: Vector, axes: tuple[str, ...], rank: int, px4: bool) -> str:
    """Why the table has these axes, and what happened to the others."""
    alone = [a for a in TABLE_AXES if AXIS_WRENCH[a] in controllable_axes(gamma)]
    projector = attainability(gamma)
    row = {a: WRENCH_AXES.index(AXIS_WRENCH[a]) for a in TABLE_AXES}
    others = [a for a in TABLE_AXES if a not in alone]
    lost = [a for a in others if projector[row[a], row[a]] <= ATTAINABLE_TOL]
    rule = PX4_RULE if px4 else "the axes that can be commanded alone"
    parts = [f"Rank {rank}; axes {', '.join(axes)}: {rule} (docs/normalization.md)."]
    if lost:
        parts.append(f"Not attainable by any rotor thrusts: {', '.join(lost)}.")
    for axis in (a for a in others if a not in lost):
        partners = [b for b in others if b != axis and abs(projector[row[b], row[axis]]) > 1e-6]
        kept = "; kept as PX4's least-squares column" if axis in axes else ""
        parts.append(f"{axis}: coupled with {', '.join(partners)} (only together{kept}).")
    if rank > len(alone):
        parts.append(
            f"Rank {rank} but only {len(alone)} single axes can be commanded alone: the other "
            f"{rank - len(alone)} attainable direction(s) mix coupled axes."
        )
    return " ".join(parts)


def native_mix(e_phys: Vector, axes: tuple[str, ...], frame: Frame) -> tuple[Vector, Vector]:
    """mix and scales of docs/mixer.md section 1 (the thrust scale may be <= 0: checked
    by the caller).

    mix_phys = pinv(E_full) S^T: minimum-norm outputs that make exactly the axis' wrench
    and nothing on the other five rows; equal to pinv(S E_full) when the unselected rows
    of E_full are zero (all flat and rank-6 frames), see docs/normalization.md.
    """
    mix_phys: Vector = np.linalg.pinv(e_phys, rtol=RANK_RTOL) @ axis_selector(axes, frame).T
    peak = np.abs(mix_phys).max(axis=0)
    scales = np.ones(len(axes))
    for group in (("roll", "pitch"), ("yaw",), ("fx", "fy")):
        members = [k for k, a in enumerate(axes) if a in group]
        if members:
            scales[members] = 0.5 / peak[members].max()
    if "thrust" in axes:
        top = mix_phys[:, axes.index("thrust")].max()
        scales[axes.index("thrust")] = 1.0 / top if top > 0.0 else 0.0
    return mix_phys * scales, scales


def px4_normalized_mix(e_phys: Vector) -> tuple[Vector, NDArray[np.bool_]]:
    """PX4's legacy generator on E_phys: B = pinv(A) scaled per column as PX4's
    normalize_mix_px4 does. Returns B_px (N x 6, PX4 column order roll, pitch, yaw,
    x, y, z; FRD) and which column scales PX4's 1e-3 rule replaced by 1."""
    a_frd = np.diag([1.0, -1.0, -1.0, 1.0, -1.0, -1.0]) @ e_phys
    b = np.linalg.pinv(a_frd[[3, 4, 5, 0, 1, 2]])  # PX4's A: torque rows, then force rows
    norm, peak = np.linalg.norm(b, axis=0), np.abs(b).max(axis=0)
    scale = np.empty(6)
    scale[0:2] = max(norm[0], norm[1]) / np.sqrt(b.shape[0] / 2.0)
    scale[2] = peak[2]
    scale[3:5] = max(peak[3], peak[4])
    scale[5] = -b[:, 5].sum() / max(np.count_nonzero(b[:, 5]), 1)
    replaced = np.abs(scale) < PX4_MIN_SCALE
    scale[replaced] = 1.0
    b_px: Vector = b / scale
    return b_px, replaced


def px4_ca_normalized_mix(e_phys: Vector) -> tuple[Vector, NDArray[np.bool_]]:
    """PX4's control allocator (ControlAllocationPseudoInverse, normalize_rpy on) on E_phys:
    roll and pitch share sqrt(|B_col|^2 / (n / 2)) over the n actuators whose entry is
    above 1e-3, the larger of the two; yaw the largest (signed) entry of its column; each
    thrust axis the mean |entry| over its non-zero entries (z first; an empty x or y
    column takes z's scale); then entries below 1e-3 are set to 0. Same return as
    px4_normalized_mix; no scale is replaced, so the mask is all False."""
    a_frd = np.diag([1.0, -1.0, -1.0, 1.0, -1.0, -1.0]) @ e_phys
    b = np.linalg.pinv(a_frd[[3, 4, 5, 0, 1, 2]])
    scale = np.ones(6)
    shared = []
    for k in (0, 1):
        count = np.count_nonzero(np.abs(b[:, k]) > CA_MIN_ENTRY)
        shared.append(np.sqrt(np.sum(b[:, k] ** 2) / (count / 2.0)) if count else 1.0)
    scale[0:2] = max(shared)
    scale[2] = b[:, 2].max()
    for k in (5, 4, 3):
        magnitude = np.abs(b[:, k])
        count = np.count_nonzero(magnitude > FLT_EPSILON)
        scale[k] = magnitude.sum() / count if count else scale[5]
    scale[scale <= FLT_EPSILON] = 1.0  # PX4 divides only by scales above FLT_EPSILON
    b_ca: Vector = b / scale
    b_ca[np.abs(b_ca) < CA_MIN_ENTRY] = 0.0
    return b_ca, np.zeros(6, dtype=bool)


def px4_mix(
    e_phys: Vector, axes: tuple[str, ...], frame: Frame, normalization: Normalization
) -> tuple[Vector, str]:
    """PX4's columns of the axes (frd, thrust = -z), flipped to flu when asked; a note."""
    if normalization == "px4-ca":
        b_px, replaced = px4_ca_normalized_mix(e_phys)
    else:
        b_px, replaced = px4_normalized_mix(e_phys)
    signs = [-1.0 if a == "thrust" else 1.0 for a in axes]
    if frame == "flu":
        signs = [s * FRD_SIGN[a] for s, a in zip(signs, axes, strict=True)]
    mix = b_px[:, [PX4_COLUMN[a] for a in axes]] * np.array(signs)
    hit = [a for a in axes if replaced[PX4_COLUMN[a]]]
    return mix, (f" PX4's 1e-3 rule set the scale of {', '.join(hit)} to 1." if hit else "")


def normalized(
    airframe: Airframe, axes: tuple[str, ...], frame: Frame, normalization: Normalization
) -> tuple[Vector, Vector, Vector, str]:
    """mix, effectiveness, scales and a note for the chosen normalization."""
    e_phys = physical_effectiveness(airframe)
    e_axes = axis_selector(axes, frame) @ e_phys
    if normalization == "native":
        mix, scales = native_mix(e_phys, axes, frame)
        return mix, e_axes / np.where(scales > 0.0, scales, 1.0)[:, None], scales, ""
    mix, note = px4_mix(e_phys, axes, frame, normalization)
    effectiveness = np.linalg.pinv(mix).astype(np.float64)
    return mix, effectiveness, np.diag(e_axes @ mix).copy(), note  # own wrench per unit


def mixer_tables(
    airframe: Airframe, frame: Frame | None = None, normalization: Normalization = "native"
) -> MixerTables:
    """The tables of an airframe. frame None: "flu" for native, "frd" (PX4's own) for the
    PX4 normalizations.

    Raises ValueError naming the airframe file when no table can be made.
    """
    label = airframe.source_file or airframe.name
    frame = ("flu" if normalization == "native" else "frd") if frame is None else frame
    if normalization not in NORMALIZATIONS or frame not in ("flu", "frd"):
        raise ValueError(f"{label}: unknown normalization {normalization!r} or frame {frame!r}")
    gamma = allocation_matrix(airframe)
    rank = rank_info(gamma).rank
    axes = choose_axes(gamma, normalization)
    if not axes:
        raise ValueError(f"{label}: no axis can be commanded (rank {rank}): no mixer table")
    mix, effectiveness, scales, extra = normalized(airframe, axes, frame, normalization)
    note = axis_note(gamma, axes, rank, normalization != "native") + extra
    if "thrust" in axes and not scales[axes.index("thrust")] > 0.0:
        raise ValueError(f"{label}: the rotors cannot make upward thrust: no mixer table")
    return MixerTables(
        axes=axes, mix=tidy(mix), effectiveness=tidy(effectiveness),
        output_min=tidy(output_minimum(airframe)), output_max=np.ones(airframe.rotor_count),
        scales=tidy(scales),
        rotor_names=tuple(airframe.rotor_names), airframe=airframe.name, frame=frame,
        normalization=normalization, rank=rank, note=note,
    )  # fmt: skip


def output_minimum(airframe: Airframe) -> Vector:
    """Lowest output per rotor: omega_min |omega_min| / omega_max^2 (0, or -1 reversible)."""
    return np.array([r.squared_speed_limits[0] / r.omega_max**2 for r in airframe.rotors])


def tidy(values: Vector) -> Vector:
    """values rounded to TABLE_DIGITS significant digits, and to 0 below 10^-TABLE_DIGITS
    of the largest: generated files then do not change with the last bits of the LAPACK
    build (pinv's rounding noise)."""
    array = np.asarray(values, dtype=np.float64)
    floor = 10.0**-TABLE_DIGITS * (np.abs(array).max() if array.size else 0.0)
    flat = [float(f"{v:.{TABLE_DIGITS}g}") + 0.0 if abs(v) > floor else 0.0 for v in array.flat]
    return np.array(flat, dtype=np.float64).reshape(array.shape)
