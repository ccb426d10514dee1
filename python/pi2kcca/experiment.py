"""An experiment from a validated config: the Robot, the demonstration, the DMP fitted to
it, the Task and one Learner per method; and :func:`run_experiment`, which runs every
method × seed on a process pool into a results folder (layout in ``run_store``) and
writes the report.

Each run depends only on (config, method, seed): its random seed is derived from the
seed alone (the same stream for every method), so results do not depend on the number
of workers or on which runs were already finished when an experiment is resumed.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional, Sequence, Union

import numpy as np
import yaml

from . import _core, run_store
from .config import GUIDED_METHODS, ExperimentConfig, dump_config, load_config
from .config_errors import ConfigError, format_location
from .config_limits import MAX_RUN_DOUBLES, run_doubles
from .demonstration import build_demonstrations
from .errors import BadInput
from .progress import Progress


@dataclass(frozen=True)
class Experiment:
    """The built pieces of one config; ``learner(method)`` makes a fresh learner."""

    config: ExperimentConfig
    source: Path
    robot: Optional[Any]
    demonstration: np.ndarray
    dmp: Any
    task: Any
    # Every demonstration when the config gives several (N, steps, dofs); `demonstration`
    # is then their mean.
    demonstrations: Optional[np.ndarray] = None
    # dmp.space task: the TaskSpaceMovement the learners learn (`dmp` is then its PoseDmp,
    # `task` its joint-space costs).
    movement: Optional[Any] = None

    @property
    def time(self) -> np.ndarray:
        return np.arange(self.demonstration.shape[0]) * self.config.dmp.dt

    def tool_path(self, positions: np.ndarray) -> dict[str, np.ndarray]:
        """Along joint positions (steps, dofs): the tool point "tool" (steps, 3) and, in task
        space, its orientation "tool_orientation" (steps, 4; x, y, z, w). Empty without robot."""
        if self.robot is None:
            return {}
        if self.movement is None:
            return {"tool": np.asarray(self.robot.fk_batch(positions))}
        from scipy.spatial.transform import Rotation

        frames = np.asarray(self.robot.fk_frame_batch(positions))
        return {"tool": frames[:, :3, 3], "tool_orientation": Rotation.from_matrix(frames[:, :3, :3]).as_quat()}

    def fitted_joints(self) -> np.ndarray:
        """The fitted DMP's movement in joints (steps, dofs): its rollout, or in task space
        the joints that follow the pose DMP's rollout by IK."""
        dt = self.config.dmp.dt
        if self.movement is None:
            return self.dmp.rollout(dt)["position"]
        poses = self.dmp.rollout(dt)
        return _core.joints_along_poses(self.robot, poses["position"], poses["quaternion"], dt,
                                        self.demonstration[0], _core.IkOptions(random_restarts=0))["position"]

    def learner(self, method: str) -> Any:
        settings = self.config.learner
        sigma = settings.sigma[0] if len(settings.sigma) == 1 else list(settings.sigma)
        # The KCCA settings mean something to a guided learner only (pi2-kcca*, or a base
        # method with learner.guidance), the coupling to pi2-coupled only.
        extra: dict[str, Any] = {} if method in GUIDED_METHODS else {"guidance": settings.guidance}
        if method in GUIDED_METHODS or settings.guidance != "none":
            extra["kcca"] = settings.kcca.model_dump()
        if method == "pi2-coupled":
            extra["coupling"] = settings.coupling.model_dump()
        learned = (self.dmp, self.task) if self.movement is None else (self.movement, None)
        return _core.Learner(
            *learned, method=method, rollouts=settings.rollouts,
            updates=settings.updates, dt=self.config.dmp.dt, sigma=sigma, noise=settings.noise,
            h=settings.h, covariance=settings.covariance, decay=settings.decay,
            reuse=settings.reuse, cma=settings.cma.model_dump(), **extra)


