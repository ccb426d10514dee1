"""The peers' venvs of `make bench`, each from its requirements file in bench/, made from
PyPI on first use and again whenever that file changes. A venv that fails to install is
not an error of the bench: its cases are reported as missing, with pip's last line.

    peers: bench/requirements-peers.txt (pydmps, movement_primitives, Pinocchio, ikpy)
    kcca:  bench/requirements-kcca.txt, a complete pinned set installed with --no-deps
           (mvlearn 0.5's own pins cannot be installed on Python 3.11; peers_kcca.py says why)
"""
from __future__ import annotations

import hashlib
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

BENCH = Path(__file__).resolve().parent


@dataclass(frozen=True)
class VenvSpec:
    requirements: str
    no_deps: bool
    # Each line a peer of its own: when the whole file does not install, each line is
    # tried alone, so that one peer that fails leaves the others measured.
    independent: bool


VENVS = {
    "peers": VenvSpec("requirements-peers.txt", no_deps=False, independent=True),
    "kcca": VenvSpec("requirements-kcca.txt", no_deps=True, independent=False),
}


def _requirement_lines(requirements: Path) -> list[str]:
    return [line.split("#")[0].strip() for line in requirements.read_text().splitlines()
            if line.split("#")[0].strip()]


def venv_python(root: Path, name: str) -> Path:
    return root / name / "bin" / "python"


def ensure_venv(root: Path, name: str) -> tuple[Path | None, str | None]:
    """The venv's python, or None and why it is not there. The stamp file holds a hash of
    the requirements and of this interpreter's version: when both match, nothing runs."""
    if name not in VENVS:
        return None, f"no venv named '{name}' in bench/venvs.py"
    spec = VENVS[name]
    requirements = BENCH / spec.requirements
    if not requirements.exists():
        return None, f"venv '{name}': no {requirements}"
    python = venv_python(root, name)
    stamp = root / f"{name}.stamp"
    digest = hashlib.sha256(requirements.read_bytes() + sys.version.encode()).hexdigest()
    if python.exists() and stamp.exists() and stamp.read_text() == digest:
        return python, None
    stamp.unlink(missing_ok=True)
    root.mkdir(parents=True, exist_ok=True)
    log = root / f"{name}.log"
    pip = [str(python), "-m", "pip", "install", "-q", *(["--no-deps"] if spec.no_deps else [])]
    print(f"bench: setting up the '{name}' venv from {requirements.name} (log: {log})", flush=True)
    with log.open("w") as out:
        def run(command: list[str]) -> bool:
            return subprocess.run(command, stdout=out, stderr=subprocess.STDOUT).returncode == 0

        def failure() -> tuple[None, str]:
            out.flush()
            lines = [line for line in log.read_text().splitlines() if line.strip()]
            return None, f"venv '{name}' did not install ({lines[-1] if lines else 'no output'})"

        if not run([sys.executable, "-m", "venv", "--clear", str(root / name)]):
            return failure()
        if run([*pip, "-r", str(requirements)]):
            stamp.write_text(digest)
            return python, None
        if not spec.independent:
            return failure()
        # No stamp: the next run tries again. A peer that did not install is reported
        # missing by its case (its import fails).
        installed = [line for line in _requirement_lines(requirements) if run([*pip, line])]
        return (python, None) if installed else failure()
