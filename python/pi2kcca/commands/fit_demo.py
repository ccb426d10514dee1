"""``pi2kcca-cli fit-demo``: fit a DMP to the built-in demonstration (a minimum-jerk SCARA
movement from the paper's start to its goal) and write a CSV and a plot of both."""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from ..dmp import Dmp, minimum_jerk

# Paper §4.1: SCARA joints at the start (0.20, 0, 0) m and the goal (0.045, 0.160, 0) m.
SCARA_START = np.array([0.0, 0.0, 0.0, 0.0])
SCARA_GOAL = np.array([0.7068, 1.1796, 0.0, 0.0])
DURATION = 0.5
DT = 0.001
# Its own folder: `make demo` writes a learning experiment into results/demo.
DEFAULT_OUT = Path("results/fit-demo")
SCARA_UNITS = ["rad", "rad", "rad", "m"]  # q4 is the prismatic joint (docs/design.md §5)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("fit-demo", help="fit a DMP to the built-in SCARA demonstration (no learning);"
                                    f" write a CSV and a plot into {DEFAULT_OUT}/ (not `make demo`)",
                       description="Fit a DMP to the built-in demonstration (a minimum-jerk SCARA movement from "
                       "the paper's start to its goal; no learning) and write dmp_fit.csv and dmp_fit.png "
                       f"into --out (default {DEFAULT_OUT}; `make demo` writes a learning experiment into "
                       "results/demo instead).")
    p.add_argument("--out", type=Path, default=DEFAULT_OUT,
                   help=f"output folder for dmp_fit.csv and dmp_fit.png (default: {DEFAULT_OUT})")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    demo = minimum_jerk(SCARA_START, SCARA_GOAL, DURATION, DT)
    dmp = Dmp.fit(demo, DT)
    rollout = dmp.rollout(DT)
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    write_csv(out / "dmp_fit.csv", rollout["time"], demo, rollout["position"])
    plot(out / "dmp_fit.png", rollout["time"], demo, rollout["position"])
    rmse = np.sqrt(np.mean((rollout["position"] - demo) ** 2, axis=0))
    print(f"fitted {dmp.n_dofs}-DOF DMP with {dmp.n_basis} basis functions per DOF")
    print("RMSE per joint: " + ", ".join(f"q{j + 1} {e:.2e} {SCARA_UNITS[j]}" for j, e in enumerate(rmse)))
    print(f"wrote {out / 'dmp_fit.csv'} and {out / 'dmp_fit.png'}")
    return 0


def write_csv(path: Path, time: np.ndarray, demo: np.ndarray, fitted: np.ndarray) -> None:
    dofs = demo.shape[1]
    header = ["t"] + [f"demo_q{j + 1}" for j in range(dofs)] + [f"dmp_q{j + 1}" for j in range(dofs)]
    np.savetxt(path, np.column_stack([time, demo, fitted]), delimiter=",",
               header=",".join(header), comments="", fmt="%.9g")


def plot(path: Path, time: np.ndarray, demo: np.ndarray, fitted: np.ndarray) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    dofs = demo.shape[1]
    fig, axes = plt.subplots(dofs, 1, figsize=(6, 1.8 * dofs), sharex=True)
    for j, ax in enumerate(np.atleast_1d(axes)):
        ax.plot(time, demo[:, j], "k--", label="demonstration")
        ax.plot(time, fitted[:, j], "g-", label="DMP")
        ax.set_ylabel(f"q{j + 1} [{SCARA_UNITS[j]}]")
    np.atleast_1d(axes)[0].legend(loc="best")
    np.atleast_1d(axes)[-1].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
