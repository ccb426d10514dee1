"""Type stubs of the C++ module pi2kcca._core."""
from __future__ import annotations

import os
from typing import Any, Literal, Optional, Sequence, TypedDict, Union

import numpy as np
import numpy.typing as npt

_Array = npt.NDArray[np.float64]
_ArrayLike = npt.ArrayLike

# --- errors ---------------------------------------------------------------------------

class Error(RuntimeError): ...
class InvalidArgument(ValueError): ...
class UrdfError(InvalidArgument): ...
class IkError(Error): ...
class NumericalError(Error): ...

# --- robot ----------------------------------------------------------------------------

class JointLimits:
    @property
    def lower(self) -> _Array: ...
    @property
    def upper(self) -> _Array: ...
    @property
    def velocity(self) -> _Array: ...

class IkOptions:
    position_tolerance: float
    orientation_tolerance: float
    max_iterations: int
    random_restarts: int
    restart_seed: int
    def __init__(
        self,
        position_tolerance: float = 1e-9,
        orientation_tolerance: float = 1e-9,
        max_iterations: int = 500,
        random_restarts: int = 50,
        restart_seed: int = 1,
    ) -> None: ...

class Robot:
    @staticmethod
    def from_urdf(
        path: Union[str, os.PathLike[str]], base: Optional[str] = None, tip: Optional[str] = None
    ) -> Robot: ...
    @staticmethod
    def from_urdf_string(xml: str, base: Optional[str] = None, tip: Optional[str] = None) -> Robot: ...
    @property
    def n_joints(self) -> int: ...
    @property
    def base_link(self) -> str: ...
    @property
    def tip_link(self) -> str: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def joint_types(self) -> list[str]: ...
    @property
    def limits(self) -> JointLimits: ...
    def within_limits(self, q: _ArrayLike, tolerance: float = 0.0) -> bool: ...
    def fk(self, q: _ArrayLike) -> _Array: ...
    def fk_frame(self, q: _ArrayLike) -> _Array: ...
    def fk_batch(self, joints: _ArrayLike, *, out: Optional[_Array] = None) -> _Array: ...
    def fk_frame_batch(self, joints: _ArrayLike, *, out: Optional[_Array] = None) -> _Array: ...
    def jacobian(self, q: _ArrayLike) -> _Array: ...
    def jacobian_batch(self, joints: _ArrayLike, *, out: Optional[_Array] = None) -> _Array: ...
    def ik(self, position: _ArrayLike, seed: _ArrayLike, options: IkOptions = ...) -> _Array: ...
    def ik_pose(self, pose: _ArrayLike, seed: _ArrayLike, options: IkOptions = ...) -> _Array: ...

# --- Kcca -----------------------------------------------------------------------------

class Kcca:
    """Regularised KCCA (paper §3.2, eq. 14 with D_κ); ridge n·kappa on each centred kernel."""

    def __init__(
        self,
        kappa: float = 0.01,
        width_x: Optional[float] = None,
        width_y: Optional[float] = None,
        n_components: int = 1,
        solver: Literal["fast", "generalized_eigen"] = "fast",
    ) -> None: ...
    def fit(self, x: _ArrayLike, y: _ArrayLike) -> Kcca: ...
    def transform(self, x: _ArrayLike, y: _ArrayLike) -> tuple[_Array, _Array]: ...
    def heldout_correlation(self, x_test: _ArrayLike, y_test: _ArrayLike) -> float: ...
    def heldout_correlations(self, x_test: _ArrayLike, y_test: _ArrayLike) -> _Array: ...
    def loo_correlation(self) -> float: ...
    def loo_correlations(self) -> _Array: ...
    @property
    def correlations(self) -> _Array: ...
    @property
    def alpha(self) -> _Array: ...
    @property
    def beta(self) -> _Array: ...
    @property
    def widths(self) -> tuple[float, float]: ...
    @property
    def ridge(self) -> float: ...
    @property
    def kappa(self) -> float: ...
    @property
    def n_components(self) -> int: ...
    @property
    def solver(self) -> str: ...

# --- DMP (paper eqs. 1-3) -------------------------------------------------------------

class DmpOptions:
    def __init__(
        self,
        n_basis: int = 10,
        alpha_z: float = 25.0,
        beta_z: Optional[float] = None,
        phase_end: float = 0.01,
        forcing_scaling: Literal["goal_minus_start", "none"] = "goal_minus_start",
        fit_method: Literal["lwr", "least_squares"] = "lwr",
    ) -> None: ...
    n_basis: int
    alpha_z: float
    beta_z: float
    phase_end: float
    @property
    def alpha_s(self) -> float: ...
    @property
    def forcing_scaling(self) -> str: ...
    @property
    def fit_method(self) -> str: ...

