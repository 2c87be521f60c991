"""Acceptance 6: wall time of fmpy's simulate_fmu(EscUnicycle, Table 1, 100 s, output_interval
0.01), FMI 2.0 and FMI 3.0, next to the native `esc simulate --preset table1`. Target: ratio
<= 1.5.

    .venv/bin/python tests/fmu/bench_fmu.py [--repeat N]

Both produce the same 10001 rows (tests/fmu/test_fmu_simulate.py checks that); the best of N
runs of each is reported."""

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from fmpy import extract, simulate_fmu  # noqa: E402

from fmu_helpers import ROOT, build_fmus, esc_binary  # noqa: E402


def best(repeat, run):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    fmu = str(build_fmus()["EscUnicycle"])
    esc = str(esc_binary())
    unzipped = extract(fmu)
    with tempfile.TemporaryDirectory() as out:
        native = best(args.repeat, lambda: subprocess.run(
            [esc, "simulate", "--preset", "table1", "--out", out], check=True, capture_output=True))
        inner = json.loads((Path(out) / "summary.json").read_text()).get("wall_seconds")
    packaged = best(args.repeat, lambda: simulate_fmu(fmu, stop_time=100.0, output_interval=0.01))
    extracted = best(args.repeat, lambda: simulate_fmu(unzipped, stop_time=100.0, output_interval=0.01))
    fmu3 = str(ROOT / "target" / "fmu" / "fmi3" / "EscUnicycle.fmu")
    packaged3 = best(args.repeat, lambda: simulate_fmu(fmu3, stop_time=100.0, output_interval=0.01))
    print(f"esc simulate --preset table1 (process, CSV, SVG):      {native:7.3f} s"
          + (f"   (simulation alone {inner:.3f} s)" if inner is not None else ""))
    print(f"fmpy simulate_fmu EscUnicycle.fmu, 100 s, dt 0.01:      {packaged:7.3f} s   ratio {packaged / native:.2f}")
    print(f"fmpy simulate_fmu on the extracted FMU:                 {extracted:7.3f} s   ratio {extracted / native:.2f}")
    print(f"fmpy simulate_fmu fmi3/EscUnicycle.fmu (FMI 3.0):       {packaged3:7.3f} s   ratio {packaged3 / native:.2f}")
    worst = max(packaged, packaged3) / native
    print(f"target ratio <= 1.5: {'met' if worst <= 1.5 else 'NOT met'}")


if __name__ == "__main__":
    main()
