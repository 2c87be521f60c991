"""EscLoop.ssp, the closed loop EscController + Unicycle + Objective as an SSP 1.0 package, as
`esc fmu build` writes it: its SystemStructure.ssd checked at the schema level, and run from the
package alone by libcosim (libcosimpy), Ecos (ecospy) and fmpy, each applying table1 to each
component without a warning and ending at the same pose."""

import io
import shutil
import zipfile
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from fmpy import read_model_description

from fmu_helpers import ROOT, esc_scenario, fmutool_check, load_generate, start_values
from importers import COMPONENTS, bound_parameters, fmpy_loop, loop_connections, run_child

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}
LOOP = {
    ("Unicycle", "x", "Objective", "x"),
    ("Unicycle", "y", "Objective", "y"),
    ("Objective", "J", "EscController", "J"),
    ("EscController", "v", "Unicycle", "v"),
    ("EscController", "omega", "Unicycle", "omega"),
    # The controller's source estimate reads the pose where J was taken.
    ("Unicycle", "x", "EscController", "x"),
    ("Unicycle", "y", "EscController", "y"),
}
SETS = {"table1": "table1", "table2": "table2", "table2_burger": "table2-burger"}
TARGET = (1.0, -2.0)
# The poses the importers are compared at: a short horizon every master runs in seconds (the
# loop has moved 0.6 m by then), and 20 s, where Table 1 has come within 7 mm of the source.
HORIZON, END = 0.2, 20.0
# Read back at the end of a run: what the preset sets, in each component.
PROBES = {
    "real": ["EscController.law.c", "EscController.law.epsilon", "EscController.robot.v_max",
             "Unicycle.robot.v_max", "Unicycle.robot.x0", "Objective.objective.xd"],
    "integer": ["EscController.law.order_item", "EscController.control.quantisation_item"],
}
# The cross-check rules' tolerances.
GENERATE = load_generate()
RTOL, ATOL = GENERATE.RTOL, GENERATE.ATOL


@pytest.fixture(scope="module")
def ssp(fmus):
    path = ROOT / "target" / "fmu" / "EscLoop.ssp"
    assert path.is_file(), "esc fmu build did not write EscLoop.ssp"
    return path


@pytest.fixture(scope="module")
def archive(ssp):
    with zipfile.ZipFile(ssp) as z:
        return {name: z.read(name) for name in z.namelist()}


def namespaces(xml_bytes):
    return {prefix: uri for _, (prefix, uri) in ET.iterparse(io.BytesIO(xml_bytes), events=["start-ns"])}


def model_description(archive, source, tmp_path_factory):
    path = tmp_path_factory.mktemp("ssp") / source.replace("/", "_")
    path.write_bytes(archive[source])
    return read_model_description(str(path))


def components(root):
    return {c.get("name"): c for c in root.findall("ssd:System/ssd:Elements/ssd:Component", NS)}


def default_step(root):
    algorithm = root.find("ssd:DefaultExperiment/ssd:Annotations/ssc:Annotation/osp:Algorithm/osp:FixedStepAlgorithm", NS)
    return float(algorithm.get("baseStepSize"))


