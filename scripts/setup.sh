#!/usr/bin/env bash
# Set-up on a fresh Debian-like machine: gfortran (apt, when missing), then a
# virtual environment .venv with this package built and installed (pip install .).
# Idempotent: re-running rebuilds the package only.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v gfortran >/dev/null 2>&1; then
  echo "setup: installing gfortran (apt-get)"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq gfortran >/dev/null
fi
PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv"
  "$PY" -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip
echo "setup: building and installing sph2d (meson-python, about a minute)"
.venv/bin/python -m pip install -q ".[test]"
