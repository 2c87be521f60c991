#!/usr/bin/env python3
"""Runs every benchmark of the project in one go on the machine at hand and prints the Markdown
table of docs/performance.md: the machine (CPU, cores, date), each figure and the command that
measured it. Ratios measured side by side in one run carry the claims; absolute times belong
to the machine named.

    python3 examples/performance/table.py            # builds what it needs (release)
    python3 examples/performance/table.py --write docs/performance.md

With `--write FILE` the table replaces the one between FILE's `<!-- table -->` and
`<!-- /table -->` lines.

The FMU row needs the venv of `tests/run.sh` (fmpy); without it the row says so.
"""

import datetime
import os
import platform
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
VENV_PYTHON = ROOT / ".venv" / "bin" / "python"


def run(cmd):
    out = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed:\n{out.stdout}\n{out.stderr}")
    return out.stdout


def grab(pattern, text, what):
    m = re.search(pattern, text)
    if not m:
        sys.exit(f"no {what} in:\n{text}")
    return m.groups()


def machine():
    model = "unknown CPU"
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            model = line.split(":", 1)[1].strip()
            break
    return f"{os.cpu_count()} cores, {model}, {platform.system()} {platform.release()}, {datetime.date.today().isoformat()}"


def rows():
    table1 = run(["cargo", "bench", "-q", "-p", "esc-core", "--bench", "table1"])
    best, median, ns = grab(r"best ([\d.]+) s, median ([\d.]+) s \(([\d.]+) ns/step\)", table1, "table1 figure")
    plain_ns, slower = grab(r"\(([\d.]+) ns/step, ([\d.]+)x slower\)", table1, "plain RK4 figure")
    yield ("`table1`, 100 s, 10⁷ RK4 steps, one thread", f"best {best} s, median {median} s: {ns} ns/step",
           f"{slower}× faster than a plain RK4 with sin/cos per stage ({plain_ns} ns/step)",
           "`cargo bench -p esc-core --bench table1`")

    lanes = run(["cargo", "bench", "-q", "-p", "esc-core", "--bench", "lanes"])
    alone, laned, gain = grab(r"alone ([\d.]+) runs/s .*? lanes ([\d.]+) runs/s .*?: ([\d.]+)x", lanes, "lanes figure")
    yield ("`esc sweep --preset noise-low --set sim.t_end=20 --seeds 64`, one thread", f"alone {alone} runs/s, 16 lanes {laned} runs/s",
           f"lanes {gain}× alone (summaries identical)", "`cargo bench -p esc-core --bench lanes`")

    if VENV_PYTHON.exists():
        run(["cargo", "build", "-q", "--release", "-p", "esc-cli", "-p", "esc-fmu"])
        fmu = run([str(VENV_PYTHON), "tests/fmu/bench_fmu.py", "--repeat", "5"])
        native = grab(r"esc simulate --preset table1[^:]*:\s+([\d.]+) s", fmu, "native figure")[0]
        fmi2, r2 = grab(r"simulate_fmu EscUnicycle.fmu[^:]*:\s+([\d.]+) s\s+ratio ([\d.]+)", fmu, "FMI 2.0 figure")
        fmi3, r3 = grab(r"FMI 3.0\):\s+([\d.]+) s\s+ratio ([\d.]+)", fmu, "FMI 3.0 figure")
        yield ("`EscUnicycle` in fmpy's `simulate_fmu`, Table 1, 100 s, output every 0.01 s", f"native {native} s, FMI 2.0 {fmi2} s, FMI 3.0 {fmi3} s",
               f"FMI 2.0 {r2}×, FMI 3.0 {r3}× the native `esc simulate` (target ≤ 1.5)", "`.venv/bin/python tests/fmu/bench_fmu.py --repeat 5`")
    else:
        yield ("`EscUnicycle` in fmpy", "not measured: no .venv (run tests/run.sh once)", "", "`.venv/bin/python tests/fmu/bench_fmu.py --repeat 5`")

    node = run(["cargo", "run", "-q", "--release", "-p", "esc-zenoh-node", "--bin", "esc-node-bench"])
    p50, p99 = grab(r"cmd_vel put returned, \d+ steps: p50 ([\d.]+) us, p99 ([\d.]+) us", node, "latency figure")
    rt50, rt99 = grab(r"two zenoh hops\), \d+ samples: p50 ([\d.]+) us, p99 ([\d.]+) us", node, "round trip figure")
    j50, j99 = grab(r"periods: p50 ([\d.]+) us, p99 ([\d.]+) us", node, "jitter figure")
    cpu, share = grab(r"10 s: ([\d.]+) s CPU \(([\d.]+)% of one core", node, "CPU figure")
    command = "`cargo run --release -p esc-zenoh-node --bin esc-node-bench`"
    yield ("esc-node: clock sample's arrival → cmd_vel put returned", f"p50 {p50} µs, p99 {p99} µs",
           f"target p99 ≤ 200 µs: {'met' if float(p99) <= 200 else 'not met'}", command)
    yield ("esc-node: round trip through zenoh (two hops)", f"p50 {rt50} µs, p99 {rt99} µs", "", command)
    yield ("esc-node: 50 Hz loop period jitter", f"p50 {j50} µs, p99 {j99} µs",
           f"target p99 ≤ 1 ms: {'met' if float(j99) <= 1000 else 'not met'}", command)
    yield ("esc-node: 100 robots at 50 Hz for 10 s", f"{cpu} s CPU", f"{share} % of one core", command)


def table():
    lines = [f"Measured on {machine()} by `python3 examples/performance/table.py`:", ""]
    lines += ["| what | figure | ratio or verdict | command |", "|---|---|---|---|"]
    lines += ["| " + " | ".join(row) + " |" for row in rows()]
    return "\n".join(lines)


def main():
    text = table()
    if len(sys.argv) == 3 and sys.argv[1] == "--write":
        path = Path(sys.argv[2])
        doc = path.read_text()
        start, end = "<!-- table -->\n", "<!-- /table -->"
        if start not in doc or end not in doc:
            sys.exit(f"{path} has no {start.strip()} ... {end} lines")
        head, rest = doc.split(start, 1)
        path.write_text(head + start + text + "\n" + end + rest.split(end, 1)[1])
    print(text)


if __name__ == "__main__":
    main()