def test_the_ssd_is_ssp_1_0_with_the_three_fmus_in_closed_loop(archive, tmp_path_factory):
    text = archive["SystemStructure.ssd"]
    root = ET.fromstring(text)
    assert root.tag == f"{{{NS['ssd']}}}SystemStructureDescription"
    assert root.get("version") == "1.0"
    declared = namespaces(text)
    for prefix in ("ssd", "ssc", "ssv"):
        assert declared[prefix] == NS[prefix]
    elements = components(root)
    assert set(elements) == set(COMPONENTS)
    descriptions = {}
    for name, component in elements.items():
        source = component.get("source")
        assert source == f"resources/{name}.fmu" and source in archive
        md = model_description(archive, source, tmp_path_factory)
        assert md.coSimulation.modelIdentifier == name
        descriptions[name] = {v.name: v for v in md.modelVariables}
    connections = set()
    for c in root.findall("ssd:System/ssd:Connections/ssd:Connection", NS):
        ends = (c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
        for element, connector, kind in ((ends[0], ends[1], "output"), (ends[2], ends[3], "input")):
            assert element in elements, f"{ends}: no component {element}"
            declared_connectors = {
                k.get("name"): k.get("kind") for k in elements[element].findall("ssd:Connectors/ssd:Connector", NS)
            }
            assert declared_connectors.get(connector) == kind, f"{ends}: {element} has no {kind} connector {connector}"
            variable = descriptions[element].get(connector)
            assert variable is not None and variable.causality == kind, f"{ends}: not an {kind} of {element}.fmu"
            assert variable.type == "Real"
        connections.add(ends)
    assert connections == LOOP


def test_the_packaged_controller_starts_at_table1_and_passes_fmutool(archive, fmus, tmp_path_factory):
    """The package's EscController is the built one (the same library) with Table 1's start
    values, of its own GUID; the standalone one starts at Table 2. fmutool checks it too."""
    packaged = model_description(archive, "resources/EscController.fmu", tmp_path_factory)
    standalone = read_model_description(str(fmus["EscController"]))
    assert packaged.guid != standalone.guid
    starts = {v.name: v.start for v in packaged.modelVariables}
    table1 = esc_scenario("table1")
    for key in ("law.a", "law.c", "law.omega", "law.epsilon"):
        assert float(starts[key]) == table1[key], key
    assert float(starts["law.c"]) != float({v.name: v.start for v in standalone.modelVariables}["law.c"])
    describing = ("modelDescription.xml", "documentation/index.html")
    with zipfile.ZipFile(fmus["EscController"]) as built:
        with zipfile.ZipFile(io.BytesIO(archive["resources/EscController.fmu"])) as inner:
            assert sorted(built.namelist()) == sorted(inner.namelist())
            for name in built.namelist():
                if name not in describing:
                    assert built.read(name) == inner.read(name), name
            # Its documentation names its own GUID and its Table 1 defaults, not Table 2's.
            html = inner.read("documentation/index.html").decode()
            assert packaged.guid in html and "Table 1" in html and standalone.guid not in html
    path = tmp_path_factory.mktemp("fmutool") / "EscController.fmu"
    path.write_bytes(archive["resources/EscController.fmu"])
    fmutool_check(path, "2")


def test_the_ssd_validates_against_the_ssp_1_0_schemas(ssp):
    """fmpy ships the SSP 1.0 XSDs and validates the .ssd and every bound .ssv against them."""
    from fmpy.ssp.ssd import read_ssd

    ssd = read_ssd(str(ssp), validate=True)
    for c in ssd.system.elements:
        # SSP applies every binding: only the default set is bound, and only the component's own.
        assert [b.source for b in c.parameterBindings] == [f"resources/table1/{c.name}.ssv"]
        assert [s.name for s in c.parameterBindings[0].parameterValues] == ["table1"]


def test_the_default_experiment_gives_a_fixed_step_libcosim_reads(archive):
    root = ET.fromstring(archive["SystemStructure.ssd"])
    experiment = root.find("ssd:DefaultExperiment", NS)
    assert float(experiment.get("startTime")) == 0.0 and float(experiment.get("stopTime")) > 20.0
    # table1's dither period is 1 ms; with the fixed-step master's delays 1e-4 s diverges.
    assert default_step(root) == pytest.approx(2e-5)


def ssv_values(text):
    """{name: value text} of an .ssv, refusing ssv:Enumeration (libcosim aborts on it)."""
    ssv = ET.fromstring(text)
    assert ssv.tag == f"{{{NS['ssv']}}}ParameterSet"
    values = {}
    for p in ssv.findall("ssv:Parameters/ssv:Parameter", NS):
        (value,) = list(p)
        assert value.tag != f"{{{NS['ssv']}}}Enumeration", "libcosim aborts on ssv:Enumeration"
        values[p.get("name")] = value.get("value")
    return ssv.get("name"), values


def same_value(text, x):
    return ((text == "true") if isinstance(x, bool) else type(x)(float(text) if isinstance(x, float) else text)) == x


@pytest.mark.parametrize("file_name,preset", SETS.items())
def test_each_component_binds_its_own_parameters_at_the_presets_values(archive, tmp_path_factory, file_name, preset):
    scenario = esc_scenario(preset)
    for name in COMPONENTS:
        set_name, values = ssv_values(archive[f"resources/{file_name}/{name}.ssv"])
        assert set_name == file_name
        md = model_description(archive, f"resources/{name}.fmu", tmp_path_factory)
        parameters = {v.name: v for v in md.modelVariables if v.causality == "parameter"}
        # Exactly the component's own, but the Enumerations: libcosim and Ecos warn on each.
        assert set(values) == {n for n, v in parameters.items() if v.type != "Enumeration"}, name
        expected = start_values(md, scenario)
        for key, x in expected.items():
            # An Enumeration's item goes by its Integer alias, which the FMU applies.
            text = values[key] if parameters[key].type != "Enumeration" else values[f"{key}_item"]
            assert same_value(text, x), f"{preset}: {name}.{key} = {text}, the preset has {x}"


@pytest.mark.parametrize("file_name,preset", SETS.items())
def test_the_unbound_set_of_earlier_packages_keeps_every_parameter(archive, tmp_path_factory, file_name, preset):
    set_name, values = ssv_values(archive[f"resources/{file_name}.ssv"])
    assert set_name == file_name
    scenario = esc_scenario(preset)
    for name in COMPONENTS:
        md = model_description(archive, f"resources/{name}.fmu", tmp_path_factory)
        assert {v.name for v in md.modelVariables if v.causality == "parameter"} <= set(values)
        for key, x in start_values(md, scenario).items():
            assert same_value(values[key], x), f"{preset}: {key}"


def test_each_other_set_has_its_variant_ssd(archive):
    for file_name in SETS:
        if file_name == "table1":
            continue
        root = ET.fromstring(archive[f"{file_name}.ssd"])
        for name, component in components(root).items():
            sources = [b.get("source") for b in component.findall("ssd:ParameterBindings/ssd:ParameterBinding", NS)]
            assert sources == [f"resources/{file_name}/{name}.ssv"]


def libcosim_run(path, step, until):
    """Loads `path` in libcosim with a fixed step, runs it to `until` s; the execution, a last-value
    observer and {component: {variable: value reference}}."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    execution = CosimExecution.from_ssp_file(str(path), int(round(step * 1e9)))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    indices = {s.name.decode(): s.index for s in execution.slave_infos()}
    references = {
        name: {v.name.decode(): v.reference for v in execution.slave_variables(index)}
        for name, index in indices.items()
    }
    assert execution.simulate_until(int(round(until * 1e9)))
    return execution, observer, indices, references


def expected_probes(preset):
    """PROBES' values by the preset, from `esc scenario` and the FMUs' enumeration items."""
    scenario = esc_scenario(preset)
    item = {"law.order": ["first", "third", "bounded"], "control.quantisation": ["truncate", "error-feedback"]}
    real = [0.0 if scenario[n.split(".", 1)[1]] == float("inf") else scenario[n.split(".", 1)[1]] for n in PROBES["real"]]
    integer = [item[k].index(scenario[k]) + 1 for k in ("law.order", "control.quantisation")]
    return real, integer


def distance(pose):
    return ((pose[0] - TARGET[0]) ** 2 + (pose[1] - TARGET[1]) ** 2) ** 0.5


@pytest.fixture(scope="module")
def libcosim_table1(ssp, archive):
    """libcosim's default run of the package (its first bindings, the package's step), in a child
    process whose output is libcosim's log."""
    step = default_step(ET.fromstring(archive["SystemStructure.ssd"]))
    result, log, code = run_child("libcosim_ssp", str(ssp), step, [HORIZON, END], PROBES)
    assert code == 0 and result is not None, log[-3000:]
    return result, log


