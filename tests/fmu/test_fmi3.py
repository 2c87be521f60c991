"""FMI 3.0: the four co-simulation FMUs validate clean in fmpy, run the same numbers as `esc
simulate` and as their FMI 2.0 twins, use event mode and early return as the standard says,
round-trip their state, and after an error accept only what FMI 3.0 allows."""

from ctypes import c_bool, c_double, c_int, c_size_t, c_uint, byref
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from fmu_helpers import MODELS, ROOT, Unpacked, check_lifecycles_under_valgrind, esc_scenario, esc_simulate, start_values
from test_fmu_simulate import assert_same_rows

FMI3_DIR = ROOT / "target" / "fmu" / "fmi3"
ILLEGAL = "Illegal call sequence"
POSE_MODELS = ["Unicycle", "EscUnicycle"]


@pytest.fixture(scope="module")
def fmus3(fmus):
    paths = {m: FMI3_DIR / f"{m}.fmu" for m in MODELS}
    assert all(p.is_file() for p in paths.values()), "esc fmu build did not write target/fmu/fmi3/"
    return paths


@pytest.fixture(scope="module")
def unpacked3(fmus3):
    return {m: Unpacked(fmus3[m]) for m in MODELS}


class Slave3:
    """One FMI 3.0 instance driven call by call, its log messages collected."""

    def __init__(self, unpacked, name="fmi3", event_mode=False, early_return=False):
        self.md = unpacked.md
        self.variables = unpacked.variables
        self.messages = []

        def log(_env, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        self.fmu = FMU3Slave(
            guid=self.md.guid,
            unzipDirectory=unpacked.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate(loggingOn=True, eventModeUsed=event_mode, earlyReturnAllowed=early_return, logMessage=log)

    def vr(self, name):
        return self.variables[name].valueReference

    def set(self, **values):
        for name, x in values.items():
            v = self.variables[name]
            if v.type == "Float64":
                self.fmu.setFloat64([v.valueReference], [float(x)])
            elif v.type == "Boolean":
                self.fmu.setBoolean([v.valueReference], [bool(x)])
            elif v.type == "Enumeration":
                self.fmu.setInt64([v.valueReference], [int(x)])
            else:
                self.fmu.setInt32([v.valueReference], [int(x)])

    def get(self, *names):
        return self.fmu.getFloat64([self.vr(n) for n in names])

    def start(self, stop_time=None, **parameters):
        self.fmu.enterInitializationMode(startTime=0.0, stopTime=stop_time)
        self.set(**parameters)
        self.fmu.exitInitializationMode()

    def errors(self):
        return [m for status, c, m in self.messages if status == 3 and c == "logStatusError"]

    def free(self):
        self.fmu.freeInstance()


@pytest.mark.parametrize("model", MODELS)
def test_fmi3_fmus_validate_clean_with_the_fmi2_value_references(fmus, fmus3, model):
    assert validate_fmu(str(fmus3[model])) == []
    md3 = read_model_description(str(fmus3[model]), validate=True)
    md2 = read_model_description(str(fmus[model]))
    assert md3.fmiVersion == "3.0" and md3.coSimulation.modelIdentifier == model
    assert md3.guid != md2.guid
    refs2 = {v.name: v.valueReference for v in md2.modelVariables}
    refs3 = {v.name: v.valueReference for v in md3.modelVariables}
    clocks = [v.name for v in md3.modelVariables if v.type == "Clock"]
    assert clocks == (["tick"] if model == "EscController" else [])
    arrays = [v.name for v in md3.modelVariables if v.dimensions]
    assert arrays == (["pose"] if model in POSE_MODELS else [])
    assert {n: r for n, r in refs3.items() if n not in clocks + arrays} == refs2
    assert len(set(refs3.values())) == len(refs3)
    types = {v.name: v.type for v in md3.modelVariables}
    assert types["time"] == "Float64"
    expected = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "Enumeration": "Enumeration"}
    assert all(types[v.name] == expected[v.type] for v in md2.modelVariables)


def test_table1_in_fmi3_is_esc_simulate_and_the_fmi2_run_bit_for_bit(fmus, fmus3, tmp_path):
    cli = esc_simulate(tmp_path, "table1")
    fmi2 = simulate_fmu(str(fmus["EscUnicycle"]), output_interval=0.01)
    scalars = [n for n in fmi2.dtype.names if n != "time"]
    fmi3 = simulate_fmu(str(fmus3["EscUnicycle"]), output_interval=0.01, output=scalars)
    assert fmi3["time"][-1] == 100.0
    assert_same_rows(fmi3, cli)
    assert fmi3.tolist() == fmi2.tolist()
    assert np.hypot(fmi3["x"][-1] - 1.0, fmi3["y"][-1] + 2.0) < 1e-3


def test_sampled_table2_in_fmi3_reproduces_esc_simulate(fmus3, tmp_path):
    md = read_model_description(str(fmus3["EscUnicycle"]))
    cli = esc_simulate(tmp_path, "table2", "sim.t_end=100", "sim.output_interval=0.125")
    result = simulate_fmu(
        str(fmus3["EscUnicycle"]),
        stop_time=100.0,
        output_interval=0.125,
        start_values=start_values(md, esc_scenario("table2")),
    )
    assert_same_rows(result, cli)
    assert np.max(np.abs(result["v"])) <= 0.22


def test_enumerations_are_int64_and_checked(unpacked3):
    s = Slave3(unpacked3["EscUnicycle"], "enums")
    vr = s.vr("law.order")
    items = {i.name: int(i.value) for i in s.variables["law.order"].declaredType.items}
    s.fmu.setInt64([vr], [items["first"]])
    s.fmu.enterInitializationMode(startTime=0.0)
    assert s.fmu.getInt64([vr]) == [items["first"]]
    with pytest.raises(FMICallException):
        s.fmu.setInt64([vr], [2**40])
    assert any("out of range; nothing was set" in m for m in s.errors())
    s.free()


def test_a_value_reference_of_another_type_is_refused_by_name(unpacked3):
    s = Slave3(unpacked3["EscUnicycle"], "types")
    s.start()
    with pytest.raises(FMICallException):
        s.fmu.getInt32([s.vr("x")])
    assert any("is `x`, a Float64, not a Int32 variable" in m for m in s.errors())
    s.free()


def run_steps(slave, steps, h):
    t, out = 0.0, []
    for _ in range(steps):
        slave.fmu.doStep(t, h)
        t += h
        out.append(slave.get("x", "y", "theta"))
    return out


def test_event_mode_between_steps_changes_nothing_and_takes_tunable_gains(unpacked3):
    u = unpacked3["EscUnicycle"]
    plain = Slave3(u, "plain")
    plain.start(stop_time=10.0)
    expected = run_steps(plain, 50, 0.02)
    plain.free()

    s = Slave3(u, "events", event_mode=True)
    s.start(stop_time=10.0)
    f = s.fmu
    # Event Mode after initialisation: no step until fmi3EnterStepMode.
    with pytest.raises(FMICallException):
        f.doStep(0.0, 0.02)
    assert any(ILLEGAL in m and "EventMode" in m for m in s.errors())
    f.reset()
    s.start(stop_time=10.0)
    update = f.updateDiscreteStates()
    assert update == (False, False, False, False, False, 0.0)
    f.enterStepMode()
    got, t = [], 0.0
    for k in range(50):
        f.doStep(t, 0.02)
        t += 0.02
        got.append(s.get("x", "y", "theta"))
        if k % 10 == 9:
            f.enterEventMode()
            f.updateDiscreteStates()
            f.enterStepMode()
    assert got == expected
    # A tunable gain set in Event Mode acts from the next step on.
    f.enterEventMode()
    s.set(**{"law.c": 5.0})
    f.enterStepMode()
    f.doStep(t, 0.02)
    assert s.get("x", "y", "theta") != list(expected[-1])
    f.terminate()
    s.free()


def test_without_event_mode_fmi3_enter_event_mode_is_an_error(unpacked3):
    s = Slave3(unpacked3["Unicycle"], "no-events")
    s.start()
    with pytest.raises(FMICallException):
        s.fmu.enterEventMode()
    assert any("eventModeUsed = false" in m for m in s.errors())
    s.free()


@pytest.mark.parametrize("early", [True, False])
def test_a_divergence_returns_early_or_discards_and_asks_to_terminate(unpacked3, early):
    s = Slave3(unpacked3["EscUnicycle"], f"diverge-{early}", early_return=early)
    s.start(**{"sim.divergence_distance": 0.86})
    f = s.fmu
    if early:
        event, terminate, returned_early, last = f.doStep(0.0, 1.0)
        assert (event, terminate, returned_early) == (False, True, True)
    else:
        with pytest.raises(FMICallException) as e:
            f.doStep(0.0, 1.0)
        assert "status 2" in str(e.value)
        last = s.get("time")[0]
    assert 0.0 < last < 1.0 and s.get("time") == [last]
    x, y = s.get("x", "y")
    assert np.hypot(x - 1, y + 2) <= 0.86
    with pytest.raises(FMICallException):
        f.doStep(last, 0.01)
    assert any(ILLEGAL in m for m in s.errors())
    s.free()


def test_arrival_returns_early_at_the_first_grid_point_within_the_distance(unpacked3, tmp_path):
    """Table 1 closes from 0.85 m to 0.3 m within about a second. With arrival_distance = 0.3 the
    step returns early at the first integration grid point within 0.3 m: the first such row of
    `esc simulate` written at every grid point (1e-5 s), with the same pose."""
    s = Slave3(unpacked3["EscUnicycle"], "arrive", early_return=True)
    s.start(arrival_distance=0.3)
    t, h = 0.0, 0.01
    while t < 20.0:
        _, terminate, returned_early, last = s.fmu.doStep(t, h)
        if terminate:
            break
        t = round(t + h, 10)
    assert (terminate, returned_early) == (True, True), "the robot never arrived"
    assert any("arrived at t = " in m for _, _, m in s.messages)
    x, y = s.get("x", "y")
    s.free()
    cli = esc_simulate(tmp_path, "table1", f"sim.t_end={t + h}", "sim.output_interval=1e-5")
    within = np.flatnonzero(np.hypot(cli["x"] - 1, cli["y"] + 2) <= 0.3)
    first = within[0]
    assert t < cli["time"][first] <= t + h
    assert last == pytest.approx(cli["time"][first], abs=1e-12)
    assert (x, y) == pytest.approx((cli["x"][first], cli["y"][first]), abs=1e-9)


def test_arrival_with_an_external_objective_ends_at_a_control_period(unpacked3):
    """The sampled Table 2 loop fed J by the importer every 10 ms stops at the first control
    period whose move ends within 2 cm closer than its start."""
    md = unpacked3["EscUnicycle"].md
    parameters = start_values(md, esc_scenario("table2"))
    start = np.hypot(parameters["robot.x0"] - 1, parameters["robot.y0"] + 2)
    within = start - 0.02
    s = Slave3(unpacked3["EscUnicycle"], "arrive-external", early_return=True)
    s.start(arrival_distance=within, use_external_objective=True, **parameters)
    t, h, period = 0.0, 0.01, 1.0 / parameters["control.rate_hz"]
    while t < 200.0:
        x, y = s.get("x", "y")
        s.set(J_external=(x - 1) ** 4 + (y + 2) ** 4)
        _, terminate, returned_early, last = s.fmu.doStep(t, h)
        if terminate:
            break
        t = round(t + h, 10)
    assert (terminate, returned_early) == (True, True), "the robot never arrived"
    x, y = s.get("x", "y")
    assert np.hypot(x - 1, y + 2) <= within
    assert t < last <= t + h and abs(last / period - round(last / period)) < 1e-6
    assert any("arrived at t = " in m for _, _, m in s.messages)
    s.free()


def test_a_negative_arrival_distance_is_refused_by_name(unpacked3):
    s = Slave3(unpacked3["EscUnicycle"], "arrival-bad")
    s.fmu.enterInitializationMode(startTime=0.0)
    s.set(arrival_distance=-1.0)
    with pytest.raises(FMICallException):
        s.fmu.exitInitializationMode()
    assert any("`arrival_distance` = -1" in m for m in s.errors()), s.errors()
    s.free()


def test_an_undisturbed_step_reports_no_early_return(unpacked3):
    s = Slave3(unpacked3["EscUnicycle"], "whole", early_return=True)
    s.start()
    assert s.fmu.doStep(0.0, 0.5) == (False, False, False, 0.5)
    s.free()


@pytest.mark.parametrize("model", MODELS)
def test_fmu_state_round_trips_in_memory_and_serialised(unpacked3, model):
    s = Slave3(unpacked3[model], f"state-{model}")
    s.start(stop_time=10.0)
    f = s.fmu
    floats = [v for v in s.md.modelVariables if v.type == "Float64"]
    reals = [v.valueReference for v in floats]
    n = sum(int(np.prod(v.shape)) if v.shape else 1 for v in floats)
    f.doStep(0.0, 0.25)
    state = f.getFMUState()
    blob = f.serializeFMUState(state)
    f.doStep(0.25, 0.25)
    after = f.getFloat64(reals, n)
    f.setFMUState(state)
    f.doStep(0.25, 0.25)
    assert f.getFloat64(reals, n) == after
    restored = f.deserializeFMUState(blob)
    f.setFMUState(restored)
    f.doStep(0.25, 0.25)
    assert f.getFloat64(reals, n) == after
    corrupt = bytes(blob[:-3]) + b"xyz"
    with pytest.raises(FMICallException):
        f.deserializeFMUState(corrupt)
    f.freeFMUState(state)
    f.freeFMUState(restored)
    s.free()


@pytest.mark.parametrize("model", MODELS)
def test_after_an_error_only_diagnosis_reset_set_state_and_free_are_legal(unpacked3, model):
    s = Slave3(unpacked3[model], f"error-{model}")
    s.start(stop_time=10.0)
    f, c, dll = s.fmu, s.fmu.component, s.fmu.dll
    f.doStep(0.0, 0.01)
    before = f.getFMUState()
    flags = [c_bool() for _ in range(3)]
    last = c_double()
    step = lambda t, h: dll.fmi3DoStep(c, c_double(t), c_double(h), c_bool(True), *map(byref, flags), byref(last))
    assert step(0.01, -0.01) == 3
    vr = (c_uint * 1)(s.vr("time"))
    value = (c_double * 1)(0.0)
    count = len(s.errors())
    forbidden = {
        "fmi3DoStep": lambda: step(0.01, 0.01),
        "fmi3Terminate": lambda: dll.fmi3Terminate(c),
        "fmi3EnterInitializationMode": lambda: dll.fmi3EnterInitializationMode(
            c, c_bool(False), c_double(0), c_double(0), c_bool(False), c_double(0)
        ),
        "fmi3ExitInitializationMode": lambda: dll.fmi3ExitInitializationMode(c),
        "fmi3EnterEventMode": lambda: dll.fmi3EnterEventMode(c),
        "fmi3EnterStepMode": lambda: dll.fmi3EnterStepMode(c),
        "fmi3SetFloat64": lambda: dll.fmi3SetFloat64(c, vr, c_size_t(1), value, c_size_t(1)),
    }
    for name, call in forbidden.items():
        assert call() == 3, name
    new = s.errors()[count:]
    for name in forbidden:
        assert any(m.startswith(name) and "not allowed in state Error" in m for m in new), (name, new)
    assert dll.fmi3GetFloat64(c, vr, c_size_t(1), value, c_size_t(1)) == 0 and value[0] == 0.01
    assert dll.fmi3SetDebugLogging(c, c_bool(True), c_size_t(0), None) == 0
    f.setFMUState(before)
    f.doStep(0.01, 0.01)
    assert step(0.5, 0.01) == 3
    f.reset()
    s.start(stop_time=10.0)
    f.doStep(0.0, 0.01)
    f.terminate()
    f.freeFMUState(before)
    s.free()


def test_instantiation_refuses_a_wrong_token_and_other_interfaces(unpacked3):
    u = unpacked3["Objective"]
    fmu = FMU3Slave(guid="{01234567-89ab-cdef-0123-456789abcdef}", unzipDirectory=u.dir,
                    modelIdentifier="Objective", instanceName="wrong")
    messages = []
    with pytest.raises(Exception):
        fmu.instantiate(logMessage=lambda _e, st, cat, msg: messages.append(msg.decode()))
    assert any("is not that of any model" in m for m in messages), messages
    from fmpy.fmi3 import fmi3LogMessageCallback

    callback = fmi3LogMessageCallback(lambda _e, st, cat, msg: messages.append(msg.decode()))
    token = u.md.guid.encode()
    assert fmu.fmi3InstantiateModelExchange(b"me", token, None, False, False, None, callback) is None
    assert any(m.startswith("fmi3InstantiateModelExchange: not supported") for m in messages), messages
    fmu.freeLibrary()


def test_every_fmi3_function_of_the_standard_is_exported(unpacked3):
    """fmpy binds every function of the FMI 3.0 headers (75): each must be in the library."""
    from fmpy.fmi3 import _FMU3

    standard = [name for name in dir(_FMU3) if name.startswith("fmi3")]
    u = unpacked3["Unicycle"]
    fmu = FMU3Slave(guid=u.md.guid, unzipDirectory=u.dir, modelIdentifier="Unicycle", instanceName="symbols")
    missing = [name for name in standard if not hasattr(fmu.dll, name)]
    fmu.freeLibrary()
    assert len(standard) == 75 and missing == []


@pytest.mark.parametrize("model", POSE_MODELS)
def test_the_pose_array_is_the_scalar_pose_in_fmpy(fmus3, model):
    md = read_model_description(str(fmus3[model]))
    pose = next(v for v in md.modelVariables if v.name == "pose")
    assert (pose.type, pose.causality, pose.shape) == ("Float64", "output", (3,))
    # After every variable of the release that introduced it (so its reference stays); only the
    # rest outputs, added later, come after it.
    later = {"source_x", "source_y", "source_radius", "at_rest", "source_known", "lost", "law.rest_item", "objective.motion_item", "law.rest_resolution"}
    earlier = [v.valueReference for v in md.modelVariables if v.name != "pose" and v.name not in later]
    assert pose.valueReference > max(earlier)
    assert all(v.valueReference > pose.valueReference for v in md.modelVariables if v.name in later)
    inputs = {"v": 0.3, "omega": 0.5} if model == "Unicycle" else {}
    result = simulate_fmu(
        str(fmus3[model]),
        stop_time=5.0,
        output_interval=0.01,
        start_values=inputs,
        output=["x", "y", "theta", "pose"],
    )
    assert result["pose"].shape == (len(result), 3)
    assert np.array_equal(result["pose"], np.column_stack([result["x"], result["y"], result["theta"]]))
    assert np.ptp(result["x"]) > 0.1 and np.ptp(result["theta"]) > 0.1


def test_the_pose_array_reads_with_scalars_and_is_checked(unpacked3):
    s = Slave3(unpacked3["Unicycle"], "pose")
    s.start(v=0.2, omega=0.4)
    s.fmu.doStep(0.0, 1.0)
    pose, v = s.vr("pose"), s.vr("v")
    assert s.fmu.getFloat64([pose], nValues=3) == s.get("x", "y", "theta")
    assert s.fmu.getFloat64([v, pose, v], nValues=5) == s.get("v", "x", "y", "theta", "v")
    with pytest.raises(FMICallException):
        s.fmu.getFloat64([pose], nValues=1)
    assert any("nValues = 1 but the value references hold 3 values" in m for m in s.errors())
    s.free()
    s = Slave3(unpacked3["Unicycle"], "pose-set")
    s.start()
    n = c_size_t(7)
    assert s.fmu.dll.fmi3GetNumberOfVariableDependencies(s.fmu.component, c_uint(pose), byref(n)) == 0
    assert n.value == 0
    with pytest.raises(FMICallException):
        s.fmu.setFloat64([pose], [1.0, 2.0, 3.0])
    assert any("`x`" in m and "not settable" in m for m in s.errors()), s.errors()
    s.free()


def test_dependencies_name_the_inputs_of_each_output(unpacked3):
    s = Slave3(unpacked3["EscController"], "deps")
    s.start()
    f, c, dll = s.fmu, s.fmu.component, s.fmu.dll
    for output in s.md.outputs:
        vr = output.variable.valueReference
        n = c_size_t()
        assert dll.fmi3GetNumberOfVariableDependencies(c, c_uint(vr), byref(n)) == 0
        expected = sorted(d.valueReference for d in (output.dependencies or []))
        assert n.value == len(expected)
        if n.value:
            independents = (c_uint * n.value)()
            kinds = (c_int * n.value)()
            own, their = (c_size_t * n.value)(), (c_size_t * n.value)()
            assert dll.fmi3GetVariableDependencies(c, c_uint(vr), own, independents, their, kinds, n) == 0
            assert sorted(independents) == expected and set(kinds) == {5}
    s.free()


def test_eight_fmi3_instances_in_eight_threads_match_one(unpacked3):
    import threading

    def one(i, results):
        s = Slave3(unpacked3["EscUnicycle"], f"thread3-{i}", event_mode=i % 2 == 1)
        s.start(stop_time=3.0, **{"robot.x0": 1.6 + 0.05 * i})
        if i % 2 == 1:
            s.fmu.enterStepMode()
        results[i] = run_steps(s, 100, 0.01)
        s.free()

    sequential, parallel = {}, {}
    for i in range(8):
        one(i, sequential)
    threads = [threading.Thread(target=one, args=(i, parallel)) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert parallel == sequential
    assert len({tuple(r[-1]) for r in sequential.values()}) == 8


def test_valgrind_finds_no_error_over_1000_fmi3_lifecycles(tmp_path, unpacked3):
    check_lifecycles_under_valgrind(tmp_path, unpacked3, "tests/fmu/lifecycle3.c", "Float64", "x86_64-linux")


def clocked_controller(unpacked3, parameters, name="clocked"):
    s = Slave3(unpacked3["EscController"], name, event_mode=True)
    s.start(**parameters)
    tick = next(v.valueReference for v in s.md.modelVariables if v.type == "Clock")
    return s, tick


def interval_of(slave, tick):
    intervals, qualifiers = (c_double * 1)(), (c_int * 1)()
    slave.fmu.getIntervalDecimal((c_uint * 1)(tick), intervals, qualifiers)
    return intervals[0], qualifiers[0]


def test_the_clock_ticks_the_controller_as_fmi2_samples_it_at_each_step(unpacked, unpacked3):
    """EscController + Unicycle + Objective: FMI 3.0 with the controller ticked by its clock
    in Event Mode (interval 1/control.rate_hz, as the FMU reports it) against the FMI 2.0
    coupling of tests/fmu/test_fmu_cosimulation.py, which samples at each communication point:
    the same poses, bit for bit; tests/fmu/test_fmu_cosimulation.py shows that coupling is the
    core's sampled loop."""
    from test_fmu_cosimulation import Coupling

    scenario = esc_scenario("table2")
    parameters = start_values(unpacked["EscController"].md, scenario)
    assert parameters["control.rate_hz"] == scenario["control.rate_hz"]
    robot = {k: scenario[k] for k in ("robot.x0", "robot.y0", "robot.theta0")}
    fmi2 = Coupling(unpacked, parameters, robot, {})
    controller, tick = clocked_controller(unpacked3, parameters)
    period = 1.0 / scenario["control.rate_hz"]
    assert interval_of(controller, tick) == (period, 2)  # fmi3IntervalChanged
    assert interval_of(controller, tick) == (period, 1)  # then fmi3IntervalUnchanged
    robot3, field3 = Slave3(unpacked3["Unicycle"], "robot3"), Slave3(unpacked3["Objective"], "field3")
    robot3.start(**robot)
    field3.start()
    t = 0.0
    for k in range(500):
        x, y = robot3.get("x", "y")
        field3.set(x=x, y=y)
        (j,) = field3.get("J")
        controller.set(J=j)
        controller.fmu.setClock([tick], [True])
        controller.fmu.updateDiscreteStates()
        assert controller.fmu.getClock([tick]) == [False]
        v, omega = controller.get("v", "omega")
        controller.fmu.enterStepMode()
        robot3.set(v=v, omega=omega)
        dt = (k + 1) * period - t
        for s in (controller, robot3, field3):
            s.fmu.doStep(t, dt)
        controller.fmu.enterEventMode()
        fmi2.step(t, dt)
        assert robot3.get("x", "y") == fmi2.pose(), k
        t += dt
    assert np.hypot(*np.subtract(fmi2.pose(), (1.0, -2.0))) < np.hypot(robot["robot.x0"] - 1, robot["robot.y0"] + 2)
    for s in (controller, robot3, field3):
        s.free()
    fmi2.free()


def test_clocked_outputs_hold_between_ticks_and_the_clock_is_set_only_in_event_mode(unpacked, unpacked3):
    parameters = start_values(unpacked["EscController"].md, esc_scenario("table2"))
    s, tick = clocked_controller(unpacked3, parameters, "hold")
    f = s.fmu
    assert s.get("v", "omega") == [0.0, 0.0]  # no tick yet: no command
    s.set(J=3.0)
    f.setClock([tick], [True])
    f.updateDiscreteStates()
    held = s.get("v", "omega", "h")
    assert held[0] != 0.0
    f.enterStepMode()
    t = 0.0
    for _ in range(4):
        s.set(J=t + 7.0)  # inputs change, no tick: the outputs hold
        f.doStep(t, 0.0025)
        t += 0.0025
        assert s.get("v", "omega", "h") == held
    with pytest.raises(FMICallException):
        f.setClock([tick], [True])
    assert any(ILLEGAL in m and "StepComplete" in m for m in s.errors())
    s.free()
    plain = Slave3(unpacked3["EscController"], "unclocked")
    plain.start(**parameters)
    c, dll = plain.fmu.component, plain.fmu.dll
    assert dll.fmi3SetIntervalDecimal(c, (c_uint * 1)(tick), c_size_t(1), (c_double * 1)(0.1)) == 3
    assert any("intervalVariability" in m for m in plain.errors())
    plain.free()


def test_terminals_group_the_robots_signals_and_match_the_schema(unpacked3):
    """terminalsAndIcons.xml validates against fmpy's FMI 3.0 schema; each terminal names
    variables of its FMU, all inputs or all outputs; a controller's command plugs into the
    robot's, the robot's position into the field's, the field's measurement into the
    controller's."""
    from lxml import etree

    schema_dir = Path(fmpy.__file__).parent / "schema" / "fmi3"
    schema = etree.XMLSchema(etree.parse(str(schema_dir / "fmi3TerminalsAndIcons.xsd")))
    terminals = {}
    for model, u in unpacked3.items():
        doc = etree.parse(str(Path(u.dir) / "terminalsAndIcons" / "terminalsAndIcons.xml"))
        schema.assertValid(doc)
        for t in doc.iter("Terminal"):
            members = [m.get("variableName") for m in t.iter("TerminalMemberVariable")]
            assert [m.get("memberName") for m in t.iter("TerminalMemberVariable")] == members
            causalities = {u.variables[m].causality for m in members}
            assert len(causalities) == 1, (model, t.get("name"))
            terminals[(model, t.get("name"))] = (causalities.pop(), members, t.get("terminalKind"))
    for source, sink, name in [("EscController", "Unicycle", "command"), ("Unicycle", "Objective", "position"),
                               ("Objective", "EscController", "measurement")]:
        out, inp = terminals[(source, name)], terminals[(sink, name)]
        assert out[0] == "output" and inp[0] == "input" and out[1:] == inp[1:], (source, sink, name)
    assert terminals[("EscUnicycle", "pose")] == ("output", ["x", "y", "theta"], "esc.Pose")
