#!/usr/bin/env bash
# Set up, then run the fast test suite (long validations are marked slow:
# run them with  .venv/bin/pytest -m slow).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
.venv/bin/pytest -q "$@"
