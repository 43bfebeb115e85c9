"""Type stubs of the compiled module ``rrss._rrss`` (re-exported by ``rrss``)."""

from collections.abc import Sequence as _Seq
from os import PathLike
from typing import Any, Literal, final, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

_F64 = NDArray[np.float64]
_LawLike = str | Law
_PerLeg = float | _Seq[float]
_PerLegOpt = float | _Seq[float | None] | None
_KMix = float | Literal["constrained", "entropy", "entropy-literal"]

__all__ = [
    "LAW_NAMES",
    "ArmPeaks",
    "Coefficients",
    "Cycle",
    "Fastest",
    "GatePlan",
    "Law",
    "PlanError",
    "Profile",
    "Robot",
    "Sequence",
    "__version__",
    "fastest_feasible",
    "plan_gate",
    "simd_level",
    "standard_move",
    "sweep_kmix",
]

__version__: str
LAW_NAMES: tuple[str, ...]

class PlanError(ValueError):
    """A plan, pose or argument was rejected; the message names the bad argument."""

@final
class Robot:
    def __new__(
        cls,
        *,
        r1: float | None = None,
        r2: float | None = None,
        l1: float | None = None,
        l2: float | None = None,
        zeta1: float | None = None,
        zeta2: float | None = None,
        zeta3: float | None = None,
        alpha_min: float | None = None,
        alpha_max: float | None = None,
        min_transmission: float | None = None,
        min_parallel: float | None = None,
        work_plane_z: float | None = None,
        branch: Literal["elbow-out", "elbow-in"] | None = None,
        qd_max: float | None = None,
        qdd_max: float | None = None,
    ) -> Robot: ...
    @staticmethod
    def from_toml(path: str | PathLike[str]) -> Robot: ...
    @staticmethod
    def from_toml_str(text: str) -> Robot: ...
    def to_toml(self) -> str: ...
    @property
    def arm_limits(self) -> dict[str, float]: ...
    @property
    def geometry(self) -> dict[str, float]: ...
    @property
    def limits(self) -> dict[str, Any]: ...
    def ik(self, pose: ArrayLike) -> _F64: ...
    def fk(
        self,
        alpha: ArrayLike,
        *,
        seed: ArrayLike | None = None,
        tolerance: float | None = None,
        max_iterations: int | None = None,
    ) -> _F64: ...
    def jacobian(self, pose: ArrayLike) -> _F64: ...
    def joint_state(
        self,
        pose: ArrayLike,
        velocity: ArrayLike | None = None,
        acceleration: ArrayLike | None = None,
    ) -> tuple[_F64, _F64, _F64]: ...
    def conditioning(self, pose: ArrayLike) -> tuple[Any, _F64, Any]: ...

@final
class Coefficients:
    @property
    def cv(self) -> float: ...
    @property
    def ca(self) -> float: ...
    @property
    def cj(self) -> float | None: ...

@final
class Law:
    def __new__(cls, name: str, lambda1: float | None = None) -> Law: ...
    @property
    def name(self) -> str: ...
    @property
    def lambda1(self) -> float | None: ...
    @property
    def has_cruise(self) -> bool: ...
    def coefficients(self) -> Coefficients: ...
    def plan(
        self,
        distance: float,
        *,
        a_max: float | None = None,
        duration: float | None = None,
        v_max: float | None = None,
    ) -> Profile: ...

@final
class Profile:
    @property
    def law(self) -> Law: ...
    @property
    def distance(self) -> float: ...
    @property
    def duration(self) -> float: ...
    @overload
    def evaluate(self, t: float) -> tuple[float, float, float, float]: ...
    @overload
    def evaluate(self, t: ArrayLike) -> tuple[Any, Any, Any, Any]: ...
    def peaks(self) -> tuple[float, float, float | None]: ...

@final
class ArmPeaks:
    @property
    def qd(self) -> float: ...
    @property
    def qd_chain(self) -> int: ...
    @property
    def qd_time(self) -> float: ...
    @property
    def qdd(self) -> float: ...
    @property
    def qdd_chain(self) -> int: ...
    @property
    def qdd_time(self) -> float: ...