def build(config: ExperimentConfig, source: Union[Path, str] = "<config>") -> Experiment:
    """Builds every piece, so that all bad input shows here (ConfigError naming the key)
    and not halfway through a run."""
    source = Path(source)
    robot = _build_robot(config, source)
    demos = build_demonstrations(config, robot, source)
    _check_sizes(config, demos[0].shape[0], _POSE_DOFS if config.dmp.space == "task" else demos[0].shape[1],
                 demos[0].shape[1], robot, source)
    options = _core.DmpOptions(
        n_basis=config.dmp.n_basis, alpha_z=config.dmp.alpha_z, beta_z=config.dmp.beta_z,
        phase_end=config.dmp.phase_end, forcing_scaling=config.dmp.forcing_scaling,
        fit_method=config.dmp.fit_method)
    if config.dmp.space == "task":
        return _build_task_space(config, source, robot, demos[0], options)
    if len(demos) == 1:
        demonstration, several = demos[0], None
        dmp = _core_call(source, "dmp", lambda: _core.Dmp.fit(demonstration, config.dmp.dt, options=options))
    else:
        # Every demonstration has duration/dt + 1 steps, so time normalisation keeps them.
        several = np.stack(demos)
        demonstration = several.mean(axis=0)
        dmp = _core_call(source, "dmp", lambda: _core.Dmp.fit_demonstrations(demos, config.dmp.dt, options=options))
    task = _core_call(source, "task", lambda: _build_task(config, robot))
    return _checked(Experiment(config, source, robot, demonstration, dmp, task, several))


def _checked(experiment: Experiment) -> Experiment:
    """The experiment, once every method's learner accepts it."""
    for method in experiment.config.learner.methods:
        _core_call(experiment.source, "learner", lambda: experiment.learner(method))
    return experiment


# Rows of a pose DMP's weights: 3 position axes, 3 rotation axes.
_POSE_DOFS = 6


def _build_task_space(config: ExperimentConfig, source: Path, robot: Any, demonstration: np.ndarray,
                      options: Any) -> Experiment:
    """dmp.space task: the pose DMP is fitted to the demonstration's tool poses (FK of its
    joints); the learners learn it through IK per step from the demonstration's first
    joints, with the terminal cost against its last joints and the via-points that give an
    orientation as via poses (docs/design.md §2)."""
    from scipy.spatial.transform import Rotation

    dt = config.dmp.dt
    frames = np.asarray(robot.fk_frame_batch(demonstration))
    quaternions = Rotation.from_matrix(frames[:, :3, :3]).as_quat()  # x, y, z, w
    dmp = _core_call(source, "dmp", lambda: _core.PoseDmp.fit(frames[:, :3, 3], quaternions, dt, options=options))
    task = _core_call(source, "task", lambda: _build_task(config, robot))
    via_poses = [_core.ViaPose(time=v.time, position=v.target, orientation=v.orientation, weight=v.weight,
                               orientation_weight=v.orientation_weight)
                 for v in config.task.via_points if v.orientation is not None]
    movement = _core_call(source, "task", lambda: _core.TaskSpaceMovement(
        dmp, robot, task, via_poses, demonstration[0], demonstration[-1]))
    return _checked(Experiment(config, source, robot, demonstration, dmp, task, movement=movement))


def _build_robot(config: ExperimentConfig, source: Path) -> Optional[Any]:
    if config.robot is None:
        return None
    robot = config.robot
    return _core_call(source, "robot", lambda: _core.Robot.from_urdf(robot.urdf, base=robot.base, tip=robot.tip))


def _build_task(config: ExperimentConfig, robot: Optional[Any]) -> Any:
    task = config.task
    # Via poses (with an orientation) belong to the TaskSpaceMovement, not to the joint-space task.
    via_points = [_core.ViaPoint(time=v.time, target=v.target, space=v.space, weight=v.weight)
                  for v in task.via_points if v.orientation is None]
    return _core.Task(
        via_points=via_points, robot=robot, acceleration_weight=task.acceleration_weight,
        goal_weight=task.goal_weight, goal_velocity_weight=task.goal_velocity_weight,
        control_weight=task.control_weight, joint_limit_weight=task.joint_limit_weight)


def _core_call(source: Path, key: str, make: Any) -> Any:
    """Runs a core constructor; its InvalidArgument (UrdfError too) becomes a ConfigError
    on ``key``."""
    try:
        return make()
    except _core.InvalidArgument as exc:
        raise ConfigError(source, key, str(exc)) from None


