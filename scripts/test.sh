#!/usr/bin/env bash
# Every test, on a fresh machine: system packages if missing, the Rust tests
# (unit tests, and tests/fmu_import.rs through the fmi crate's importer), the FMU,
# a venv with fmpy and fmu-manipulation-toolbox, and the fmpy tests in tests/fmu/.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/system_deps.sh
bash scripts/build_fmu.sh
# the workspace: tubepump, the generic layer (crates/fmi2-layer) and Windkessel (crates/windkessel)
cargo test --release --workspace
# VTK output is the default-off feature `vtk`: its tests run with it
cargo test --release --features vtk --lib vtk
# TODO(lead): enable both after the merge and the final `cargo fmt` of the crate
# cargo fmt --check
# cargo clippy --all-targets -- -D warnings
bash scripts/setup_venv.sh
.venv/bin/python -m pytest -q tests/fmu "$@"
