"""The co-simulation masters the SSP and compatibility tests compare on the closed loop
EscController -> Unicycle -> Objective: libcosim and Ecos, each run in a child process (both log
on the process's own output, and Ecos aborts the process that unloads a clocked FMI 3.0 FMU),
and a fixed-step master on fmpy's FMU classes, in this process.

Every master here steps as libcosim and Ecos do: all components step from the same time, then
every output goes to the inputs it feeds; before the first step the outputs after initialisation
do (fmpy's simulate_ssp starts every input at 0 instead: `exchange_at_start=False`)."""

import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

COMPONENTS = ("EscController", "Unicycle", "Objective")
SSD = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
POSE = ("x", "y", "theta")
RESULT = "importers.py result: "
# Ecos's identifier of a component's variable.
ECOS = "{}::{}"
# Ecos objects kept until the process ends: destroying a structure unloads its FMUs (see
# ecos_unload).
_KEEP = []


def loop_connections(ssp_path):
    """(start component, output, end component, input) of each connection EscLoop.ssp makes."""
    with zipfile.ZipFile(ssp_path) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    ends = ("startElement", "startConnector", "endElement", "endConnector")
    return [[c.get(e) for e in ends] for c in root.findall("ssd:System/ssd:Connections/ssd:Connection", SSD)]


def run_child(function, *args, timeout=600):
    """`function(*args)` of this module in a child Python: its JSON result (None when the child
    died first), everything the child wrote (the importers' logs) and its exit code."""
    run = subprocess.run(
        [sys.executable, str(Path(__file__).resolve()), function, json.dumps(args)],
        capture_output=True, text=True, timeout=timeout,
    )
    result = next((json.loads(line[len(RESULT):]) for line in run.stdout.splitlines() if line.startswith(RESULT)), None)
    return result, run.stdout + run.stderr, run.returncode


def steps_to(times, step):
    """The number of steps from each time of `times` (from 0) to the next."""
    counts = [int(round(t / step)) for t in times]
    return [b - a for a, b in zip([0] + counts, counts)]


