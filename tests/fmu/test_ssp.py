"""EscLoop.ssp, the closed loop EscController + Unicycle + Objective as an SSP 1.0 package, as
`esc fmu build` writes it: its SystemStructure.ssd checked at the schema level, and run by
libcosim (libcosimpy) from the package alone, with the default parameter set table1."""

import io
import zipfile
import xml.etree.ElementTree as ET

import pytest
from fmpy import read_model_description

from fmu_helpers import ROOT, esc_scenario, start_values

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}
COMPONENTS = ("EscController", "Unicycle", "Objective")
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


def test_the_ssd_validates_against_the_ssp_1_0_schemas(ssp):
    """fmpy ships the SSP 1.0 XSDs and validates the .ssd and every bound .ssv against them."""
    from fmpy.ssp.ssd import read_ssd

    ssd = read_ssd(str(ssp), validate=True)
    bound = {b.source for c in ssd.system.elements for b in c.parameterBindings}
    assert bound == {"resources/table1.ssv"}, "SSP applies every binding: only the default set is bound"


def test_the_default_experiment_gives_a_fixed_step_libcosim_reads(archive):
    root = ET.fromstring(archive["SystemStructure.ssd"])
    experiment = root.find("ssd:DefaultExperiment", NS)
    assert float(experiment.get("startTime")) == 0.0 and float(experiment.get("stopTime")) > 20.0
    # table1's dither period is 1 ms; with the fixed-step master's delays 1e-4 s diverges.
    assert default_step(root) == pytest.approx(2e-5)


@pytest.mark.parametrize("file_name,preset", SETS.items())
def test_each_parameter_set_gives_every_component_the_presets_values(archive, tmp_path_factory, file_name, preset):
    ssv = ET.fromstring(archive[f"resources/{file_name}.ssv"])
    assert ssv.tag == f"{{{NS['ssv']}}}ParameterSet" and ssv.get("name") == file_name
    values = {}
    for p in ssv.findall("ssv:Parameters/ssv:Parameter", NS):
        (value,) = list(p)
        assert value.tag != f"{{{NS['ssv']}}}Enumeration", "libcosim aborts on ssv:Enumeration"
        values[p.get("name")] = value.get("value")
    scenario = esc_scenario(preset)
    for name in COMPONENTS:
        md = model_description(archive, f"resources/{name}.fmu", tmp_path_factory)
        expected = start_values(md, scenario)
        parameters = [v.name for v in md.modelVariables if v.causality == "parameter"]
        assert set(parameters) <= set(values), f"{preset}: {name} lacks {set(parameters) - set(values)}"
        for key, x in expected.items():
            text = values[key]
            got = (text == "true") if isinstance(x, bool) else type(x)(float(text) if isinstance(x, float) else text)
            assert got == x, f"{preset}: {name}.{key} = {text}, the preset has {x}"


def test_each_other_set_has_its_variant_ssd(archive):
    for file_name in SETS:
        if file_name == "table1":
            continue
        root = ET.fromstring(archive[f"{file_name}.ssd"])
        for component in components(root).values():
            sources = [b.get("source") for b in component.findall("ssd:ParameterBindings/ssd:ParameterBinding", NS)]
            assert sources == [f"resources/{file_name}.ssv"]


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


def test_libcosim_runs_the_package_to_the_source_with_table1(ssp, archive):
    """No variable is connected by hand: libcosim takes components, connections, the default set
    (table1) and the step from the package. Table 1 converges within about 20 s."""
    step = default_step(ET.fromstring(archive["SystemStructure.ssd"]))
    _, observer, index, vr = libcosim_run(ssp, step, 20.0)
    assert set(index) == set(COMPONENTS)
    (c, epsilon, v_max) = observer.last_real_values(
        index["EscController"], [vr["EscController"][k] for k in ("law.c", "law.epsilon", "robot.v_max")]
    )
    assert (c, epsilon, v_max) == (0.5, 0.001, 0.0), "the table1 set is applied"
    x, y = observer.last_real_values(index["Unicycle"], [vr["Unicycle"]["x"], vr["Unicycle"]["y"]])
    distance = ((x - TARGET[0]) ** 2 + (y - TARGET[1]) ** 2) ** 0.5
    assert distance < 0.01, f"robot at ({x}, {y}), {distance} m from the target"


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


def test_libcosim_takes_the_step_from_the_packages_annotation(ssp, archive):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.ERROR)
    execution = CosimExecution.from_ssp_file(str(ssp))
    assert execution.step(3)
    step = default_step(ET.fromstring(archive["SystemStructure.ssd"]))
    assert execution.status().current_time == 3 * int(round(step * 1e9))


def test_fmpy_simulate_ssp_runs_the_package_given_the_set(ssp, archive, tmp_path_factory):
    """fmpy's simulate_ssp applies neither the SSD's bindings nor its default experiment: it takes
    the set with component-qualified names and typed values (it would set a Boolean from the text
    "false" as true), the stop time and the step. Over 20 s it ends 7.5 mm from the source (about
    three minutes); one second shows the loop closed and heading for the source."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet, read_ssv

    table1 = read_ssv(str(ssp), resource="resources/table1.ssv")
    typed = {"Real": float, "Integer": int, "Boolean": lambda text: text == "true"}
    qualified = ParameterSet(name="table1")
    for name in COMPONENTS:
        md = model_description(archive, f"resources/{name}.fmu", tmp_path_factory)
        own = {v.name for v in md.modelVariables if v.causality == "parameter"}
        for p in (p for p in table1.parameters if p.name in own):
            q = Parameter(name=f"{name}.{p.name}")
            q.type, q.value = p.type, typed[p.type](p.value)
            qualified.parameters.append(q)
    step = default_step(ET.fromstring(archive["SystemStructure.ssd"]))
    result = simulate_ssp(str(ssp), stop_time=1.0, step_size=step, parameter_set=qualified)
    start = esc_scenario("table1")
    x0, y0 = start["robot.x0"], start["robot.y0"]
    distance = ((result["Unicycle.x"] - TARGET[0]) ** 2 + (result["Unicycle.y"] - TARGET[1]) ** 2) ** 0.5
    assert distance[0] == pytest.approx(((x0 - TARGET[0]) ** 2 + (y0 - TARGET[1]) ** 2) ** 0.5, abs=1e-3)
    assert distance[-1] < 0.6 * distance[0]
