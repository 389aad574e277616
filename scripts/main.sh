#!/usr/bin/env bash
# The main job: set up, then the paper's lock exchange (s = 0.91, full depth)
# at 200x20 until a front reaches an end wall; prints the front speed and
# Froude number beside the reference and writes out_demo/snapshot.png and fronts.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
.venv/bin/python -m pysph_wrap demo --out out_demo "$@"
