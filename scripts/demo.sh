#!/usr/bin/env bash
# Builds TubePump.fmu and runs the fmpy demo on the `fast` scene: prints the net
# flow and writes build/demo.png. Works on a fresh machine (installs what is missing).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build_fmu.sh
bash scripts/setup_venv.sh
.venv/bin/python scripts/demo.py "$@"