def _check_sizes(config: ExperimentConfig, demonstration_steps: int, dofs: int, joints: int,
                 robot: Optional[Any], source: Path) -> None:
    """Sizes that depend on the number of DOFs learned (the joints, or a pose DMP's 6) and
    of the demonstration's joints."""
    if robot is not None and robot.n_joints != joints:
        raise ConfigError(source, "demonstration", f"has {joints} joints, the robot {robot.n_joints}")
    for i, via in enumerate(config.task.via_points):
        expected = 3 if via.space == "cartesian" else joints
        if len(via.target) != expected:
            raise ConfigError(source, f"task.via_points[{i}].target",
                              f"needs {expected} values for space {via.space}, has {len(via.target)}")
    if len(config.learner.sigma) not in (1, dofs):
        raise ConfigError(source, "learner.sigma", f"needs one value or one per DOF ({dofs})")
    for key in ("kcca", "coupling"):
        if getattr(config.learner, key).reference_joint >= dofs:
            raise ConfigError(source, f"learner.{key}.reference_joint", f"must be below the number of DOFs ({dofs})")
    learner, steps = config.learner, demonstration_steps
    doubles = run_doubles(learner.rollouts, steps, dofs, config.dmp.n_basis, learner.updates,
                          learner.noise == "per_step")
    if doubles > MAX_RUN_DOUBLES:
        raise ConfigError(source, "learner", f"one run would hold about {doubles * 8 / 1e9:.3g} GB "
                          f"(rollouts × steps × DOFs{' × n_basis' if learner.noise == 'per_step' else ''}"
                          f" and the weights of every update), more than the {MAX_RUN_DOUBLES * 8 / 1e9:g} "
                          "GB allowed; lower learner.rollouts, learner.updates or dmp.n_basis, or raise dmp.dt")


def run_seed(seed: int) -> int:
    """The learner's seed for experiment seed ``seed``. Every method gets the same stream
    (common random numbers): pi2-kcca is PI2-CMA plus guidance, so with one stream a
    pair of runs differs only by the guidance, and the methods compare seed by seed."""
    return int(np.random.SeedSequence([seed]).generate_state(1)[0])


def compute_run(experiment: Experiment, method: str, seed: int) -> run_store.RunFiles:
    """Runs one (method, seed) and returns its files without writing them."""
    history = experiment.learner(method).run(seed=run_seed(seed))
    return run_store.run_files(history, experiment.tool_path(history.final["position"]))


def run_experiment(config: Union[ExperimentConfig, Path, str], methods: Optional[Sequence[str]] = None,
                   seeds: Optional[int] = None, out: Union[Path, str, None] = None, workers: int = 1,
                   updates: Optional[int] = None, progress: bool = True, report: bool = True,
                   source: Union[Path, str, None] = None, first_seed: Optional[int] = None) -> Path:
    """Runs every method × seed (seeds first_seed … first_seed + seeds − 1; a seed's run
    does not depend on the others) not yet finished in ``out``, then writes
    the summary and plots. Arguments left None come from the config; ``source`` names
    the config file in error messages. Returns ``out``.

    Raises BadInput when ``out`` holds results of a different resolved config."""
    if not isinstance(config, ExperimentConfig):
        source = config
        config = load_config(config)
    source = Path(source or "<config>")
    out = Path(out or config.output or Path("results") / (config.name or source.stem)).resolve()
    config = config.with_overrides(methods=list(methods) if methods else None, seeds=seeds,
                                   updates=updates, output=str(out), first_seed=first_seed)
    experiment = build(config, source)
    if is_finished(out, config, report):
        return out  # nothing to do, so nothing is written (a read-only folder reruns fine)
    with run_store.writer_lock(out):
        pending = open_results(experiment, out)
        from .backends import run_local  # built on this module
        from .run_tasks import make_tasks

        bar = Progress(len(config.learner.methods) * config.seeds, enabled=progress)
        bar.skip(bar.total - len(pending))

        def write(_: str, finished: list) -> None:
            for run in finished:
                run_store.write_run(out, run.method, run.seed, run.files)
                bar.advance(run.method, run.seed, run.files.final_cost, run.seconds)

        # One run per task: the runs of one config are few enough that shipping each costs
        # nothing next to its time, and progress shows each run.
        run_local(make_tasks(str(out), config, source, pending, 1), workers, write)
        bar.close()
        if report:
            from .report import write_report  # matplotlib only when a report is wanted

            write_report(out)
    return out


