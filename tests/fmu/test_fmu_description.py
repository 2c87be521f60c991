"""Acceptance 1: every FMU passes fmpy's validation; value references are unique per base type;
the archive has the layout FMI requires."""

import zipfile
from collections import Counter

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from fmu_helpers import MODELS, ROOT

BASE_TYPE = {"Real": "Real", "Integer": "Integer", "Enumeration": "Integer", "Boolean": "Boolean", "String": "String"}


@pytest.mark.parametrize("model", MODELS)
def test_validate_fmu_reports_no_problem(fmus, model):
    assert validate_fmu(str(fmus[model])) == []
    read_model_description(str(fmus[model]), validate=True)


@pytest.mark.parametrize("model", MODELS)
def test_value_references_are_unique_per_base_type(fmus, model):
    md = read_model_description(str(fmus[model]))
    counts = Counter((BASE_TYPE[v.type], v.valueReference) for v in md.modelVariables)
    assert [key for key, n in counts.items() if n > 1] == []


@pytest.mark.parametrize("model", MODELS)
def test_archive_layout_and_checked_in_description(fmus, model):
    with zipfile.ZipFile(fmus[model]) as z:
        names = sorted(z.namelist())
        assert names == sorted(
            ["modelDescription.xml", f"binaries/linux64/{model}.so", "documentation/index.html"]
        )
        assert all(i.compress_type in (zipfile.ZIP_DEFLATED, zipfile.ZIP_STORED) for i in z.infolist())
        description = z.read("modelDescription.xml").decode()
        html = z.read("documentation/index.html").decode()
    assert description == (ROOT / "modelDescription" / f"{model}.xml").read_text()
    md = read_model_description(str(fmus[model]))
    assert md.coSimulation.modelIdentifier == model
    cs = md.coSimulation
    assert cs.canHandleVariableCommunicationStepSize and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert cs.canNotUseMemoryManagementFunctions and not cs.canBeInstantiatedOnlyOncePerProcess
    assert [c.name for c in md.logCategories] == ["logEvents", "logStatusWarning", "logStatusError", "logAll"]
    for v in md.modelVariables:
        assert v.name in html
        assert v.start is None or "inf" not in str(v.start).lower() and "nan" not in str(v.start).lower()


def test_default_experiment_of_the_loop_is_table_1(fmus):
    md = read_model_description(str(fmus["EscUnicycle"]))
    e = md.defaultExperiment
    assert (float(e.startTime), float(e.stopTime), float(e.stepSize)) == (0.0, 100.0, 0.01)
    start = {v.name: v.start for v in md.modelVariables}
    assert (float(start["law.a"]), float(start["law.c"]), float(start["law.epsilon"])) == (0.5, 0.5, 0.001)
    assert (float(start["robot.x0"]), float(start["robot.y0"])) == (1.6, -1.4)


def fnv1a(seed, data):
    h = seed
    for b in data:
        h = ((h ^ b) * 0x0100_0000_01B3) % (1 << 64)
    return h


@pytest.mark.parametrize("model", MODELS)
def test_guid_is_the_hash_of_the_description_without_it(model):
    """The GUID is FNV-1a (two seeds) of modelDescription.xml with guid="": a stable
    serialisation, so it changes exactly when the interface does."""
    text = (ROOT / "modelDescription" / f"{model}.xml").read_text()
    guid = read_model_description(str(ROOT / "modelDescription" / f"{model}.xml")).guid
    blank = text.replace(f'guid="{guid}"', 'guid=""', 1).encode()
    a, b = fnv1a(0xCBF29CE484222325, blank), fnv1a(0x6C62272E07BB0142, blank)
    expected = f"{{{a >> 32:08x}-{(a >> 16) & 0xFFFF:04x}-{a & 0xFFFF:04x}-{b >> 48:04x}-{b & 0xFFFFFFFFFFFF:012x}}}"
    assert guid == expected
