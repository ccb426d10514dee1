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


VENVS = {
    "peers": VenvSpec("requirements-peers.txt", no_deps=False),
    "kcca": VenvSpec("requirements-kcca.txt", no_deps=True),
}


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
    steps = [[sys.executable, "-m", "venv", "--clear", str(root / name)],
             [str(python), "-m", "pip", "install", "-q", *(["--no-deps"] if spec.no_deps else []),
              "-r", str(requirements)]]
    print(f"bench: setting up the '{name}' venv from {requirements.name} (log: {log})", flush=True)
    with log.open("w") as out:
        for step in steps:
            done = subprocess.run(step, stdout=out, stderr=subprocess.STDOUT)
            if done.returncode != 0:
                lines = [line for line in log.read_text().splitlines() if line.strip()]
                return None, f"venv '{name}' did not install ({lines[-1] if lines else 'no output'})"
    stamp.write_text(digest)
    return python, None
