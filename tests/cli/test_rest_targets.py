"""`examples/rest/targets.py`, the generator of docs/rest.md's tables, runs on the shipped
`esc` and reports issue 22's rest, noise and moving-lamp targets held (here on 10 seeds; the ramp
on 16)."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
ESC = ROOT / "target" / "release" / "esc"


def test_the_targets_script_prints_the_tables_with_the_targets_held():
    if not ESC.is_file():
        subprocess.run(["cargo", "build", "--quiet", "--release", "-p", "esc-cli"], cwd=ROOT, check=True)
    out = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "rest" / "targets.py"), "--seeds", "10"],
        check=True, capture_output=True, text=True, timeout=600,
    ).stdout
    first_table = out.split("\n\n")[0].splitlines()
    rows = {line.split("|")[1].strip(): line for line in first_table if line.startswith("| `")}
    # At rest the robot sends zero velocity and travels nothing.
    for preset in ("`burger-light-gaussian`", "`burger-light-flat`", "`burger-lamp`"):
        assert "| 0 m/s, 0 m/min |" in rows[preset], rows[preset]
    # Target 1: at rest within twice the time the same law takes to 0.05 m without rest mode,
    # the last column "T s (2 × t s = 2t s)".
    for preset, line in rows.items():
        rest, bound = line.rstrip(" |").split("|")[-1].strip().split(" s (2 × ")
        assert float(rest) <= float(bound.split("= ")[1].rstrip(" s)")), (preset, line)
    # The paper's third-order law rests too (Table 1: the robot within 0.01 m, zero speed).
    paper = next(line for line in out.splitlines() if line.startswith("The paper's third-order law with"))
    distance = float(paper.split(" m from the source")[0].rsplit(", ", 1)[1])
    assert distance <= 0.01 and ", 0 m/s;" in paper, paper
    ramp = next(line for line in out.splitlines() if line.startswith("The ramp at 0.03 m/s over 16 seeds"))
    assert "16 of 16 within 0.1 m" in ramp, ramp
    lamp = [line for line in out.splitlines() if line.startswith("| `burger-lamp` | 10/10")]
    assert lamp and "10/10 inside" in lamp[0], out
    assert "| `burger-lamp-noisy` | 10/10 at rest within 0.08 m by 300 s" in out, out
    assert "20/20 seeds rest" in out, out
