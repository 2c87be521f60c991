#!/usr/bin/env python3
"""Issue 22's targets, measured by the shipped `esc`: prints the README's table of coming to
rest, noise, moving sources and the estimate (Markdown). Usage:

    cargo build --release -p esc-cli && python3 examples/rest/targets.py [--seeds 100]

Only the standard library: every number comes from `esc simulate` or `esc sweep`."""

import argparse
import csv
import json
import math
import subprocess
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
ESC = ROOT / "target" / "release" / "esc"
LAMP = (0.8035, -2.202)


def simulate(out, preset, *sets):
    """`esc simulate` of a preset, or of a scenario file when `preset` is a Path."""
    source = ["--scenario", str(preset)] if isinstance(preset, Path) else ["--preset", preset]
    args = [str(ESC), "simulate", *source, "--out", str(out)]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True, capture_output=True)
    rows = list(csv.DictReader(open(out / "trajectory.csv")))
    return json.loads((out / "summary.json").read_text()), rows


def sweep(out, preset, seeds, *sets):
    args = [str(ESC), "sweep", "--preset", preset, "--seeds", str(seeds), "--out", str(out)]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True, capture_output=True)
    return list(csv.DictReader(open(out / "sweep.csv")))


def time_within(rows, source, distance):
    """The first row time after which the robot itself stays within `distance` of `source`."""
    inside = None
    for r in rows:
        t, x, y = float(r["time"]), float(r["x"]), float(r["y"])
        if math.dist((x, y), source(t)) < distance:
            inside = t if inside is None else inside
        else:
            inside = None
    return inside


def fmt(x, digits=3):
    return "—" if x is None else f"{x:.{digits}g}"


def rest_rows(tmp):
    lines = []
    # Table 1's robot: the bounded design `esc tune` proposes with rest settings (readings
    # without noise: τ = T_d = the time to cross the 0.05 m tolerance).
    table1 = tmp / "table1-rest.toml"
    subprocess.run([str(ESC), "tune", "--preset", "table1", "--rest", "auto", "--out", str(table1)],
                   check=True, capture_output=True)
    runs = [(p, p, LAMP_OF[p], ()) for p in ["burger-light-gaussian", "burger-light-flat", "burger-lamp"]]
    runs.append(("table1", table1, (1.0, -2.0), ("sim.t_end=100",)))
    for preset, source, at, sets in runs:
        # The paper's third-order law: Table 1's own design, or the preset's robot with it.
        paper, _ = (
            simulate(tmp / f"{preset}-paper", "table1", *sets)
            if preset == "table1"
            else simulate(tmp / f"{preset}-paper", preset, "law.order=third", "law.rest=off")
        )
        off, off_rows = simulate(tmp / f"{preset}-off", source, "law.rest=off", *sets)
        on, _ = simulate(tmp / f"{preset}-on", source, "law.rest=auto", *sets)
        t05 = time_within(off_rows, lambda t: at, 0.05)
        name = "`table1`, `esc tune --rest auto`" if preset == "table1" else f"`{preset}`"
        lines.append(
            f"| {name} | {fmt(paper['final_distance'])} m, {fmt(paper['rest_speed'])} m/s, {fmt(paper['path_at_rest'])} m/min "
            f"| {fmt(off['rest_speed'])} m/s, {fmt(off['path_at_rest'])} m/min "
            f"| {fmt(on['rest_distance'])} m | {fmt(on['rest_speed'])} m/s, {fmt(on['path_at_rest'])} m/min "
            f"| {fmt(on['time_to_rest'])} s (2 × {fmt(t05)} s = {fmt(None if t05 is None else 2 * t05)} s) |"
        )
    return lines


def paper_rest_line(tmp):
    """The paper's third-order law with rest mode: Table 1's own design, sampled at 100 kHz."""
    r, _ = simulate(tmp / "table1-paper-rest", "table1", "control.mode=sampled",
                    "control.rate_hz=100000", "law.rest=auto", "sim.t_end=100")
    e = r["source_estimate"]
    off = None if e is None else math.dist((e["x"], e["y"]), (1.0, -2.0))
    return (f"The paper's third-order law with `law.rest = auto` (Table 1's design sampled at 100 kHz): "
            f"at rest {fmt(r['time_to_rest'])} s, {fmt(r['rest_distance'])} m from the source, "
            f"{fmt(r['rest_speed'])} m/s; its estimate {fmt(off)} m from the source, radius {fmt(e and e['radius'])} m.")


LAMP_OF = {"burger-light-gaussian": (0.8035, -2.202), "burger-light-flat": (0.8035, -2.202), "burger-lamp": LAMP}


def noise_rows(tmp, seeds):
    lines = []
    for preset, within, by in [("burger-lamp", 0.05, 120.0), ("burger-lamp-noisy", 0.08, 300.0)]:
        runs = sweep(tmp / f"{preset}-sweep", preset, seeds)
        rested = [r for r in runs if r["time_to_rest"]]
        good = [r for r in rested if float(r["time_to_rest"]) <= by and float(r["rest_distance"]) <= within]
        worst_t = max(float(r["time_to_rest"]) for r in rested)
        worst_d = max(float(r["rest_distance"]) for r in rested)
        est = [r for r in runs if r["source_radius"]]
        inside = [r for r in est if math.dist((float(r["source_x"]), float(r["source_y"])), LAMP) <= float(r["source_radius"])]
        radii = sorted(float(r["source_radius"]) for r in est)
        wide = sum(r > 0.05 for r in radii)
        lines.append(
            f"| `{preset}` | {len(good)}/{len(runs)} at rest within {within} m by {by:.0f} s "
            f"(worst {worst_t:.0f} s, {worst_d:.3f} m) | {len(inside)}/{len(runs)} inside "
            f"| median {radii[len(radii) // 2]:.3f} m, largest {radii[-1]:.3f} m, {wide} above 0.05 m |"
        )
    return lines


