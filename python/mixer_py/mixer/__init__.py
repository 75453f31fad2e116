"""Stage 4: the mixer, from Python.

`cpp_mixer` (the compiled C++ mixer, `mixer_py._core.Mixer`, configured from
MixerSettings) -> `mix_csv` (`mixer-py mix`); `reference` is its independent float64
numpy oracle (docs/mixer.md).
"""

from __future__ import annotations

from .cpp_mixer import ALGORITHMS, MixerSettings, cpp_mixer, failover_mixer, mix_commands
from .mix_csv import mix_csv
from .reference import ReferenceResult, reference_mix

__all__ = [
    "ALGORITHMS",
    "MixerSettings",
    "ReferenceResult",
    "cpp_mixer",
    "failover_mixer",
    "mix_commands",
    "mix_csv",
    "reference_mix",
]
