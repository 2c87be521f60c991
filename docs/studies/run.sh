#!/bin/sh
# Regenerates the four design studies of docs/design.md ("Studies") (about 3 minutes on 2 cores).
# Usage: docs/studies/run.sh [path/to/esc]   (default: target/release/esc; build it with
# `cargo build --release -p esc-cli`)
set -eu
ESC=${1:-target/release/esc}
OUT=docs/studies

# 1. Delay: table1 over τ ∈ [0, 0.25] s. The paper's grid (multiples of 5 ms = 5ε), then 100
#    random delays with the plain design and with the tuned one (ε = 2τ/k, τc = τ).
$ESC sweep --preset table1 --set sim.t_end=40 --range measurement.delay=0:0.25:51 --out $OUT/delay-grid
$ESC sweep --preset table1 --set sim.t_end=40 --uniform measurement.delay=0:0.25 --draws 100 --out $OUT/delay-plain
$ESC sweep --preset table1 --set sim.t_end=40 --uniform measurement.delay=0:0.25 --draws 100 --delay-aware --out $OUT/delay-tuned
$ESC tune --preset table1 --law third --delay 0.0005 --out $OUT/delay-tuned/tuned-0.0005.toml

# 2. Basin: rings of 16 starting points at 0.85, 1.2 and 1.6 m around the target.
$ESC sweep --preset table1 --set sim.t_end=60 --ic-ring radius=0.85,n=16 --ic-ring radius=1.2,n=16 \
    --ic-ring radius=1.6,n=16 --out $OUT/basin

# 3. Noise: 100 seeds at each of the paper's three noise levels.
for level in low medium high; do
    $ESC sweep --preset noise-$level --set sim.t_end=40 --seeds 100 --out $OUT/noise-$level
done

# 4. Averaged versus full model: measured exponential rate against the averaged model's
#    (Floquet) and Theorem 1's proof, over Ω.
$ESC check --preset table1 --json > $OUT/rate-check-table1.json
$ESC sweep --preset table1 --set sim.t_end=40 --range law.omega=0.6:4.0:18 --out $OUT/rate

# Throughput: the same sweep on 1 thread and on all cores.
$ESC sweep --preset noise-low --set sim.t_end=20 --seeds 16 --compare-threads --out /tmp/esc-throughput
