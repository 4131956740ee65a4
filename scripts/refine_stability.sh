#!/usr/bin/env bash
# The refinement law of Scene::refined (dt / factor^2.5 for finer grids), checked
# on `fast` refined 2, 3 and 4 for 0.3 s at f = 4 Hz (the pump's first compression
# peaks at 0.0625 s and ends at 0.125 s), and against the old linear law dt / factor
# (which blew up at x4). Writes docs/refine/results.md; each run's log beside it.
set -uo pipefail
cd "$(dirname "$0")/.."
out=docs/refine
mkdir -p "$out"
bin=target/release/tubepump
t_end=${T_END:-0.3}
row() { # name factor extra-args... (the --set pairs apply after the refinement)
    local name=$1 f=$2; shift 2
    local log="$out/$name.log"
    [ -s "$log" ] && grep -q "^rc " "$log" && return 0
    local scene="$out/fast_x$f.json"
    "$bin" scene fast --refine "$f" > "$scene"
    local start=$(date +%s.%N)
    "$bin" run --scene "$scene" --t-end "$t_end" --set threads=1 "$@" > "$log" 2>&1
    local rc=$?
    echo "rc $rc wall $(echo "$(date +%s.%N) - $start" | bc) s" >> "$log"
}
row law_x2 2
row law_x3 3
row law_x4 4
row linear_x4 4 --set dt=0.001
{
    echo "| run | grid | dt [s] | result | wall |"
    echo "|---|---|---:|---|---:|"
    for name in law_x2 law_x3 law_x4 linear_x4; do
        log="$out/$name.log"
        [ -f "$log" ] || continue
        grid=$(grep -m1 -o '[0-9]* x [0-9]* x [0-9]* nodes' "$log" | head -1)
        dt=$(grep -m1 -o 'dt = [0-9.e-]* s' "$log" | head -1)
        if grep -q "^rc 0" "$log"; then res="stable to t = $t_end s"; else res="$(grep -m1 -o 'unstable run: [^;]*' "$log" | cut -c1-120)"; fi
        echo "| $name | $grid | $dt | $res | $(grep -o 'wall [0-9.]* s' "$log" | tail -1 | cut -d' ' -f2) s |"
    done
} > "$out/results.md"
cat "$out/results.md"