@pytest.fixture(scope="module")
def ecos_table1(ssp, archive, ecos):
    """Ecos's run of the package with the set table1 (Ecos applies no binding unless named)."""
    step = default_step(ET.fromstring(archive["SystemStructure.ssd"]))
    result, log, code = run_child("ecos_ssp", str(ssp), step, [HORIZON, END], "table1", PROBES)
    assert code == 0 and result is not None, log[-3000:]
    return result, log


@pytest.fixture(scope="module")
def fmpy_table1(ssp, archive, tmp_path_factory):
    """fmpy's FMU classes run the package's FMUs with what SystemStructure.ssd binds, as fmpy's
    read_ssd reads it, stepped as libcosim and Ecos step."""
    out = tmp_path_factory.mktemp("fmpy_loop")
    with zipfile.ZipFile(ssp) as z:
        z.extractall(out)
    step = default_step(ET.fromstring(archive["SystemStructure.ssd"]))
    fmus = {c: out / "resources" / f"{c}.fmu" for c in COMPONENTS}
    return fmpy_loop(fmus, loop_connections(ssp), step, [HORIZON], bound_parameters(ssp)), fmus, step


def test_libcosim_applies_table1_without_an_ssp_warning(libcosim_table1):
    result, log = libcosim_table1
    assert [line for line in log.splitlines() if "SSP parameter set" in line] == []
    # What is left is libcosim's note on each FMI 2.0 Enumeration, read through its alias.
    warnings = [line for line in log.splitlines() if "[warning]" in line]
    assert warnings and all("FMI 2.0 Enumeration variable type not supported" in w for w in warnings), warnings
    assert (result["real"], result["integer"]) == expected_probes("table1")


