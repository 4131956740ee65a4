#!/usr/bin/env bash
# Creates (or reuses) .venv with what the FMU's demo and tests need, from PyPI.
# Idempotent: a venv that already has every package is left as it is.
set -euo pipefail
cd "$(dirname "$0")/.."

VENV=.venv
# libcosimpy: the Open Simulation Platform's libcosim, the second co-simulation master (docs/coupling.md)
PACKAGES=(fmpy pytest numpy matplotlib fmu-manipulation-toolbox libcosimpy)
# import names, in the order of PACKAGES
MODULES=(fmpy pytest numpy matplotlib fmu_manipulation_toolbox libcosimpy)

if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
fi
if ! "$VENV/bin/python" - "${MODULES[@]}" <<'PY' 2>/dev/null; then
import importlib.util, sys
missing = [m for m in sys.argv[1:] if importlib.util.find_spec(m) is None]
sys.exit(1 if missing else 0)
PY
    "$VENV/bin/python" -m pip install --quiet --upgrade pip
    "$VENV/bin/python" -m pip install --quiet "${PACKAGES[@]}"
fi
"$VENV/bin/python" -c "import fmpy; print('fmpy', fmpy.__version__)"
