"""Compatibility information in the layout of the FMI Cross-Check rules: for each FMU and FMI
version a reference run (`<Model>_ref.csv`, at most 10 variables, time first), its options
(`<Model>_ref.opt`), the inputs where the FMU has any (`<Model>_in.csv`) and a `ReadMe.txt`
with the build command and the masters that reproduced the reference.

    .venv/bin/python docs/compatibility/generate.py            # rewrite docs/compatibility/
    .venv/bin/python docs/compatibility/generate.py --check    # exit 1 when it is stale

Needs the FMUs of `esc fmu build` in target/fmu/ (FMI 2.0) and target/fmu/fmi3/ (FMI 3.0), and
for Ecos Debian's libtbb12."""

import argparse
import functools
import json
import os
import subprocess
import sys
from importlib.metadata import version
from pathlib import Path

import numpy as np
from fmpy import simulate_fmu

ROOT = Path(__file__).resolve().parents[2]
HERE = ROOT / "docs" / "compatibility"
FMUS = {"fmi2": ROOT / "target" / "fmu", "fmi3": ROOT / "target" / "fmu" / "fmi3"}
# Relative and absolute tolerance a master must meet on every value of _ref.csv.
RTOL, ATOL = 1e-9, 1e-12


def inputs(model, times):
    """The input signals of `model` at `times` (None: the FMU has no input it reads)."""
    if model == "EscController":
        return {"J": 1.0 + 0.5 * np.sin(times) + 0.1 * times}
    if model == "Unicycle":
        return {"v": 0.1 + 0.05 * np.cos(times), "omega": 0.5 * np.sin(0.5 * times)}
    if model == "Objective":
        return {"x": 1.0 + np.cos(times), "y": -2.0 + np.sin(2.0 * times)}
    return None


EXPERIMENTS = {
    # model: (stop time, communication step, output columns after time, what it shows)
    "EscUnicycle": (20.0, 0.01, ["x", "y", "theta", "v", "omega", "J", "J_measured", "h", "distance"],
                    "the paper's Table 1 loop from (1.6, -1.4) approaching the source at (1, -2)"),
    "EscController": (10.0, 0.01, ["v", "omega", "h"],
                      "the sampled Table 2 controller answering a measured J(t) = 1 + 0.5 sin t + 0.1 t"),
    "Unicycle": (10.0, 0.02, ["x", "y", "theta"],
                 "the robot driven by v(t) = 0.1 + 0.05 cos t, omega(t) = 0.5 sin(t/2)"),
    "Objective": (10.0, 0.02, ["J"], "the quartic field along x = 1 + cos t, y = -2 + sin 2t"),
}


def number(x):
    return repr(float(x))


def csv_text(names, columns):
    rows = [",".join(names)]
    rows += [",".join(number(c[k]) for c in columns) for k in range(len(columns[0]))]
    return "\n".join(rows) + "\n"


def run(fmu_path, model):
    stop, step, outputs, _ = EXPERIMENTS[model]
    times = np.round(np.arange(0.0, stop + step / 2, step), 12)
    signals = inputs(model, times)
    table = None
    if signals is not None:
        table = np.array(list(zip(times, *signals.values())), dtype=[("time", float)] + [(n, float) for n in signals])
    result = simulate_fmu(str(fmu_path), stop_time=stop, step_size=step, output_interval=step,
                          input=table, output=outputs)
    return times, signals, result


def libcosim_rows(fmu_path, model):
    """The FMI 2.0 FMU run by libcosim (fixed step, the inputs of each communication point set by
    an override manipulator before the step): the outputs after each step, as _ref.csv's rows
    after the first (libcosim observes no row at the start time)."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    # libcosim's FMI Library (before fmi-library#129) reports the independent variable `time`
    # as lacking a start value, which FMI 2.0 forbids it to have; the FMU loads regardless.
    log_output_level(CosimLogLevel.FATAL)
    stop, step, outputs, _ = EXPERIMENTS[model]
    times = np.round(np.arange(0.0, stop + step / 2, step), 12)
    signals = inputs(model, times) or {}
    execution = CosimExecution.from_step_size(int(round(step * 1e9)))
    index = execution.add_local_slave(CosimLocalSlave(str(fmu_path), model))
    refs = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
    override = CosimManipulator.create_override()
    execution.add_manipulator(override)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    rows = []
    for k in range(len(times) - 1):
        if signals:
            override.slave_real_values(index, [refs[n] for n in signals], [float(x[k]) for x in signals.values()])
        if not execution.step():
            break
        rows.append(observer.last_real_values(index, [refs[n] for n in outputs]))
    return np.array(rows)


_ECOS_KEEP = []


def _ecos_rows_here(fmu_path, model):
    from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure

    EcosLib.set_log_level("err")
    stop, step, outputs, _ = EXPERIMENTS[model]
    times = np.round(np.arange(0.0, stop + step / 2, step), 12)
    signals = inputs(model, times) or {}
    structure = EcosSimulationStructure()
    structure.add_model(model, str(fmu_path))
    sim = EcosSimulation(structure=structure, step_size=step)
    # Kept to the end of the process: destroying the structure unloads the FMU.
    _ECOS_KEEP.extend([structure, sim])
    assert sim.init()
    rows = []
    for k in range(len(times) - 1):
        for name, x in signals.items():
            sim.set_real(f"{model}::{name}", float(x[k]))
        sim.step(1)
        rows.append([sim.get_real(f"{model}::{name}") for name in outputs])
    return rows


@functools.lru_cache(maxsize=None)
def _ecos_rows(fmu_path, model):
    # A child process: Ecos aborts the process that unloads a clocked FMI 3.0 FMU (docs/fmu.md).
    run = subprocess.run([sys.executable, __file__, "--ecos-rows", str(fmu_path), model],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    return json.loads(run.stdout.splitlines()[-1])


def ecos_rows(fmu_path, model):
    """The FMU run by Ecos (fixed step, the inputs of each communication point set before the
    step): the outputs after each step, as libcosim_rows."""
    return np.array(_ecos_rows(str(fmu_path), model))


def reproduces(rows, result, outputs):
    """`rows` equal `result`'s output columns after the first row, within the tolerances."""
    wanted = np.column_stack([result[n] for n in outputs])[1:]
    return rows.shape == wanted.shape and np.allclose(rows, wanted, rtol=RTOL, atol=ATOL)


