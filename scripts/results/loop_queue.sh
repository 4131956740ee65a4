#!/usr/bin/env bash
# The loop's long computations, in two queues for the two cores, in the order
# the results need them. Each step resumes where it stopped, so rerunning the
# queues loses nothing, and no record is in both (two runs of one record
# would append the same chunks twice: long_run.py refuses the second).
#   nohup bash scripts/results/loop_queue.sh a &    # Table 3 to 50 s (6.4 Hz first), the map's amplitude x duty points, the 1.2 Hz stiffness twins, the rest of Table 3
#   nohup bash scripts/results/loop_queue.sh b &    # the resolution study to 1.25, the map's frequency points and off-grid checks, the open tube to ten cycles, resolution 1.5
# (Never edit a queue's scripts while it runs: bash reads a script as it goes.)
set -euo pipefail
cd "$(dirname "$0")/../.."
case ${1:-} in
    a)
        python3 scripts/results/long_run.py --name table3_f6.4_upwind --scene paper --set f=6.4 --set advection=upwind \
            --chunk 5 --t-end 50 --every 100 --bin build/long/tubepump
        bash scripts/results/warm_sweep.sh map_ad
        bash scripts/results/warm_sweep.sh stiff
        bash scripts/results/table3_50s.sh ;;
    b)
        python3 scripts/results/resolution.py --run --only 0.75,1,1.25
        bash scripts/results/warm_sweep.sh map_freq
        bash scripts/results/warm_sweep.sh offgrid
        bash scripts/results/grid10.sh
        python3 scripts/results/resolution.py --run ;;
    *) echo "queue: a or b (got '${1:-}')" >&2; exit 2 ;;
esac
