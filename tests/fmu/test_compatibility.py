"""docs/compatibility/ is current: regenerated from the FMUs this build packs, every file is
there and equal (CSV values within the stated tolerances), and a changed reference is caught."""

import importlib.util

import pytest

from fmu_helpers import ROOT


@pytest.fixture(scope="module")
def generate(fmus):
    spec = importlib.util.spec_from_file_location("generate", ROOT / "docs" / "compatibility" / "generate.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_compatibility_information_is_current(generate):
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
