#!/usr/bin/env bash
# The paper's Fig. 2 check (docs/method.md 8): the circle scene, both schemes,
# dt = 1e-4, 2 s; writes docs/validation/circle_<scheme>.csv and the plot
# docs/validation/circle_area.png (docs/validation.md shows them).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet --bin tubepump
out=docs/validation
mkdir -p "$out"
for scheme in typical volume_conserved; do
    target/release/tubepump run --scene circle --set scheme=$scheme --t-end 2 \
        --every 100 --csv "$out/circle_$scheme.csv" --quiet
done
bash scripts/setup_venv.sh > /dev/null
.venv/bin/python scripts/plot_circle.py "$out"
