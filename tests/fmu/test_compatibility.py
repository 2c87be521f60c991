"""docs/compatibility/ is current: regenerated from the FMUs this build packs, every file is
there and equal (CSV values within the stated tolerances), and a changed reference is caught.
Beyond the single FMUs: the FMI 3.0 loop in Ecos against fmpy, Ecos's FMI 3.0 teardown bug
(docs/fmu.md), and `fmutool -check` on every FMU."""

import signal

import numpy as np
import pytest

from fmu_helpers import ROOT, fmutool_check, load_generate
from importers import COMPONENTS, bound_parameters, fmpy_loop, loop_connections, run_child


@pytest.fixture(scope="module")
def generate(fmus):
    return load_generate()


def test_the_compatibility_information_is_current(generate, ecos):
    wanted = generate.generate()
    assert len(wanted) == 2 * 4 * 3 + 2 * 3  # per version: 4 FMUs x (ref, opt, ReadMe) + 3 inputs
    stale = generate.stale_files(wanted)
    assert stale == [], "regenerate with `.venv/bin/python docs/compatibility/generate.py`"


def test_a_changed_reference_value_is_stale(generate):
    wanted = generate.generate()
    path = next(p for p in wanted if p.name == "Unicycle_ref.csv" and p.parts[0] == "fmi3")
    rows = wanted[path].splitlines()
    cells = rows[-1].split(",")
    cells[1] = repr(float(cells[1]) * (1 + 1e-6))
    changed = {path: "\n".join(rows[:-1] + [",".join(cells)]) + "\n"}
    assert generate.stale_files(changed) == [str(path)]
    assert generate.stale_files({path: wanted[path]}) == []


def test_both_versions_give_the_same_reference(generate):
    wanted = generate.generate()
    for path, text in wanted.items():
        if path.parts[0] == "fmi3" and path.name.endswith(".csv"):
            assert text == wanted[type(path)("fmi2", *path.parts[1:])], path


@pytest.mark.parametrize("model", ["EscUnicycle", "EscController", "Unicycle", "Objective"])
def test_libcosim_reproduces_each_fmi2_reference_and_a_changed_one_does_not(generate, model):
    fmu = generate.FMUS["fmi2"] / f"{model}.fmu"
    outputs = generate.EXPERIMENTS[model][2]
    result = generate.run(fmu, model)[2]
    rows = generate.libcosim_rows(fmu, model)
    assert len(rows) == len(result) - 1
    assert generate.reproduces(rows, result, outputs)
    rows[-1, 0] *= 1 + 1e-6
    assert not generate.reproduces(rows, result, outputs)


@pytest.mark.parametrize("fmi", ["fmi2", "fmi3"])
@pytest.mark.parametrize("model", ["EscUnicycle", "EscController", "Unicycle", "Objective"])
def test_ecos_reproduces_each_reference_but_the_controllers_and_a_changed_one_does_not(generate, ecos, fmi, model):
    """Ecos's communication points are running sums of the step, off the reference's k * 0.01 s
    by up to 2e-13 s within 10 s; the Table 2 controller's unsaturated command turns that into 2e-9
    of v: outside rtol 1e-9, inside 1e-8 (fmpy stepped on the same sums gives Ecos's v)."""
    fmu = generate.FMUS[fmi] / f"{model}.fmu"
    outputs = generate.EXPERIMENTS[model][2]
    result = generate.run(fmu, model)[2]
    rows = generate.ecos_rows(fmu, model)
    assert len(rows) == len(result) - 1
    assert generate.reproduces(rows, result, outputs) == (model != "EscController")
    wanted = np.column_stack([result[n] for n in outputs])[1:]
    assert np.allclose(rows, wanted, rtol=1e-8, atol=generate.ATOL)
    rows[-1, 0] *= 1 + 1e-6
    assert not generate.reproduces(rows, result, outputs)


FMI3_DIR = ROOT / "target" / "fmu" / "fmi3"


def test_ecos_runs_the_fmi3_loop_as_fmpy_does(fmus, ecos):
    """The FMI 3.0 FMUs coupled by hand in Ecos, with EscLoop.ssp's table1 set, and in fmpy's
    FMU3Slave stepped as Ecos steps: the same poses within the cross-check tolerances."""
    generate = load_generate()
    ssp = ROOT / "target" / "fmu" / "EscLoop.ssp"
    parameters, connections = bound_parameters(ssp), loop_connections(ssp)
    probes = {"real": ["EscController.law.c", "Unicycle.robot.x0"], "integer": ["EscController.law.order_item"]}
    ecos_run, log, code = run_child("ecos_loop", str(FMI3_DIR), connections, 2e-5, [0.1, 0.2], parameters, probes)
    assert code == 0 and ecos_run is not None, log[-3000:]
    assert ecos_run["real"] == [parameters["EscController.law.c"], parameters["Unicycle.robot.x0"]]
    assert ecos_run["integer"] == [parameters["EscController.law.order_item"]]
    fmpy_run = fmpy_loop({c: FMI3_DIR / f"{c}.fmu" for c in COMPONENTS}, connections, 2e-5, [0.1, 0.2], parameters)
    assert np.allclose(ecos_run["poses"], fmpy_run["poses"], rtol=generate.RTOL, atol=generate.ATOL)
    # The loop moved: 0.2 s of Table 1 take the robot 0.6 m towards the source.
    assert abs(fmpy_run["poses"][-1][0] - parameters["Unicycle.robot.x0"]) > 0.3


def test_ecos_aborts_the_process_that_unloads_the_clocked_fmi3_controller(fmus, ecos):
    """Ecos 0.7.2's fmi4c frees the `clocks` attribute of a clocked FMI 3.0 variable twice when it
    unloads the FMU (docs/fmu.md). When this fails, Ecos has fixed it: update docs/fmu.md."""
    _, log, code = run_child("ecos_unload", str(FMI3_DIR / "EscController.fmu"))
    assert code == -signal.SIGABRT and "double free or corruption" in log, (code, log[-2000:])
    # The workarounds: FMUs without clocks, and the FMI 2.0 controller, unload cleanly.
    for fmu in (FMI3_DIR / "Unicycle.fmu", fmus["EscController"]):
        result, log, code = run_child("ecos_unload", str(fmu))
        assert (result, code) == ("unloaded", 0), log[-2000:]


@pytest.mark.parametrize("fmi", ["2", "3"])
def test_fmutool_check_finds_no_error_in_any_fmu(fmus, fmi):
    """FMU Manipulation Toolbox's `fmutool -check`: the description against the standard's schema
    and its semantic rules, for each FMU of the suite (EscLoop.ssp packs the FMI 2.0 three)."""
    for model in fmus:
        fmutool_check(fmus[model] if fmi == "2" else FMI3_DIR / f"{model}.fmu", fmi)