def masters(fmi, fmu_path, model, result):
    """The masters and versions that reproduced `result`, one line each."""
    lines = [f"  fmpy {version('fmpy')} (simulate_fmu, {'FMU2Slave' if fmi == 'fmi2' else 'FMU3Slave'})"]
    outputs = EXPERIMENTS[model][2]
    if fmi == "fmi2" and reproduces(libcosim_rows(fmu_path, model), result, outputs):
        lines.append(f"  libcosim of libcosimpy {version('libcosimpy')} (fixed step, inputs by an override "
                     "manipulator; every row after the start time)")
    if reproduces(ecos_rows(fmu_path, model), result, outputs):
        lines.append(f"  Ecos of ecospy {version('ecospy')} (fixed step, inputs set before each step; every row "
                     "after the start time)")
    return "".join(line + "\n" for line in lines)


def files_for(fmi, model):
    """{file name: text} of one FMU's compatibility folder."""
    stop, step, outputs, what = EXPERIMENTS[model]
    fmu_path = FMUS[fmi] / f"{model}.fmu"
    times, signals, result = run(fmu_path, model)
    files = {
        f"{model}_ref.csv": csv_text(["time", *outputs], [result["time"], *(result[n] for n in outputs)]),
        f"{model}_ref.opt": f"StartTime, 0.0\nStopTime, {number(stop)}\nStepSize, {number(step)}\nRelTol, {RTOL}\n",
    }
    if signals is not None:
        files[f"{model}_in.csv"] = csv_text(["time", *signals], [times, *signals.values()])
    out = "fmu" if fmi == "fmi2" else "fmu/fmi3"
    files["ReadMe.txt"] = (
        f"{model}.fmu, {'FMI 2.0' if fmi == 'fmi2' else 'FMI 3.0'} co-simulation, from esc-fmu.\n\n"
        f"Build: cargo build --release -p esc-cli -p esc-fmu && target/release/esc fmu build\n"
        f"       (writes target/{out}/{model}.fmu)\n\n"
        f"Reference: {what}, 0 to {number(stop)} s, communication step {number(step)} s, every step output;\n"
        f"the other parameters at their start values.\n"
        + (f"Inputs: {model}_in.csv, one row per communication point.\n" if signals is not None else "")
        + f"\nReproduced within rtol {RTOL}, atol {ATOL} on every value (tests/fmu/test_compatibility.py):\n"
        + masters(fmi, fmu_path, model, result)
    )
    return files


def generate():
    return {Path(fmi) / model / name: text
            for fmi in FMUS for model in EXPERIMENTS for name, text in files_for(fmi, model).items()}


def same(path, text, on_disk):
    """CSV files agree within the tolerances (the last digit of a libm may differ between
    machines); every other file exactly."""
    if not path.name.endswith(".csv"):
        return text == on_disk
    a, b = text.splitlines(), on_disk.splitlines()
    if len(a) != len(b) or a[0] != b[0]:
        return False
    x = np.array([[float(v) for v in row.split(",")] for row in a[1:]])
    y = np.array([[float(v) for v in row.split(",")] for row in b[1:]])
    return x.shape == y.shape and np.allclose(x, y, rtol=RTOL, atol=ATOL)


def stale_files(wanted):
    """The files of `wanted` that docs/compatibility/ lacks or holds different."""
    return [str(p) for p, text in wanted.items()
            if not (HERE / p).is_file() or not same(p, text, (HERE / p).read_text())]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare instead of writing; exit 1 when stale")
    parser.add_argument("--ecos-rows", nargs=2, metavar=("FMU", "MODEL"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.ecos_rows:
        print(json.dumps(_ecos_rows_here(*args.ecos_rows)), flush=True)
        # Leave without unloading the FMU: the rows are out.
        os._exit(0)
    wanted = generate()
    if args.check:
        stale = stale_files(wanted)
        for p in stale:
            print(f"stale: docs/compatibility/{p}")
        return 1 if stale else 0
    for p, text in wanted.items():
        (HERE / p).parent.mkdir(parents=True, exist_ok=True)
        (HERE / p).write_text(text)
        print(f"wrote docs/compatibility/{p}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
