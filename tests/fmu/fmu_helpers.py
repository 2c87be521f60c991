"""Shared by the FMU tests: building the FMUs and the CLI, running `esc`, and driving one FMU
instance call by call through fmpy with its log messages collected."""

import math
import subprocess
import sys
import tomllib
from ctypes import CFUNCTYPE, c_char_p, c_int, c_void_p, cast
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

ROOT = Path(__file__).resolve().parents[2]
MODELS = ("EscUnicycle", "EscController", "Unicycle", "Objective")
ESC = ROOT / "target" / "release" / "esc"


def load_generate():
    """docs/compatibility/generate.py as a module (its masters, runs and tolerances)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("generate", ROOT / "docs" / "compatibility" / "generate.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def cargo(*args):
    subprocess.run(["cargo", *args], cwd=ROOT, check=True)


def build_fmus():
    """`esc fmu build` around the library `cargo test --release` built with the same features."""
    subprocess.run([str(esc_binary()), "fmu", "build", "--out", str(ROOT / "target" / "fmu")], check=True)
    paths = {m: ROOT / "target" / "fmu" / f"{m}.fmu" for m in MODELS}
    missing = [str(p) for p in paths.values() if not p.is_file()]
    assert not missing, f"esc fmu build did not write {missing}"
    return paths


def esc_binary():
    if not ESC.is_file():
        cargo("build", "--quiet", "--release", "-p", "esc-cli")
    return ESC


def esc_simulate(out_dir, preset, *assignments):
    """`esc simulate --preset PRESET --set ...`: trajectory.csv as a structured array."""
    args = [str(esc_binary()), "simulate", "--preset", preset, "--out", str(out_dir)]
    for a in assignments:
        args += ["--set", a]
    subprocess.run(args, check=True, capture_output=True)
    return np.genfromtxt(Path(out_dir) / "trajectory.csv", delimiter=",", names=True)


def fmutool_check(path, fmi):
    """FMU Manipulation Toolbox's `fmutool -check` on the FMU at `path`: the description against
    the FMI `fmi` ("2" or "3") schema and its semantic rules; asserts that it finds no error."""
    fmutool = Path(sys.executable).parent / "fmutool"
    run = subprocess.run([str(fmutool), "-input", str(path), "-check"], capture_output=True, text=True)
    out = run.stdout + run.stderr
    assert run.returncode == 0, out
    assert f"compliant with FMI-{fmi}.0" in out and f"No semantic error against the FMI-{fmi} standard" in out, out


def esc_scenario(preset):
    """The preset as `esc scenario` prints it, flattened to {"section.key": value}."""
    text = subprocess.run(
        [str(esc_binary()), "scenario", preset], check=True, capture_output=True, text=True
    ).stdout
    return {f"{s}.{k}": v for s, keys in tomllib.loads(text).items() for k, v in keys.items()}


def start_values(model_description, scenario):
    """The FMU parameters of `scenario` (as esc_scenario gives it): enumeration items by number,
    an infinite limit as 0 (modelDescription.xml cannot hold INF)."""
    values = {}
    for v in model_description.modelVariables:
        if v.causality != "parameter" or v.name not in scenario:
            continue
        x = scenario[v.name]
        if v.type == "Enumeration":
            x = next(int(i.value) for i in v.declaredType.items if i.name == x)
        elif isinstance(x, float) and math.isinf(x):
            x = 0.0
        values[v.name] = x
    return values


class Unpacked:
    """An extracted FMU and its model description."""

    def __init__(self, fmu_path):
        self.path = fmu_path
        self.dir = extract(str(fmu_path))
        self.md = read_model_description(str(fmu_path))
        self.variables = {v.name: v for v in self.md.modelVariables}


# Log messages of every live instance, by the instance name the FMU passes along.
MESSAGES = {}


def _log(_env, name, status, category, message, argument):
    text = argument if message == b"%s" else message
    MESSAGES.setdefault(name.decode(), []).append((status, category.decode(), text.decode()))


# fmi2CallbackLogger is variadic, which ctypes cannot express; fmpy's formatting proxy
# (addLoggerProxy) solves that with ONE process-wide target that every call overwrites, so an
# instance whose helper was collected sends its messages through a freed thunk (a crash with
# instances in threads). The tests do without it: our FMUs always call
# logger(env, name, status, category, "%s", text) (fmu/src/cosimulation/logger.rs), and on the
# x86-64 System V and AArch64 procedure-call standards a variadic call passes those pointer
# arguments in the same registers as a call with six fixed ones. The one thunk lives as long as
# the process, so no FMU can outlive the logger it was given.
_LOGGER = CFUNCTYPE(None, c_void_p, c_char_p, c_int, c_char_p, c_char_p, c_char_p)(_log)


def logging_callbacks():
    """fmi2CallbackFunctions whose logger files each message under MESSAGES[instance name]."""
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = cast(_LOGGER, fmi2CallbackLoggerTYPE)
    return callbacks


class Slave:
    """One FMU instance driven call by call; every log message lands in `messages` as
    (status, category, text). Instance names must be unique among live instances."""

    def __init__(self, unpacked, name="instance", logging_on=True, guid=None):
        self.md = unpacked.md
        self.variables = unpacked.variables
        self.messages = MESSAGES[name] = []
        self.callbacks = logging_callbacks()
        self.fmu = FMU2Slave(
            guid=guid or self.md.guid,
            unzipDirectory=unpacked.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate(callbacks=self.callbacks, loggingOn=logging_on)

    def vr(self, name):
        return self.variables[name].valueReference

    def set(self, **values):
        for name, x in values.items():
            self.set_one(name, x)

    def set_one(self, name, x):
        v = self.variables[name]
        if v.type == "Real":
            self.fmu.setReal([v.valueReference], [float(x)])
        elif v.type == "Boolean":
            self.fmu.setBoolean([v.valueReference], [bool(x)])
        else:
            self.fmu.setInteger([v.valueReference], [int(x)])

    def get(self, *names):
        return self.fmu.getReal([self.vr(n) for n in names])

    def start(self, start_time=0.0, stop_time=None, **parameters):
        self.fmu.setupExperiment(startTime=start_time, stopTime=stop_time)
        for name, x in parameters.items():
            self.set_one(name, x)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def errors(self):
        return [text for status, category, text in self.messages if status == 3 and category == "logStatusError"]

    def free(self):
        self.fmu.freeInstance()


def check_lifecycles_under_valgrind(tmp_path, unpacked, driver_source, real_type, platform):
    """Builds the C importer `driver_source` and runs 1000 lifecycles of the four FMUs under
    valgrind: no error, no definitely lost bytes (skipped, and saying so, without valgrind or
    a C compiler)."""
    import shutil

    import pytest

    if shutil.which("valgrind") is None:
        pytest.skip("valgrind is not installed (apt-get install valgrind): the memory check did not run")
    compiler = shutil.which("cc") or shutil.which("gcc")
    if compiler is None:
        pytest.skip("no C compiler (cc or gcc) to build the lifecycle driver: the memory check did not run")
    driver = tmp_path / Path(driver_source).stem
    subprocess.run([compiler, "-O1", "-g", "-o", str(driver), str(ROOT / driver_source), "-ldl"], check=True)
    specs = []
    for model, step in [("EscUnicycle", 0.001), ("EscController", 0.01), ("Unicycle", 0.01), ("Objective", 0.01)]:
        md = unpacked[model].md
        # Scalars only: the harness passes one value per reference.
        scalars = [v for v in md.modelVariables if v.type == real_type and not v.dimensions]
        vrs = ",".join(str(v.valueReference) for v in scalars)
        specs.append(f"{md.guid}:{step}:{vrs}")
    library = f"{unpacked['EscUnicycle'].dir}/binaries/{platform}/EscUnicycle.so"
    run = subprocess.run(
        ["valgrind", "--error-exitcode=1", "--leak-check=full", "--errors-for-leak-kinds=definite", "-q",
         str(driver), library, "1000", *specs],
        capture_output=True, text=True, timeout=600,
    )
    assert run.returncode == 0, run.stderr[-4000:] + run.stdout[-2000:]
    assert "1000 cycles" in run.stdout
    assert "definitely lost" not in run.stderr and "Invalid" not in run.stderr