class Dmp:
    def __init__(self, start: _ArrayLike, goal: _ArrayLike, tau: float, options: Optional[DmpOptions] = None) -> None: ...
    @staticmethod
    def fit(
        demonstration: _ArrayLike,
        dt: float,
        options: Optional[DmpOptions] = None,
        velocities: Optional[_ArrayLike] = None,
        accelerations: Optional[_ArrayLike] = None,
    ) -> Dmp: ...
    @staticmethod
    def fit_demonstrations(
        demonstrations: Sequence[_ArrayLike], dt: float, options: Optional[DmpOptions] = None
    ) -> Dmp: ...
    @property
    def n_dofs(self) -> int: ...
    @property
    def n_basis(self) -> int: ...
    @property
    def options(self) -> DmpOptions: ...
    @property
    def start(self) -> _Array: ...
    goal: _Array
    tau: float
    weights: _Array
    @property
    def centers(self) -> _Array: ...
    @property
    def widths(self) -> _Array: ...
    def phase(self, dt: float, n_steps: Optional[int] = None) -> _Array: ...
    def basis(self, dt: float, n_steps: Optional[int] = None) -> _Array: ...
    def rollout(self, dt: float, n_steps: Optional[int] = None) -> dict[str, _Array]: ...
    def rollout_batch(
        self,
        weights: _ArrayLike,
        dt: float,
        n_steps: Optional[int] = None,
        *,
        out: Optional[dict[str, _Array]] = None,
    ) -> dict[str, _Array]: ...

def minimum_jerk(start: _ArrayLike, goal: _ArrayLike, duration: float, dt: float) -> _Array: ...
def time_normalised(
    demonstrations: Sequence[_ArrayLike], dt: float, options: Optional[DmpOptions] = None
) -> list[_Array]: ...

# --- Task-space DMPs (position + unit quaternion; Ude et al. 2014) ---------------------

class PoseDmp:
    @staticmethod
    def fit(
        positions: _ArrayLike, quaternions: _ArrayLike, dt: float, options: Optional[DmpOptions] = None
    ) -> PoseDmp: ...
    @property
    def n_basis(self) -> int: ...
    tau: float
    @property
    def start_position(self) -> _Array: ...
    @property
    def goal_position(self) -> _Array: ...
    @property
    def start_quaternion(self) -> _Array: ...
    @property
    def goal_quaternion(self) -> _Array: ...
    def set_goal(self, position: _ArrayLike, quaternion: _ArrayLike) -> None: ...
    weights: _Array
    def rollout(self, dt: float, n_steps: Optional[int] = None) -> dict[str, _Array]: ...
    def rollout_batch(
        self,
        weights: _ArrayLike,
        dt: float,
        n_steps: Optional[int] = None,
        *,
        out: Optional[dict[str, _Array]] = None,
    ) -> dict[str, _Array]: ...

def joints_along_poses(
    robot: Robot, positions: _ArrayLike, quaternions: _ArrayLike, dt: float, seed: _ArrayLike,
    ik_options: Optional[IkOptions] = None,
) -> dict[str, _Array]: ...

# --- Tasks and learners (paper eqs. 4-6; PI2-CMA; PI^BB) ------------------------------

class ViaPoint:
    def __init__(
        self, time: float, target: _ArrayLike, space: Literal["cartesian", "joint"] = "cartesian", weight: float = 1.0
    ) -> None: ...
    time: float
    weight: float
    @property
    def target(self) -> _Array: ...
    @property
    def space(self) -> str: ...

class Task:
    term_names: list[str]
    def __init__(
        self,
        via_points: list[ViaPoint],
        robot: Optional[Robot] = None,
        acceleration_weight: float = 1.0,
        goal_weight: float = 1.0,
        goal_velocity_weight: float = 0.0,
        control_weight: float = 0.0,
        joint_limit_weight: float = 0.0,
    ) -> None: ...
    @property
    def via_points(self) -> list[ViaPoint]: ...

class History:
    method: str
    seed: int
    rollouts_per_update: int
    term_names: list[str]
    cost: _Array
    cost_terms: _Array
    rollout_mean_cost: _Array
    rollout_min_cost: _Array
    exploration: _Array
    weights: _Array
    trate: _Array
    mode: list[Literal["random", "record", "guided"]]  # per update
    correlations: _Array  # (updates, dofs): held-out correlation of the PCM in force; NaN: none / reference
    pcm: _Array  # pi2-kcca: (updates, dofs, dofs), NaN before the first fit; other methods: (0, dofs, dofs)
    # Dependence diagnostic, one row per (PCM fit, joint): update, joint (0-based), heldout,
    # significant, permuted (rows × permutations): held-out correlation with joint j's noise
    # permuted within each update.
    dependence: dict[str, _Array]
    log: list[str]
    final: dict[str, _Array]

class KccaGuidanceOptions(TypedDict, total=False):
    """PI2-KCCA (methods "pi2-kcca", "pi2-kcca-shuffled" only); any other key raises InvalidArgument."""

    trate_max: float  # record when Trate > trate_max (0.4)
    trate_min: float  # guide the next update when Trate < trate_min and a PCM exists (0.2)
    n_max: int  # resampled pairs kept, newest (100, >= 7)
    reference_joint: int  # (0)
    kappa: float  # KCCA regularisation, ridge n·kappa (0.01)
    reference_width: float  # kernel width of the reference joint (0: median heuristic)
    joint_width: float  # kernel width of the other joint (0: median heuristic)
    significance: float  # level of the one-sided held-out Fisher-z test (0.05)
    recorded_steps: int  # per-step noise: evenly spaced steps recorded per update (10)
    diagnostic_permutations: int  # permuted refits per coupling and PCM fit (10; 0: none)