def open_results(experiment: Experiment, out: Path) -> list[tuple[str, int]]:
    """Claims ``out`` for the experiment (a new folder, or one of the same config to
    resume) and returns the (method, seed) runs not finished there yet. Call it while
    holding ``run_store.writer_lock(out)``."""
    config = experiment.config
    _claim_output(out, config)
    if not (out / run_store.DEMONSTRATION_FILE).is_file():
        run_store.save_demonstration(out, experiment.time, experiment.demonstration,
                                     experiment.tool_path(experiment.demonstration), experiment.demonstrations,
                                     experiment.fitted_joints())
    return pending_runs(config, out)


def pending_runs(config: ExperimentConfig, out: Path) -> list[tuple[str, int]]:
    """The (method, seed) runs of ``config`` not finished in ``out``."""
    return [(m, s) for m in config.learner.methods for s in config.seed_range
            if not run_store.is_finished(out, m, s)]


def is_finished(out: Path, config: ExperimentConfig, report: bool = True) -> bool:
    """True when ``out`` holds this config's every run (and its report, if wanted) and
    running it would not widen the folder's config; reads only. Raises BadInput when
    ``out`` holds a different config."""
    saved = _compatible_saved_config(out, config)
    if saved is None or _config_to_write(config, saved) is not None:
        return False
    return not pending_runs(config, out) and (not report or (out / "summary.json").is_file())


def _compatible_saved_config(out: Path, config: ExperimentConfig) -> Optional[dict]:
    """The config saved in ``out`` (None when there is none). Raises BadInput when it
    differs from ``config`` in anything that shapes a run (docs/design.md §3), so that
    finished runs stay valid."""
    saved_path = out / run_store.CONFIG_FILE
    if not saved_path.is_file():
        return None
    saved = yaml.safe_load(saved_path.read_text())
    difference = first_difference(run_identity(saved), run_identity(config.model_dump(mode="json")))
    if difference is not None:
        key, there, here = difference
        raise BadInput(f"{out}: holds results of a different config ({key}: {there!r} there, "
                       f"{here!r} now); choose another --out or remove the folder")
    return saved


def _config_to_write(config: ExperimentConfig, saved: Optional[dict]) -> Optional[ExperimentConfig]:
    """The config ``out`` must hold after this run (None: the saved one already is it). A
    folder is extended: its config names every seed and method it holds, the old ones
    and those asked for now; the report settings are the latest."""
    if saved is None:
        return config
    widened = extended(config, saved)
    same = first_difference(_without_output(saved), _without_output(widened.model_dump(mode="json"))) is None
    return None if same else widened


def _claim_output(out: Path, config: ExperimentConfig) -> None:
    """With the writer lock held: writes the config ``out`` must hold (see
    _config_to_write), and removes what an interrupted writer left half-done."""
    to_write = _config_to_write(config, _compatible_saved_config(out, config))
    if to_write is not None:
        out.mkdir(parents=True, exist_ok=True)
        run_store.write_text_atomically(out / run_store.CONFIG_FILE, dump_config(to_write))
    run_store.remove_partial_runs(out)


def _without_output(data: dict) -> dict:
    return {key: value for key, value in data.items() if key != "output"}


def run_identity(resolved: dict) -> dict:
    """What decides each run's result: the resolved config without the folder, the seed
    count, the method list and the report settings. Runs depend on (this, method, seed)
    alone, so folders that agree on it can share runs."""
    identity = {key: value for key, value in resolved.items() if key not in ("output", "seeds", "report")}
    identity["learner"] = {key: value for key, value in resolved["learner"].items() if key != "methods"}
    return identity


def extended(config: ExperimentConfig, saved: dict) -> ExperimentConfig:
    """``config`` widened to every seed and method that ``saved`` (a folder's config) holds:
    the folder's methods first, in their order, then the new ones."""
    methods = list(dict.fromkeys(saved["learner"]["methods"] + config.learner.methods))
    return config.with_overrides(methods=methods, seeds=max(saved["seeds"], config.seeds))


def first_difference(a: Any, b: Any, loc: tuple = ()) -> Optional[tuple[str, Any, Any]]:
    """(key path, a's value, b's value) of the first place where two YAML trees differ."""
    if isinstance(a, dict) and isinstance(b, dict):
        for key in list(a) + [k for k in b if k not in a]:
            found = first_difference(a.get(key), b.get(key), loc + (key,))
            if found:
                return found
        return None
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b)):
            found = first_difference(x, y, loc + (i,))
            if found:
                return found
        return None
    return None if a == b else (format_location(loc) or "config", a, b)