def libcosim_ssp(path, step, times, probes):
    """libcosim runs the SSP (or a variant .ssd) with its default parameter set: the pose of
    Unicycle at each of `times` and the values of `probes` ("Component.variable", Real or
    Integer) at the end."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_ssp_file(path, int(round(step * 1e9)))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    index = {s.name.decode(): s.index for s in execution.slave_infos()}
    refs = {c: {v.name.decode(): v.reference for v in execution.slave_variables(i)} for c, i in index.items()}

    def values(names, kind="real"):
        get = observer.last_real_values if kind == "real" else observer.last_integer_values
        pairs = [n.split(".", 1) for n in names]
        return [get(index[c], [refs[c][v]])[0] for c, v in pairs]

    poses = []
    for t in times:
        assert execution.simulate_until(int(round(t * 1e9)))
        poses.append(values([f"Unicycle.{v}" for v in POSE]))
    return {"poses": poses, "real": values(probes["real"]), "integer": values(probes["integer"], "integer")}


def _ecos_run(sim, step, times, probes):
    poses = []
    for n in steps_to(times, step):
        sim.step(n)
        poses.append([sim.get_real(ECOS.format("Unicycle", v)) for v in POSE])
    real = [sim.get_real(ECOS.format(*n.split(".", 1))) for n in probes["real"]]
    integer = [sim.get_integer(ECOS.format(*n.split(".", 1))) for n in probes["integer"]]
    return {"poses": poses, "real": real, "integer": integer, "time": sim.get_time()}


def ecos_ssp(path, step, times, parameter_set, probes):
    """Ecos runs the SSP with the parameter set named `parameter_set` (Ecos applies a binding
    only when `init` names its set; None: its default run, the FMUs' start values), as
    libcosim_ssp."""
    from ecospy import EcosLib, EcosSimulation

    EcosLib.set_log_level("warn")
    sim = EcosSimulation(step_size=step, ssp_path=path)
    _KEEP.append(sim)
    assert sim.init() if parameter_set is None else sim.init(parameter_set=parameter_set)
    return _ecos_run(sim, step, times, probes)


def ecos_loop(fmu_dir, connections, step, times, parameters, probes):
    """Ecos runs the loop of the FMUs in `fmu_dir` coupled by hand (`connections` as
    loop_connections gives them), `parameters` ({"Component.variable": value}) as a parameter
    set, as libcosim_ssp."""
    from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure

    EcosLib.set_log_level("warn")
    structure = EcosSimulationStructure()
    for c in COMPONENTS:
        structure.add_model(c, str(Path(fmu_dir) / f"{c}.fmu"))
    for start, output, end, input_ in connections:
        structure.make_real_connection(ECOS.format(start, output), ECOS.format(end, input_))
    structure.add_parameter_set("set", {ECOS.format(*n.split(".", 1)): x for n, x in parameters.items()})
    sim = EcosSimulation(structure=structure, step_size=step)
    _KEEP.extend([structure, sim])
    assert sim.init(parameter_set="set")
    return _ecos_run(sim, step, times, probes)


def ecos_unload(fmu_path):
    """Ecos loads one FMU, instantiates it, and unloads it."""
    from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure

    EcosLib.set_log_level("err")
    structure = EcosSimulationStructure()
    structure.add_model("model", str(fmu_path))
    sim = EcosSimulation(structure=structure, step_size=0.01)
    sim.free()
    structure.free()
    return "unloaded"


class _Slave:
    """One FMI 2.0 or 3.0 co-simulation instance through fmpy, values set and got by name."""

    def __init__(self, name, path):
        from fmpy import extract, instantiate_fmu, read_model_description

        self.md = read_model_description(str(path))
        self.fmi3 = self.md.fmiVersion.startswith("3")
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.fmu = instantiate_fmu(extract(str(path)), self.md, fmi_type="CoSimulation")
        self.name = name

    def set(self, name, x):
        v = self.variables[name]
        if v.type in ("Real", "Float64"):
            (self.fmu.setFloat64 if self.fmi3 else self.fmu.setReal)([v.valueReference], [float(x)])
        elif v.type == "Boolean":
            self.fmu.setBoolean([v.valueReference], [bool(x)])
        else:
            (self.fmu.setInt32 if self.fmi3 else self.fmu.setInteger)([v.valueReference], [int(x)])

    def real(self, name):
        vr = [self.variables[name].valueReference]
        return (self.fmu.getFloat64 if self.fmi3 else self.fmu.getReal)(vr)[0]

    def enter_initialization(self):
        if self.fmi3:
            self.fmu.enterInitializationMode(startTime=0.0)
        else:
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()


def _exchange(slaves, connections, inputs):
    for start, output, end, input_ in connections:
        inputs[(end, input_)] = slaves[start].real(output)
    for (end, input_), x in inputs.items():
        slaves[end].set(input_, x)


def fmpy_loop(fmus, connections, step, times, parameters, exchange_at_start=True):
    """The loop of `fmus` ({component: .fmu path}) through fmpy, `connections` and `parameters`
    as ecos_loop's, stepped as Ecos does (the time a running sum of the step): the pose at each
    of `times`."""
    slaves = {c: _Slave(c, fmus[c]) for c in COMPONENTS}
    for s in slaves.values():
        s.enter_initialization()
    for name, x in parameters.items():
        component, variable = name.split(".", 1)
        slaves[component].set(variable, x)
    inputs = {(end, input_): 0.0 for _, _, end, input_ in connections}
    # With direct feedthrough Unicycle -> Objective -> EscController, three rounds settle.
    for _ in range(3 if exchange_at_start else 0):
        _exchange(slaves, connections, inputs)
    for s in slaves.values():
        s.fmu.exitInitializationMode()
    if exchange_at_start:
        _exchange(slaves, connections, inputs)
    else:
        for (end, input_), x in inputs.items():
            slaves[end].set(input_, x)
    t, poses = 0.0, []
    for n in steps_to(times, step):
        for _ in range(n):
            for s in slaves.values():
                s.fmu.doStep(t, step)
            _exchange(slaves, connections, inputs)
            t += step
        poses.append([slaves["Unicycle"].real(v) for v in POSE])
    for s in slaves.values():
        s.fmu.terminate()
        s.fmu.freeInstance()
    return {"poses": poses, "time": t}


def bound_parameters(ssp_path):
    """What SystemStructure.ssd binds to each component, as fmpy's read_ssd reads it and SSP
    applies it (later bindings over earlier): {"Component.variable": typed value}."""
    from fmpy.ssp.ssd import read_ssd

    typed = {"Real": float, "Integer": int, "Boolean": lambda text: text == "true"}
    out = {}
    for component in read_ssd(str(ssp_path), validate=True).system.elements:
        for binding in component.parameterBindings:
            for parameter_set in binding.parameterValues:
                for p in parameter_set.parameters:
                    out[f"{component.name}.{p.name}"] = typed[p.type](p.value)
    return out


if __name__ == "__main__":
    result = globals()[sys.argv[1]](*json.loads(sys.argv[2]))
    print(RESULT + json.dumps(result), flush=True)
    # Leave without unloading the FMUs (see ecos_unload): the result is out.
    os._exit(0)
