"""Build PySPH (the peer of bench.py) into its own virtual environment.

    python bench/pysph_env.py [DIR]        # default bench/.pysph-venv; prints DIR/bin/python

PySPH 1.0b2 (PyPI) does not build against numpy 2 (its generated C++ reads
``PyArrayObject.data``), nor with Cython 3.  What builds: a venv with
numpy < 2, Cython < 3 and mako; cyarray and compyle built without build
isolation (so they see that numpy and Cython); then the PySPH sdist with the
``define_macros=NPY_NO_DEPRECATED_API=NPY_1_7_API_VERSION`` distutils
directives removed from its .pyx/.pxd files and its shipped .cpp files
deleted, so Cython regenerates them against the old API.  Takes a few minutes
(it compiles from source); each step's output goes to DIR/build.log.  A DIR
that already imports pysph is reused.
"""
from __future__ import annotations

import subprocess
import sys
import tarfile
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
    if py.exists() and subprocess.run([py, "-c", "import pysph.sph.equation"], capture_output=True).returncode == 0:
        return py
    root.mkdir(parents=True, exist_ok=True)
    log = root / "build.log"
    print(f"building PySPH into {root} (a few minutes; log {log})", file=sys.stderr)
    venv.create(root, with_pip=True)
    pip = [py, "-m", "pip", "--disable-pip-version-check", "-q"]
    _run(pip + ["install", "numpy<2", "cython<3", "mako", "setuptools<70", "wheel", "pytools", "beaker"], log)
    _run(pip + ["install", "--no-build-isolation", "cyarray", "compyle"], log)
    src = root / "src"
    src.mkdir(exist_ok=True)
    _run(pip + ["download", "--no-deps", "--no-binary", ":all:", "--no-build-isolation", "-d", src, PYSPH], log)
    sdist = sorted(src.glob("pysph-*.tar.gz"))[-1]
    with tarfile.open(sdist) as t:
        t.extractall(src)
    tree = src / sdist.name[: -len(".tar.gz")]
    for f in list(tree.rglob("*.pyx")) + list(tree.rglob("*.pxd")):
        text = f.read_text()
        kept = [ln for ln in text.splitlines(keepends=True) if "NPY_NO_DEPRECATED_API" not in ln]
        if len(kept) != len(text.splitlines(keepends=True)):
            f.write_text("".join(kept))
    for f in tree.rglob("*.pyx"):
        for gen in (f.with_suffix(".cpp"), f.with_suffix(".c")):
            if gen.exists():
                gen.unlink()
    _run(pip + ["install", "--no-build-isolation", tree], log)
    _run([py, "-c", "import pysph.sph.equation"], log)
    return py


if __name__ == "__main__":
    print(pysph_python(sys.argv[1] if len(sys.argv) > 1 else None))
