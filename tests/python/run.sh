#!/usr/bin/env bash
# ctest driver of the PyMeshLab tests: runs pymeshlab_test.py CASE ... with the project
# venv's Python. Skips (77, with the reason) only when that venv is absent; scripts/setup.sh
# creates it, so in CI these tests run.
#   run.sh <venv python> <case> [args...]
set -u
py=${1:?venv python}; shift
if [ ! -x "$py" ]; then
  echo "SKIP [pymeshlab] $1: no project venv Python at $py (scripts/setup.sh creates .venv with pymeshlab==2025.7.post1)"
  exit 77
fi
exec "$py" "$(dirname "${BASH_SOURCE[0]}")/pymeshlab_test.py" "$@"
