"""Install PySPH (the peer of bench.py) into its own virtual environment, as its users do.

    python bench/pysph_env.py [DIR]        # default bench/.pysph-venv; prints DIR/bin/python

``pip install pysph==1.0b2`` into a fresh venv, with whatever numpy and Cython pip
picks today (on 2026-12-16: numpy 2.x, Cython 3.x): it builds from the sdist and
runs unpatched (issue 15 found this; an earlier version of this script pinned
numpy < 2 and Cython < 3 and patched the sdist, a PySPH no user gets).  Takes a
few minutes (it compiles); pip's output goes to DIR/build.log.  A DIR that already
imports pysph is reused.
"""
from __future__ import annotations

import subprocess
import sys
import venv
from pathlib import Path

HERE = Path(__file__).resolve().parent
PYSPH = "pysph==1.0b2"


def _run(cmd, log):
    print("  $ " + " ".join(str(c) for c in cmd), file=sys.stderr)
    with open(log, "a") as f:
        f.write("$ " + " ".join(str(c) for c in cmd) + "\n")
        f.flush()
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        raise RuntimeError(f"failed (exit {r.returncode}): {' '.join(str(c) for c in cmd)}; see {log}")


def pysph_python(root=None) -> Path:
    """The Python of a venv in root with PySPH built in it (built first if needed)."""
    root = Path(root or HERE / ".pysph-venv").resolve()
    py = root / "bin" / "python"
    marker = root / "installed-as-users-do"   # not a venv of the earlier, patched build
    if marker.exists() and py.exists() and \
            subprocess.run([py, "-c", "import pysph.sph.equation"], capture_output=True).returncode == 0:
        return py
    if root.exists() and not marker.exists():
        raise RuntimeError(f"{root} holds a PySPH not installed by this script (an earlier, patched build?): "
                           "remove it, or pass --pysph PYTHON")
    root.mkdir(parents=True, exist_ok=True)
    log = root / "build.log"
    print(f"building PySPH into {root} (a few minutes; log {log})", file=sys.stderr)
    venv.create(root, with_pip=True)
    pip = [py, "-m", "pip", "--disable-pip-version-check", "-q"]
    _run(pip + ["install", "--upgrade", "pip"], log)
    _run(pip + ["install", PYSPH], log)
    _run([py, "-c", "import pysph.sph.equation"], log)
    marker.write_text(PYSPH + "\n")
    return py


if __name__ == "__main__":
    print(pysph_python(sys.argv[1] if len(sys.argv) > 1 else None))
