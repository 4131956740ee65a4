#!/usr/bin/env bash
# Runs every study in turn (each is restartable: points on disk are skipped).
# DASK_ARGS="--scheduler tcp://host:8786" to use a cluster, "--workers 2" by default.
set -uo pipefail
cd "$(dirname "$0")/../.."
PY=.venv/bin/python
A=${DASK_ARGS:---workers 2}
for s in s1_circle s2_convergence s3_workprecision s4_frequency s5_amplitude s6_duty s7_mixing s8_stability; do
    echo "== $s"; $PY scripts/results/$s.py $A || echo "!! $s failed"
done
$PY scripts/results/s4_table3.py $A --targets 5,10,15,20
$PY scripts/results/s9_pictures.py
$PY scripts/results/s10_pump_curve.py $A
$PY scripts/results/make_docs.py