@final
class GatePlan:
    @property
    def k_mix(self) -> float: ...
    @property
    def k_mix_min(self) -> float: ...
    @property
    def duration(self) -> float: ...
    @property
    def leg_durations(self) -> tuple[float, float, float]: ...
    @property
    def starts(self) -> tuple[float, float, float]: ...
    @property
    def a_max(self) -> tuple[float, float, float]: ...
    @property
    def rotation_a_max(self) -> float: ...
    @property
    def pick(self) -> _F64: ...
    @property
    def place(self) -> _F64: ...
    @property
    def lift(self) -> float: ...
    @property
    def robot(self) -> Robot: ...
    @property
    def peaks(self) -> ArmPeaks: ...
    @property
    def sweep(self) -> dict[str, _F64] | None: ...
    def evaluate(self, t: ArrayLike) -> tuple[_F64, _F64, _F64]: ...
    def sample(self, dt: float, *, positions_only: bool = False) -> dict[str, _F64]: ...

@final
class Cycle:
    def __new__(cls, forward: GatePlan, back: GatePlan, dwell: float = 0.0) -> Cycle: ...
    @property
    def forward(self) -> GatePlan: ...
    @property
    def back(self) -> GatePlan: ...
    @property
    def dwell(self) -> float: ...
    @property
    def duration(self) -> float: ...
    @property
    def cycles_per_minute(self) -> float: ...
    @property
    def robot(self) -> Robot: ...
    def evaluate(self, t: ArrayLike) -> tuple[_F64, _F64, _F64]: ...
    def sample(self, dt: float, *, positions_only: bool = False) -> dict[str, _F64]: ...

@final
class Sequence:
    def __new__(cls, plans: _Seq[GatePlan], dwell: float | _Seq[float] | None = None) -> Sequence: ...
    @property
    def plans(self) -> list[GatePlan]: ...
    @property
    def dwells(self) -> list[float]: ...
    @property
    def starts(self) -> _F64: ...
    @property
    def duration(self) -> float: ...
    @property
    def robot(self) -> Robot: ...
    def evaluate(self, t: ArrayLike) -> tuple[_F64, _F64, _F64]: ...
    def sample(self, dt: float, *, positions_only: bool = False) -> dict[str, _F64]: ...
    def __len__(self) -> int: ...

@final
class Fastest:
    @property
    def scale(self) -> float: ...
    @property
    def binding(self) -> str: ...
    @property
    def plan(self) -> GatePlan: ...

def standard_move(work_plane_z: float | None = None) -> tuple[_F64, _F64, float]: ...
def simd_level() -> Literal["avx512", "avx2", "baseline"]: ...
def plan_gate(
    pick: ArrayLike,
    place: ArrayLike,
    lift: float,
    *,
    a_max: _PerLeg,
    robot: Robot | None = None,
    law: _LawLike | _Seq[_LawLike] | None = None,
    v_max: _PerLegOpt = None,
    rotation_a_max: float | None = None,
    rotation_v_max: float | None = None,
    k_mix: _KMix | None = None,
    qd_max: float | None = None,
    qdd_max: float | None = None,
    z_min: float | None = None,
    radius: float | None = None,
    dk: float | None = None,
) -> GatePlan: ...
def sweep_kmix(
    pick: ArrayLike,
    place: ArrayLike,
    lift: float,
    *,
    a_max: _PerLeg,
    robot: Robot | None = None,
    law: _LawLike | _Seq[_LawLike] | None = None,
    v_max: _PerLegOpt = None,
    rotation_a_max: float | None = None,
    rotation_v_max: float | None = None,
    dk: float | None = None,
) -> dict[str, _F64]: ...
def fastest_feasible(
    pick: ArrayLike,
    place: ArrayLike,
    lift: float,
    *,
    a_max: _PerLeg,
    robot: Robot | None = None,
    law: _LawLike | _Seq[_LawLike] | None = None,
    rotation_a_max: float | None = None,
    k_mix: float = 1.0,
    qd_max: float | None = None,
    qdd_max: float | None = None,
) -> Fastest: ...
