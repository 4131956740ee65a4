#!/usr/bin/env bash
# The loop's points at a stated time (scripts/results/warm_points.py): the pump
# curves at 4, 2.45 and 1.2 Hz (six heads each), the 0-D pump map's frequency and
# amplitude x duty points at heads 0 and 20 (docs/pumpmap.md) and points on no
# grid line of the map for its error. Rerunning it resumes where it stopped.
#   nice -n 19 bash scripts/results/warm_sweep.sh [curves|stiff|map|map_freq|map_ad|offgrid|all] [BIN]
set -euo pipefail
cd "$(dirname "$0")/../.."
PART=${1:-all}
BIN=${2:-build/long/tubepump}
W="python3 scripts/results/warm_points.py --bin $BIN"
curves() {
$W --set-name curve_f4 --points f=4,dp=-20 f=4,dp=0 f=4,dp=10 f=4,dp=20 f=4,dp=40 f=4,dp=60
$W --set-name curve_f2.45 --points f=2.45,dp=-20 f=2.45,dp=0 f=2.45,dp=10 f=2.45,dp=20 f=2.45,dp=40 f=2.45,dp=60
$W --set-name curve_f1.2 --points f=1.2,dp=-40 f=1.2,dp=-20 f=1.2,dp=0 f=1.2,dp=10 f=1.2,dp=20 f=1.2,dp=40
}
# the rigid-wall check at 1.2 Hz (docs/results.md 10c): the curve's heads again
# with the baffle's stiffness halved, and dp = 0 doubled with dt halved (the
# tethers' stable dt falls like kappa_bf^-1/2), for Q = Q_inf - c / kappa_bf
stiff() {
$W --set-name curve_f1.2_kbf2e5 --scene-set kappa_bf=200000 --points f=1.2,dp=-40 f=1.2,dp=-20 f=1.2,dp=0 f=1.2,dp=10 f=1.2,dp=20 f=1.2,dp=40
$W --set-name curve_f1.2_kbf8e5 --scene-set kappa_bf=800000 --scene-set dt=0.0005 --points f=1.2,dp=0 f=1.2,dp=20
}
map_freq() {
pts=()
for f in 1.6 2 3.25 5 6.4 7.1 8; do for dp in 0 20; do pts+=("f=$f,dp=$dp"); done; done
$W --set-name map_freq --points "${pts[@]}"
# below 1 Hz a 3-s window holds too few cycles: 4 cycles' window
$W --set-name map_lowf --run 8 --window 4 --points f=0.5,dp=0 f=0.5,dp=20 f=0.8,dp=0 f=0.8,dp=20
}
map_ad() {
pts=()
for a in 0.32 0.48 0.64; do for d in 0.2 0.5 0.8; do
    [[ $a == 0.64 && $d == 0.5 ]] && continue  # the centre is curve_f4's
    for dp in 0 20; do pts+=("f=4,a=$a,d=$d,dp=$dp"); done
done; done
$W --set-name map_ad --points "${pts[@]}"
}
offgrid() {
$W --set-name offgrid --points f=3.6,dp=10 f=5.7,dp=10 f=1.4,dp=10 f=4,a=0.56,d=0.4,dp=10 f=4,a=0.4,d=0.65,dp=10
}
case $PART in
    curves) curves ;;
    map) map_freq; map_ad; offgrid ;;
    stiff|map_freq|map_ad|offgrid) $PART ;;
    all) curves; stiff; map_freq; map_ad; offgrid ;;
    *) echo "part: curves, stiff, map, map_freq, map_ad, offgrid or all (got $PART)" >&2; exit 2 ;;
esac
