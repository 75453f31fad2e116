import numpy as np
from numpy.typing import NDArray

def allocation_matrix(
    positions: NDArray[np.float64],
    axes: NDArray[np.float64],
    k_f: NDArray[np.float64],
    k_tau: NDArray[np.float64],
    spin: NDArray[np.int32],
) -> NDArray[np.float64]: ...

class Plant:
    """The plant step of mixer_py.sim in C++ (cpp/include/mixer_sim/plant.hpp).

    State layout (13 + N): position (3, m, earth), velocity (3, m/s, earth),
    q_world_body (4, [w, x, y, z]), angular velocity (3, rad/s, body), rotor speeds (N, rad/s).
    """

    rotor_count: int
    time: float
    def __init__(
        self,
        mass: float,
        gravity: float,
        inertia: NDArray[np.float64],
        B_wrench_u: NDArray[np.float64],
        rotor_momentum_axes: NDArray[np.float64],
        omega_min: NDArray[np.float64],
        omega_max: NDArray[np.float64],
        time_constant: NDArray[np.float64],
        reversible: NDArray[np.float64],
        thrust_model_factor: float,
    ) -> None: ...
    def step_speeds(
        self, speed_command: NDArray[np.float64], dt: float, steps: int = 1
    ) -> None: ...
    def step_commands(self, command: NDArray[np.float64], dt: float, steps: int = 1) -> None: ...
    def read_state(self, out: NDArray[np.float64]) -> None: ...
    def state(self) -> NDArray[np.float64]: ...
    def set_state(self, state: NDArray[np.float64]) -> None: ...
    def set_disturbance(
        self, force_world: NDArray[np.float64], torque_body: NDArray[np.float64]
    ) -> None: ...
    def set_allocation(self, B_wrench_u: NDArray[np.float64]) -> None: ...
    def set_aerodynamics(
        self,
        parasitic_drag: NDArray[np.float64],
        rotor_position: NDArray[np.float64],
        rotor_axis: NDArray[np.float64],
        k_d: NDArray[np.float64],
        k_z: NDArray[np.float64],
        k_h: NDArray[np.float64],
        k_flap: NDArray[np.float64],
    ) -> None: ...
    def set_wind(self, wind_world: NDArray[np.float64]) -> None: ...
    def set_speed_scale(self, scale: float) -> None: ...

class ControlLaw:
    """sim.control_law.control_step in C++ (cpp/include/mixer_sim/control_law.hpp).

    gains: the 14 floats of ControllerGains from rate to min_thrust, in field order;
    source, inverse_scale: per table axis its physical axis and 1 / scale; sat_index: the
    table position of each physical axis (-1: absent). step writes the M commands and the
    desired attitude (4) in place; set_saturation applies windup_flags for the next cycle.
    """

    def __init__(
        self, mass: float, gravity: float, inertia: list[float], gains: list[float],
        source: list[int], inverse_scale: list[float], sat_index: list[int],
        fully_actuated: bool, lateral_force: float, yaw_acceleration: float,
    ) -> None: ...  # fmt: skip
    def set_target(self, target: list[float], q_fixed: list[float] | None) -> None: ...
    def step(
        self, state: NDArray[np.float64], dt: float, command: NDArray[np.float64],
        desired: NDArray[np.float64],
    ) -> None: ...  # fmt: skip
    def set_saturation(
        self, saturation: NDArray[np.int8], motor_limit: NDArray[np.int8]
    ) -> None: ...
    @property
    def velocity_integral(self) -> list[float]: ...
    @property
    def rate_integral(self) -> list[float]: ...

# --- mixer (cpp/src/bindings/bind_mixer*.cpp, bind_output_model.cpp; docs/mixer.md) ---
# (imports here, not at the top: this section is appended to a shared stub file)
from collections.abc import Sequence  # noqa: E402
from typing import NamedTuple  # noqa: E402

from numpy.typing import ArrayLike  # noqa: E402

FLAG_INPUT_INVALID: int
FLAG_SLEW_LIMITED: int
FLAG_ENSURE_FAILED: int
FLAG_ALLOCATION_INFEASIBLE: int  # prioritized: no output zeroes the non-thrust groups
FLAG_ITERATION_CAP: int  # prioritized: the iteration cap was hit