def test_libcosim_runs_the_package_to_the_source_with_table1(libcosim_table1):
    """No variable is connected by hand: libcosim takes components, connections, the default set
    (table1) and the step from the package. Table 1 converges within about 20 s."""
    pose = libcosim_table1[0]["poses"][-1]
    assert distance(pose) < 0.007, f"robot at {pose}, {distance(pose)} m from the target"


def test_ecos_applies_table1_without_a_warning_and_reaches_the_source(ecos_table1):
    result, log = ecos_table1
    assert [line for line in log.splitlines() if "warn" in line.lower()] == []
    assert (result["real"], result["integer"]) == expected_probes("table1")
    assert distance(result["poses"][-1]) < 0.007


def test_ecos_default_run_is_table1(ssp, archive, ecos, ecos_table1):
    """Ecos's `init()` applies no binding: it runs the FMUs' start values, and the package's
    EscController starts at Table 1 (the standalone one at Table 2), so the default run is the
    run of the set table1, to the bit."""
    step = default_step(ET.fromstring(archive["SystemStructure.ssd"]))
    result, log, code = run_child("ecos_ssp", str(ssp), step, [HORIZON, END], None, PROBES)
    assert code == 0 and result is not None, log[-3000:]
    # The enumerations' item aliases start at 0, which leaves the enumerations, at Table 1's
    # items, in charge.
    assert (result["real"], result["integer"]) == (expected_probes("table1")[0], [0, 0])
    assert result["poses"] == ecos_table1[0]["poses"]


def test_libcosim_ecos_and_fmpy_end_at_the_same_pose(libcosim_table1, ecos_table1, fmpy_table1):
    """Within the cross-check tolerances at HORIZON. By 20 s libcosim and Ecos part by a few
    1e-7 m: Ecos's time is a running sum of the step, libcosim's whole nanoseconds, and the
    4e-10 s by which Ecos's clock is off at 20 s shifts the 1 kHz dither's phase."""
    libcosim, ecos, fmpy = libcosim_table1[0]["poses"], ecos_table1[0]["poses"], fmpy_table1[0]["poses"]
    assert np.allclose(ecos[0], fmpy[0], rtol=RTOL, atol=ATOL), (ecos[0], fmpy[0])
    assert np.allclose(libcosim[0], ecos[0], rtol=RTOL, atol=ATOL), (libcosim[0], ecos[0])
    assert np.allclose(libcosim[1], ecos[1], rtol=0, atol=1e-6), (libcosim[1], ecos[1])
    assert distance(fmpy[0]) < 0.7 * distance([1.6, -1.4]), "the loop heads for the source"