class EvolutionPathOptions(TypedDict, total=False):
    """CMA-ES cumulation: Σ ← (1 − η − c1)Σ + ηΣ_new + c1·p·pᵀ."""

    enabled: bool  # (False)
    learning_rate: float  # c1 in (0, 1), η + c1 <= 1 (0.1)
    decay: float  # 1 − c_c in [0, 1) (0.7)

class CmaOptions(TypedDict, total=False):
    learning_rate: float  # η (0.5)
    min_relative_eigenvalue: float  # (1e-3)
    min_eigenvalue: float  # (1e-10)
    max_eigenvalue: float  # (1e12)
    evolution_path: EvolutionPathOptions

class CouplingOptions(TypedDict, total=False):
    """pi2-coupled only; any other key raises InvalidArgument."""

    reference_joint: int  # the joint coupled to every other (0)

class ViaPose:
    """Pass the tool pose at `time`: weight*|p - position|^2 + orientation_weight*angle^2."""
    def __init__(
        self, time: float, position: _ArrayLike, orientation: _ArrayLike, weight: float = 1.0,
        orientation_weight: float = 1.0,
    ) -> None: ...
    time: float
    weight: float
    orientation_weight: float
    @property
    def position(self) -> _Array: ...
    @property
    def orientation(self) -> _Array: ...

class TaskSpaceMovement:
    """A pose DMP learned in task space: IK per step, joint-space costs, via poses."""
    def __init__(
        self, dmp: PoseDmp, robot: Robot, task: Task, via_poses: list[ViaPose], ik_seed: _ArrayLike,
        joint_goal: _ArrayLike, ik_options: Optional[IkOptions] = None,
    ) -> None: ...
    @property
    def dmp(self) -> PoseDmp: ...
    @property
    def via_poses(self) -> list[ViaPose]: ...
    def costs(
        self,
        weights: _ArrayLike,
        dt: float,
        n_steps: Optional[int] = None,
        *,
        out: Optional[dict[str, Any]] = None,
    ) -> dict[str, Any]: ...

class Learner:
    def __init__(
        self,
        dmp: Union[Dmp, TaskSpaceMovement],
        task: Optional[Task] = None,
        method: Literal["pi2", "pi2-cma", "pi2bb", "pi2-kcca", "pi2-kcca-shuffled", "pi2-coupled", "pi2-block"] = "pi2-cma",
        rollouts: int = 10,
        updates: int = 100,
        dt: float = 0.001,
        n_steps: Optional[int] = None,
        sigma: Union[float, _ArrayLike] = 10.0,
        noise: Literal["per_rollout", "per_step"] = "per_rollout",
        h: float = 10.0,
        covariance: Literal["default", "decay", "adapt"] = "default",
        decay: float = 0.99,
        reuse: int = 0,
        cma: Optional[CmaOptions] = None,
        kcca: Optional[KccaGuidanceOptions] = None,
        coupling: Optional[CouplingOptions] = None,
        guidance: Literal["none", "kcca", "kcca-shuffled"] = "none",
    ) -> None: ...
    @property
    def method(self) -> str: ...
    def run(self, seed: int) -> History: ...

class _Pi2Module:
    def cost_to_go(self, per_step_costs: _ArrayLike) -> _Array: ...
    def path_probabilities(self, cost_to_go: _ArrayLike, h: float = 10.0) -> _Array: ...
    def episode_probabilities(self, costs: _ArrayLike, h: float = 10.0) -> _Array: ...
    def parameter_update(self, activations: _ArrayLike, basis: _ArrayLike, probabilities: _ArrayLike, eps: _ArrayLike) -> _Array: ...
    def weighted_covariance(self, eps: _ArrayLike, weights: _ArrayLike) -> _Array: ...
    def time_averaged_probabilities(self, probabilities: _ArrayLike) -> _Array: ...
    def clamp_eigenvalues(
        self, covariance: _ArrayLike, min_relative_eigenvalue: float = 1e-3, min_eigenvalue: float = 1e-10, max_eigenvalue: float = 1e12
    ) -> _Array: ...

pi2: _Pi2Module

class _CoupledModule:
    def coupling_mask(self, dofs: int, n_basis: int, reference_joint: int = 0, cross_blocks: bool = True) -> _Array: ...
    def covariance_step(
        self, covariance: _ArrayLike, estimate: _ArrayLike, mask: _ArrayLike, eta: float,
        min_relative_eigenvalue: float = 1e-3, min_eigenvalue: float = 1e-10, max_eigenvalue: float = 1e12,
        path_learning_rate: Optional[float] = None, path: Optional[_ArrayLike] = None,
    ) -> _Array: ...

coupled: _CoupledModule