class MixOutput(NamedTuple):
    """One cycle (docs/mixer.md section 5): N = rotors, M = axes."""

    outputs: NDArray[np.float32]  # (N,) motor commands y
    thrust: NDArray[np.float32]  # (N,) normalized thrust of the outputs
    achieved: NDArray[np.float32]  # (M,) effectiveness @ thrust, command units
    unallocated: NDArray[np.float32]  # (M,) demand - achieved
    saturation: NDArray[np.int8]  # (M,) +1 / -1 not delivered upwards / downwards
    motor_limit: NDArray[np.int8]  # (N,) +1 upper, -1 lower, 0 between, +2 stopped
    flags: int  # FLAG_* bits

class MixBatch(NamedTuple):
    """K cycles in a row: the fields of MixOutput with a leading K axis."""

    outputs: NDArray[np.float32]  # (K, N)
    thrust: NDArray[np.float32]  # (K, N)
    achieved: NDArray[np.float32]  # (K, M)
    unallocated: NDArray[np.float32]  # (K, M)
    saturation: NDArray[np.int8]  # (K, M)
    motor_limit: NDArray[np.int8]  # (K, N)
    flags: NDArray[np.uint32]  # (K,)

def thrust_from_command(y: ArrayLike, f: ArrayLike) -> NDArray[np.float32]: ...
def command_from_thrust(t: ArrayLike, f: ArrayLike) -> NDArray[np.float32]: ...

class Mixer:
    """The C++ mixer for N in [1, 16] rotors and M in [1, 6] axes (float32 inside).

    axes: subset of ("roll", "pitch", "yaw", "fx", "fy", "thrust"), in that order;
    mix (N, M), effectiveness (M, N), output_min / output_max (N,), scales (M,) or None.
    """

    algorithm: str  # "clip", "px4", "px4-ca" or "prioritized" (default "px4")
    airmode: int  # 0 disabled, 1 roll/pitch, 2 roll/pitch/yaw
    thrust_model_factor: float  # f in [0, 1]
    idle: float  # idle motor command in [0, 1)
    slew_rate: float  # motor command units per second, 0 = off
    yaw_headroom: float  # px4 mix_yaw headroom above output_max, [0, 1]
    budget: float  # prioritized: thrust may rise to d_t + budget (1 - d_t), [0, 1]
    yaw_reserve: float  # prioritized: yaw kept up to this before thrust, [0, 1]
    order: list[str]  # prioritized: a permutation of "attitude", "thrust", "yaw", "force"
    @property
    def rotor_count(self) -> int: ...
    @property
    def axis_count(self) -> int: ...
    @property
    def instance_axes(self) -> int: ...  # M of the C++ Mixer<N, M>: 4 if axis_count <= 4, else 6
    @property
    def stopped(self) -> list[bool]: ...
    def __init__(
        self,
        axes: Sequence[str],
        mix: ArrayLike,
        effectiveness: ArrayLike,
        output_min: ArrayLike,
        output_max: ArrayLike,
        scales: ArrayLike | None = None,
    ) -> None: ...
    def mix_one(self, command: ArrayLike, dt: float = 0.0) -> MixOutput: ...
    def mix_batch(self, commands: ArrayLike, dt: float = 0.0) -> MixBatch:
        """Mixes every row (K x M) in one call, GIL released. The result arrays are views of
        one block the Mixer keeps after the call and reuses for the next batch of the same
        size once no result of it is referenced any more (a large fresh block costs the
        kernel's page zeroing); so a Mixer holds at most one batch's memory until it goes."""
    def reset(self) -> None: ...
    def set_stopped(self, mask: int | Sequence[bool] | NDArray[np.bool_]) -> None: ...
    @staticmethod
    def _builds() -> int: ...  # Mixer<N, M>s built so far (constructors; config sets if shared)

class FailoverMixer:
    """mixer/failover.hpp: the healthy Mixer's tables, config and state, and one Mixer's
    tables per rotor failure (failure[i]: rotor i failed); each cycle mixes with the one
    the stopped mask selects (exactly one stopped rotor: its table; else the healthy)."""

    def __init__(self, healthy: Mixer, failure: Sequence[Mixer]) -> None: ...
    def mix_one(self, command: ArrayLike, dt: float = 0.0) -> MixOutput: ...
    def reset(self) -> None: ...
    def set_stopped(self, mask: Sequence[bool]) -> None: ...
    @staticmethod
    def _builds() -> int: ...  # FailoverMixer<N, M>s built so far (by constructors only)
