#!/bin/sh
# Regenerates the studies of the bounded law (docs/simulation.md, "Beyond the paper"): the targets of shape,
# basin, delay uncertainty, robot and noise, each a sweep with its plots (about 8 minutes on 2
# cores). Usage: docs/studies/bounded.sh [path/to/esc]   (default: target/release/esc)
set -eu
ESC=${1:-target/release/esc}
OUT=docs/studies/bounded
mkdir -p $OUT
GAUSSIAN="--set objective.kind=light --set objective.ambient=1 --set objective.peak=1 \
  --set objective.profile=gaussian --set objective.xd=1 --set objective.yd=-2"
# 0.42 m from the target at 45°, inside the Gaussian's inflection radius σ = 0.5 m.
INSIDE="--set robot.x0=1.2969848480983499 --set robot.y0=-1.70301515190165"

# The one design: what `esc tune` proposes for Table 1's robot with no delay (any field).
$ESC tune --preset table1 --law bounded --no-verify --out $OUT/shape.toml

# 1 and 5. Shape: four fields and starts, noise-free and at the paper's three noise levels
#    (variance 1e-2, 1.5e-2, 2e-2 on J, held 0.01 s), 100 seeds each.
shape() {
    name=$1; shift
    $ESC sweep --scenario $OUT/shape.toml --set sim.t_end=20 "$@" \
        --grid measurement.noise_variance=0,0.01,0.015,0.02 --seeds 100 --out $OUT/shape-$name
}
shape quartic
shape quadratic --set objective.kind=quadratic
# shellcheck disable=SC2086
shape gaussian-inside $GAUSSIAN $INSIDE
# shellcheck disable=SC2086
shape gaussian-far $GAUSSIAN

# 2. Basin: rings at 1.6, 2.4 and 3.2 m, 16 directions, initial headings 0, 90, 180, 270°.
$ESC sweep --scenario $OUT/shape.toml --set sim.t_end=30 \
    --grid robot.theta0=0,1.5707963267948966,3.141592653589793,4.71238898038469 \
    --ic-ring radius=1.6,n=16 --ic-ring radius=2.4,n=16 --ic-ring radius=3.2,n=16 --out $OUT/basin

# 3. Delay uncertainty: the design for τ with u = 0.2, at 100 true delays drawn from [0.8τ, 1.2τ].
for tau in 0.0005 0.0213 0.0777 0.2; do
    $ESC tune --preset table1 --delay $tau --delay-uncertainty 0.2 --no-verify --out $OUT/delay-$tau.toml
    low=$(python3 -c "print(0.8 * $tau)"); high=$(python3 -c "print(1.2 * $tau)")
    $ESC sweep --scenario $OUT/delay-$tau.toml --uniform measurement.delay=$low:$high --draws 100 \
        --out $OUT/delay-$tau
done

# 4 and 5. Robot: the two Burger presets, noise-free and at the three noise levels, 100 seeds.
for light in flat gaussian; do
    $ESC sweep --preset burger-light-$light --grid measurement.noise_variance=0,0.01,0.015,0.02 \
        --seeds 100 --out $OUT/burger-$light
done