def light_rows(tmp, seeds):
    """The light presets read with σ = 1 count on every sample: where they rest, and whether the
    light is inside the estimate's radius."""
    lines = []
    noisy = ["law.rest=auto", "measurement.noise_variance=1", "measurement.noise_sample_time=0"]
    for preset in ["burger-light-gaussian", "burger-light-flat"]:
        runs = sweep(tmp / f"{preset}-light", preset, seeds, *noisy)
        light = LAMP_OF[preset]
        rests = sorted(float(r["rest_distance"]) for r in runs if r["rest_distance"])
        est = [r for r in runs if r["source_radius"]]
        errors = [math.dist((float(r["source_x"]), float(r["source_y"])), light) for r in est]
        radii = sorted(float(r["source_radius"]) for r in est)
        inside = sum(e <= float(r["source_radius"]) for e, r in zip(errors, est))
        lines.append(
            f"| `{preset}`, σ = 1 count | {len(rests)}/{len(runs)} at rest, worst {rests[-1]:.3f} m from the light "
            f"| {inside}/{len(runs)} inside | median {radii[len(radii) // 2]:.4f} m; estimate to light median "
            f"{sorted(errors)[len(errors) // 2]:.4f} m, largest {max(errors):.4f} m |"
        )
    return lines


def stays_rows(tmp, seeds):
    runs = sweep(tmp / "stay", "burger-lamp", seeds, "sim.t_end=420")
    fractions = sorted(float(r["rest_fraction"]) for r in runs if r["rest_fraction"])
    return f"{len(fractions)}/{len(runs)} seeds rest; the least of them at rest {fractions[0]:.3f} of the time after first resting (300 s and more)"


def largest_lag(rows, source, start, end):
    """The orbit centre's largest distance to the source from `start` to `end`."""
    return max(
        math.dist((float(r["x_avg"]), float(r["y_avg"])), source(float(r["time"])))
        for r in rows
        if start <= float(r["time"]) <= end
    )


def ramp(vx, t_end, start=150.0, end=210.0):
    """The `--set`s of the lamp moving along x at `vx` from `start` to `end`, and where it is at t."""
    sets = ["objective.motion=ramp", f"objective.motion_start={start:g}", f"objective.motion_end={end:g}",
            f"objective.motion_vx={vx:g}", f"sim.t_end={t_end:g}"]
    return sets, lambda t: (LAMP[0] + vx * (min(max(t, start), end) - start), LAMP[1])


def ramp_lags(tmp, seeds):
    """The 0.03 m/s ramp's largest lag over `seeds` seeds: median, largest, seeds within 0.1 m."""
    sets, source = ramp(0.03, 240)
    lags = sorted(
        largest_lag(
            simulate(tmp / f"ramp_seed_{seed}", "burger-lamp", f"measurement.seed={seed}", *sets)[1],
            source,
            150.0,
            210.0,
        )
        for seed in range(1, seeds + 1)
    )
    within = sum(lag <= 0.1 for lag in lags)
    return f"median {fmt(lags[len(lags) // 2])} m, largest {fmt(lags[-1])} m, {within} of {seeds} within 0.1 m"


def motion_rows(tmp):
    lines = []
    start, end = 150.0, 210.0
    step = ["objective.motion=step", "objective.motion_start=150", "objective.motion_dx=0.5", "sim.t_end=300"]
    cases = [
        ("step 0.5 m at 150 s", step, lambda t: (LAMP[0] + (0.5 if t >= start else 0.0), LAMP[1]), False),
        ("ramp 0.03 m/s, 150–210 s", *ramp(0.03, 330), True),
        ("ramp 0.15 m/s, 150–210 s", *ramp(0.15, 330), True),
    ]
    for name, sets, source, moves in cases:
        s, rows = simulate(tmp / name.replace(" ", "_").replace("/", "_"), "burger-lamp", *sets)
        lag = largest_lag(rows, source, start, end) if moves else None
        within = time_within([r for r in rows if float(r["time"]) >= start], source, 0.05)
        lines.append(
            f"| {name} | {fmt(None if within is None else within - start)} s | {fmt(s['reacquire_time'])} s "
            f"| {fmt(lag)} m | {fmt(s['time_lost'])} s | {fmt(s['rest_distance'])} m |"
        )
    return lines


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--seeds", type=int, default=100)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        print("| preset | the paper's third-order law: orbit centre to source at the end, mean \\|v\\|, path (last 60 s) | the bounded law without rest: mean \\|v\\|, path | with `law.rest = auto`: robot to source | mean \\|v\\|, path | time to rest (target 2 × time to 0.05 m) |")
        print("|---|---|---|---|---|---|")
        print("\n".join(rest_rows(tmp)))
        print()
        print(paper_rest_line(tmp))
        print()
        print(f"| preset, {args.seeds} seeds | at rest | source inside the estimate's radius | radius |")
        print("|---|---|---|---|")
        print("\n".join(noise_rows(tmp, args.seeds)))
        print("\n".join(light_rows(tmp, args.seeds)))
        print()
        print(f"No false restarts (`burger-lamp`, 20 seeds, 420 s): {stays_rows(tmp, 20)}.")
        print()
        print("| `burger-lamp`, the source moves | within 0.05 m again after | at rest again after its stop | largest orbit-centre lag while it moves | `time_lost` | robot to source at the end |")
        print("|---|---|---|---|---|---|")
        print("\n".join(motion_rows(tmp)))
        print()
        print(f"The ramp at 0.03 m/s over 16 seeds, the largest orbit-centre lag while it moves: {ramp_lags(tmp, 16)}.")


if __name__ == "__main__":
    main()
