#!/usr/bin/env bash
# Table 3 to the paper's 50 s on `paper`: the six frequencies, both advection
# options, each a resumable chunked CLI run (scripts/results/long_run.py) with a
# copy of the binary (build/long/tubepump). Rerunning it resumes where it stopped.
#   bash scripts/results/table3_50s.sh [BIN]
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${1:-build/long/tubepump}
for adv in upwind upwind_momentum_conserving; do
    for f in 1.2 2.45 3.25 4 6.4 7.1; do
        python3 scripts/results/long_run.py --name "table3_f${f}_${adv}" --scene paper \
            --set "f=$f" --set "advection=$adv" --chunk 5 --t-end 50 --every 100 --bin "$BIN"
    done
done