def test_fmpy_simulate_ssp_runs_the_bound_set_from_inputs_at_zero(ssp, ecos_table1, fmpy_table1):
    """fmpy's simulate_ssp applies neither the SSD's bindings nor its default experiment: it takes
    the bound set with component-qualified, typed names (it would set a Boolean from the text
    "false" as true), the stop time and the step. It starts every input at 0 instead of the
    outputs after initialisation, so Objective first sees (0, 0) and the controller J = 17 for
    one step: the same master from zero inputs gives its pose, 2 cm from the others' at 0.2 s.
    (Its accumulated time takes one step past the stop time: 10001 rows.)"""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet

    qualified = ParameterSet(name="table1")
    for name, x in bound_parameters(ssp).items():
        p = Parameter(name=name)
        p.value = x
        qualified.parameters.append(p)
    _, fmus, step = fmpy_table1
    result = simulate_ssp(str(ssp), stop_time=HORIZON, step_size=step, parameter_set=qualified)
    pose = [result[f"Unicycle.{v}"][-1] for v in ("x", "y")]
    from_zero = fmpy_loop(fmus, loop_connections(ssp), step, [len(result) * step], bound_parameters(ssp),
                          exchange_at_start=False)
    assert np.allclose(pose, from_zero["poses"][0][:2], rtol=RTOL, atol=ATOL), (pose, from_zero)
    assert not np.allclose(pose, ecos_table1[0]["poses"][0][:2], rtol=0, atol=1e-4)
    # Its default run, with no parameter set, is the same run: the package's FMUs start at
    # Table 1.
    default = simulate_ssp(str(ssp), stop_time=HORIZON, step_size=step)
    assert [default[f"Unicycle.{v}"][-1] for v in ("x", "y")] == pose


def test_libcosim_loads_a_variant_ssd_with_its_set(ssp, tmp_path):
    """libcosim opens a variant SSD by its path in an extracted copy; its set reaches the FMUs."""
    with zipfile.ZipFile(ssp) as z:
        z.extractall(tmp_path)
    variant = tmp_path / "table2_burger.ssd"
    step = default_step(ET.parse(variant).getroot())
    assert step == pytest.approx(1e-3), "a fifth of the 200 Hz control period"
    _, observer, index, vr = libcosim_run(variant, step, 0.1)
    controller = vr["EscController"]
    c, v_quantum = observer.last_real_values(index["EscController"], [controller["law.c"], controller["robot.v_quantum"]])
    assert (c, v_quantum) == (55.0, 0.01)
    (v_max,) = observer.last_real_values(index["Unicycle"], [vr["Unicycle"]["robot.v_max"]])
    assert v_max == 0.22
    # libcosim ignores the Enumeration control.quantisation; its Integer alias carries
    # table2-burger's error-feedback (item 2) into the controller.
    (item,) = observer.last_integer_values(index["EscController"], [controller["control.quantisation_item"]])
    assert item == 2


def test_ecos_runs_a_variant_by_its_set_name_from_a_copy_where_it_is_the_ssd(ssp, tmp_path, ecos):
    """Ecos reads only SystemStructure.ssd, and applies the set `init` names: a variant runs from
    an extracted copy whose SystemStructure.ssd is the variant."""
    with zipfile.ZipFile(ssp) as z:
        z.extractall(tmp_path)
    shutil.copy(tmp_path / "table2_burger.ssd", tmp_path / "SystemStructure.ssd")
    result, log, code = run_child("ecos_ssp", str(tmp_path), 1e-3, [0.1], "table2_burger", PROBES)
    assert code == 0 and result is not None, log[-3000:]
    assert [line for line in log.splitlines() if "warn" in line.lower()] == []
    assert (result["real"], result["integer"]) == expected_probes("table2-burger")


def test_libcosim_takes_the_step_from_the_packages_annotation(ssp, archive):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.ERROR)
    execution = CosimExecution.from_ssp_file(str(ssp))
    assert execution.step(3)
    step = default_step(ET.fromstring(archive["SystemStructure.ssd"]))
    assert execution.status().current_time == 3 * int(round(step * 1e9))
