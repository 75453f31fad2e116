"""Airframe text in the paper's parameters, for tests: FX6 (eq. 29) and NFX6 (eq. 30)."""

from __future__ import annotations

FX6_CHI = (-90.0, 90.0, 30.0, 210.0, -30.0, 150.0)  # seed NOTES 1
FX6_SPIN = ("CW", "CCW", "CW", "CCW", "CCW", "CW")  # P = (+1, -1, +1, -1, -1, +1)


def hexarotor_toml(k_f: float, k_tau: float, arm: float, tilt_deg: float = 0.0) -> str:
    """FX6 (tilt 0) or NFX6 (gamma_x_i = -P_i * tilt, seed NOTES 2) as an airframe file."""
    lines = [
        'name = "hex"',
        "[body]",
        "mass = 1.5",
        "Ixx = 0.03",
        "Iyy = 0.04",
        "Izz = 0.09",
        "[propulsion]",
        f"k_f = {k_f!r}",
        f"k_tau = {k_tau!r}",
        "omega_max = 1000.0",
    ]
    for i, (chi, spin) in enumerate(zip(FX6_CHI, FX6_SPIN, strict=True)):
        p = 1.0 if spin == "CW" else -1.0
        lines += [
            "[[rotors]]",
            f'name = "r{i + 1}"',
            f"chi = {chi!r}",
            f"l = {arm!r}",
            f'spin = "{spin}"',
            f"gamma_x = {-p * tilt_deg!r}",
        ]
    return "\n".join(lines) + "\n"
