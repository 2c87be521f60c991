"""`esc sweep --format both`: sweep.parquet, read back with pyarrow, holds exactly the rows and
columns of sweep.csv (numbers equal to the last bit, empty cells as nulls, typed columns)."""

import csv
import math
import subprocess
from pathlib import Path

import pyarrow.parquet as pq

ROOT = Path(__file__).resolve().parents[2]
ESC = ROOT / "target" / "release" / "esc"


def sweep(out, *args):
    if not ESC.is_file():
        subprocess.run(["cargo", "build", "--quiet", "--release", "-p", "esc-cli"], cwd=ROOT, check=True)
    subprocess.run([str(ESC), "sweep", "--preset", "table1", "--set", "sim.t_end=2", "--out", str(out), *args],
                   check=True, capture_output=True)


def test_parquet_is_the_csv(tmp_path):
    # Two rings (one diverging far start) and a grid: labels, nulls, booleans and integers.
    sweep(tmp_path, "--format", "both", "--grid", "law.c=0.5,2", "--ic-ring", "radius=0.3,n=3",
          "--ic-ring", "radius=4,n=2", "--set", "sim.divergence_factor=3")
    with open(tmp_path / "sweep.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    table = pq.read_table(tmp_path / "sweep.parquet")
    assert table.column_names == list(rows[0].keys())
    assert table.num_rows == len(rows) == 10
    assert str(table.schema.field("run").type) == "int64"
    assert str(table.schema.field("diverged").type) == "bool"
    assert str(table.schema.field("final_x").type) == "double"
    assert str(table.schema.field("law.c").type) == "string"
    columns = table.to_pydict()
    nulls = 0
    for i, row in enumerate(rows):
        for name, text in row.items():
            value = columns[name][i]
            if text == "":
                assert value is None or value == "", (name, i)
                nulls += value is None
            elif isinstance(value, bool):
                assert text == str(value).lower(), (name, i)
            elif isinstance(value, int):
                assert int(text) == value, (name, i)
            elif isinstance(value, float):
                assert float(text) == value or (math.isnan(value) and text == "NaN"), (name, i, text, value)
            else:
                assert text == value, (name, i)
    assert nulls > 0 and any(columns["diverged"]) and not all(columns["diverged"])


def test_parquet_alone_writes_no_csv_and_shards_refuse_it(tmp_path):
    sweep(tmp_path / "p", "--format", "parquet", "--grid", "law.c=0.5,2")
    assert (tmp_path / "p" / "sweep.parquet").is_file() and not (tmp_path / "p" / "sweep.csv").exists()
    assert pq.read_table(tmp_path / "p" / "sweep.parquet").num_rows == 2
    r = subprocess.run([str(ESC), "sweep", "--preset", "table1", "--grid", "law.c=0.5,2", "--format", "parquet",
                        "--shard", "1/2", "--out", str(tmp_path / "s")], capture_output=True, text=True)
    assert r.returncode != 0 and "does not combine with --shard" in r.stderr
