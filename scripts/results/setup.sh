#!/usr/bin/env bash
# Sets up everything the result studies need: the FMU (build/TubePump.fmu),
# the CLI (target/release/tubepump, for fields and snapshots), and .venv with
# fmpy/numpy/matplotlib (scripts/setup_venv.sh) plus dask[distributed], pandas, tqdm.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash scripts/setup_venv.sh
.venv/bin/python -m pip install --quiet -r scripts/results/requirements.txt
[ -f build/TubePump.fmu ] || bash scripts/build_fmu.sh
[ -x target/release/tubepump ] || cargo build --release --bins
[ -x target/release/examples/vtk_export ] || cargo build --release --features vtk --example vtk_export
