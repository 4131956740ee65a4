#!/usr/bin/env bash
# docs/method.md 3 leaves open how much of the box-mean drift of u_z is the
# upwind term (numerical) and how much the net tether force (physical). This runs
# `fast` at 4 Hz for 20 s with both advection options and splits the fluid's
# momentum change into the two sources (docs/drift.md shows the result).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet --bin tubepump
out=docs/drift
mkdir -p "$out"
for adv in upwind upwind_momentum_conserving; do
    [ -s "$out/fast_$adv.csv" ] || target/release/tubepump run --scene fast --set advection=$adv \
        --t-end 20 --every 25 --csv "$out/fast_$adv.csv" --quiet
done
bash scripts/setup_venv.sh > /dev/null
.venv/bin/python scripts/plot_drift.py "$out"
