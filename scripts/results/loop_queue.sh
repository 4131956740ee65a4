#!/usr/bin/env bash
# The loop's long computations in the order the results need them: the pump
# curves at the stated time, the resolution study, then the 0-D map's frequency
# points, its off-grid checks and the open tube's grid study to ten cycles
# (grid10.sh). The map's amplitude x duty points follow
# Table 3 on the other core (scripts/results/table3_50s.sh), so the two queues
# never run the same record. Each step resumes where it stopped, so rerunning
# the queues loses nothing:
#   nohup bash scripts/results/loop_queue.sh &
#   nohup sh -c 'bash scripts/results/table3_50s.sh && bash scripts/results/warm_sweep.sh stiff && bash scripts/results/warm_sweep.sh map_ad' &
set -euo pipefail
cd "$(dirname "$0")/../.."
bash scripts/results/warm_sweep.sh curves
python3 scripts/results/resolution.py --run
bash scripts/results/warm_sweep.sh map_freq
bash scripts/results/warm_sweep.sh offgrid
bash scripts/results/grid10.sh
