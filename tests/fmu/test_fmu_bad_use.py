"""Acceptance 5: every illegal call sequence, a wrong GUID, a wrong communication point, a bad
step size, a NaN input and an unknown log category return fmi2Error and log the reason under
logStatusError; a rejected call changes no value and puts the instance into the Error state of
FMI 2.0 §2.1.3, which only fmi2Reset, fmi2SetFMUstate and fmi2FreeInstance leave; nothing
crashes; valgrind finds no error and no definitely lost bytes over 1000 instantiate/step/free
cycles of a C importer."""

from ctypes import byref, c_double, c_int, c_uint

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2Terminated, fmi2LastSuccessfulTime

from fmu_helpers import MESSAGES, MODELS, ROOT, Slave, check_lifecycles_under_valgrind, logging_callbacks

ILLEGAL = "Illegal call sequence"


def rejected(slave, call, *args, reason=ILLEGAL, restore=True):
    """`call` returns fmi2Error and logs `reason` under logStatusError; the instance is then in
    the Error state, and (with `restore`) fmi2SetFMUstate to a state got before brings it back."""
    f = slave.fmu
    before = f.getFMUstate() if restore else None
    count = len(slave.errors())
    with pytest.raises(FMICallException) as e:
        call(*args)
    assert "status 3" in str(e.value)
    new = slave.errors()[count:]
    assert any(reason in m for m in new), f"{reason!r} not in {new}"
    assert in_error_state(slave)
    if restore:
        f.setFMUstate(before)
        f.freeFMUstate(before)


def in_error_state(slave):
    """fmi2CancelStep is never legal here; its rejection names the state (and, like any
    rejection, leaves the instance in the Error state)."""
    count = len(slave.errors())
    assert slave.fmu.dll.fmi2CancelStep(slave.fmu.component) == 3
    return "not allowed in state Error" in slave.errors()[count]


def fresh(unpacked, model="EscUnicycle", name="bad"):
    return Slave(unpacked[model], name)


def test_illegal_call_sequences(unpacked):
    s = fresh(unpacked)
    f = s.fmu
    # Instantiated
    rejected(s, f.doStep, 0.0, 0.01)
    rejected(s, f.exitInitializationMode)
    rejected(s, f.terminate)
    rejected(s, f.getReal, [s.vr("x")])
    rejected(s, f.getRealStatus, fmi2LastSuccessfulTime)
    f.setupExperiment(startTime=0.0, stopTime=1.0)
    f.enterInitializationMode()
    # InitializationMode
    rejected(s, f.enterInitializationMode)
    rejected(s, f.setupExperiment, None, 0.0, None)
    rejected(s, f.doStep, 0.0, 0.01)
    rejected(s, f.terminate)
    f.exitInitializationMode()
    # StepComplete
    rejected(s, f.exitInitializationMode)
    rejected(s, f.enterInitializationMode)
    rejected(s, f.setupExperiment, None, 0.0, None)
    rejected(s, f.fmi2CancelStep, f.component)
    f.doStep(0.0, 0.01)
    f.terminate()
    # Terminated
    rejected(s, f.doStep, 0.01, 0.01)
    rejected(s, f.terminate)
    rejected(s, f.setReal, [s.vr("J_external")], [1.0])
    rejected(s, f.exitInitializationMode)
    assert f.getReal([s.vr("time")]) == [0.01]
    f.reset()
    # Instantiated again: the instance is usable
    s.start(stop_time=1.0)
    f.doStep(0.0, 0.5)
    s.free()


def test_step_arguments_are_checked_and_leave_the_instance_usable(unpacked):
    s = fresh(unpacked)
    s.start(stop_time=1.0)
    f = s.fmu
    f.doStep(0.0, 0.01)
    rejected(s, f.doStep, 0.5, 0.01, reason="currentCommunicationPoint = 0.5")
    rejected(s, f.doStep, 0.0, 0.01, reason="currentCommunicationPoint = 0")
    rejected(s, f.doStep, 0.01, -0.01, reason="communicationStepSize = -0.01")
    rejected(s, f.doStep, 0.01, 0.0, reason="communicationStepSize = 0")
    rejected(s, f.doStep, 0.01, float("nan"), reason="communicationStepSize = NaN")
    rejected(s, f.doStep, 0.01, 2.0, reason="past the stop time")
    f.doStep(0.01, 0.99)
    assert f.getReal([s.vr("time")]) == [1.0]
    s.free()


def test_values_are_checked_and_a_rejected_set_writes_nothing(unpacked):
    s = fresh(unpacked)
    f = s.fmu
    vr_j, vr_eps = s.vr("J_external"), s.vr("law.epsilon")
    rejected(s, f.setReal, [vr_j, vr_eps], [5.0, float("nan")], reason="`law.epsilon` = NaN: not a finite number")
    rejected(s, f.setReal, [vr_j], [float("inf")], reason="not a finite number")
    rejected(s, f.setReal, [s.vr("x")], [1.0], reason="`x` is not settable")
    rejected(s, f.setReal, [999], [1.0], reason="no Real variable has value reference 999")
    rejected(s, f.setInteger, [s.vr("law.order")], [7], reason="not an item of LawOrder")
    rejected(s, f.setBoolean, [s.vr("law.a")], [True], reason="no Boolean variable")
    s.start()
    assert f.getReal([vr_j, vr_eps]) == [0.0, 0.001]
    rejected(s, f.setReal, [vr_eps], [0.002], reason="`law.epsilon` is a fixed parameter")
    rejected(s, f.setReal, [s.vr("law.a")], [-1.0], reason="`law.a` = -1: must be a finite number > 0")
    rejected(s, f.setReal, [vr_j], [float("nan")], reason="not a finite number", restore=False)
    assert f.getReal([vr_j, vr_eps, s.vr("law.a")]) == [0.0, 0.001, 0.5]
    f.reset()
    s.start()
    f.setReal([s.vr("law.a")], [0.25])
    f.doStep(0.0, 0.01)
    s.free()


def test_invalid_parameters_are_named_at_exit_of_initialization(unpacked):
    s = fresh(unpacked)
    f = s.fmu
    f.setupExperiment(startTime=0.0)
    f.setReal([s.vr("law.epsilon")], [-1.0])
    f.enterInitializationMode()
    rejected(s, f.exitInitializationMode, reason="`law.epsilon` = -1", restore=False)
    rejected(s, f.getReal, [s.vr("x")], reason="`law.epsilon` = -1", restore=False)
    rejected(s, f.setReal, [s.vr("law.epsilon")], [0.001], restore=False)
    # The way out: reset, and set the parameters again.
    f.reset()
    f.setupExperiment(startTime=0.0)
    f.setReal([s.vr("law.epsilon")], [0.001])
    f.enterInitializationMode()
    assert f.getReal([s.vr("v")])[0] == pytest.approx(705.724, abs=1e-3)
    f.exitInitializationMode()
    f.doStep(0.0, 0.01)
    s.free()


def test_log_categories(unpacked):
    s = fresh(unpacked)
    f = s.fmu
    rejected(s, f.setDebugLogging, True, ["logEvents", "%s%n%x"], reason="unknown log category `%s%n%x`")
    f.setDebugLogging(True, ["logEvents", "logStatusWarning", "logStatusError", "logAll"])
    f.setDebugLogging(False, [])
    count = len(s.messages)
    with pytest.raises(FMICallException):
        f.doStep(0.0, 0.01)
    assert len(s.messages) == count
    f.reset()
    f.setDebugLogging(True, ["logStatusError"])
    rejected(s, f.doStep, 0.0, 0.01)
    f.setupExperiment(startTime=0.0)
    assert not any(c == "logEvents" for _, c, _ in s.messages[count:])
    s.free()


def test_divergence_ends_the_step_with_discard_and_the_last_successful_time(fmus, unpacked):
    s = fresh(unpacked)
    s.start(**{"sim.divergence_distance": 0.86})
    f = s.fmu
    with pytest.raises(FMICallException) as e:
        f.doStep(0.0, 1.0)
    assert "status 2" in str(e.value)
    assert f.getBooleanStatus(fmi2Terminated)
    stopped = f.getRealStatus(fmi2LastSuccessfulTime)
    assert 0.0 < stopped < 1.0
    x, y = s.get("x", "y")
    assert np.isfinite([x, y]).all() and np.hypot(x - 1, y + 2) <= 0.86
    rejected(s, f.doStep, stopped, 0.01)
    f.terminate()
    s.free()
    result = simulate_fmu(str(fmus["EscUnicycle"]), stop_time=10.0, output_interval=0.01,
                          start_values={"sim.divergence_distance": 0.86})
    assert result["time"][-1] == stopped


def test_arrival_ends_the_step_with_discard_and_terminated(unpacked):
    s = fresh(unpacked)
    s.start(arrival_distance=0.3)
    f, t = s.fmu, 0.0
    while t < 20.0:
        try:
            f.doStep(t, 0.5)
        except FMICallException as e:
            assert "status 2" in str(e)
            break
        t += 0.5
    assert f.getBooleanStatus(fmi2Terminated)
    stopped = f.getRealStatus(fmi2LastSuccessfulTime)
    assert t < stopped <= t + 0.5
    x, y = s.get("x", "y")
    assert np.hypot(x - 1, y + 2) <= 0.3
    rejected(s, f.doStep, stopped, 0.01)
    f.terminate()
    s.free()


@pytest.mark.parametrize("model", MODELS)
def test_instantiate_returns_null_on_wrong_arguments(unpacked, model):
    u = unpacked[model]
    fmu = FMU2Slave(guid=u.md.guid, unzipDirectory=u.dir, modelIdentifier=model, instanceName="x")
    callbacks = logging_callbacks()
    guid = u.md.guid.encode()
    for name, kind, g, reason in [
        (b"wrong-guid", 1, b"{01234567-89ab-cdef-0123-456789abcdef}", "is not that of any model"),
        (b"", 1, guid, "instance name is missing or empty"),
        (b"model-exchange", 0, guid, "model exchange is not supported"),
        (b"kind-7", 7, guid, "fmuType 7 is not supported"),
    ]:
        MESSAGES.pop(name.decode(), None)
        assert fmu.fmi2Instantiate(name, kind, g, b"file:///", byref(callbacks), 0, 0) is None
        assert any(reason in m for _, c, m in MESSAGES[name.decode()] if c == "logStatusError"), name
    assert fmu.fmi2Instantiate(b"no-callbacks", 1, guid, b"file:///", None, 0, 0) is None
    assert fmu.fmi2Instantiate(b"no-logger", 1, guid, b"file:///", byref(fmi2CallbackFunctions()), 0, 0) is None
    assert fmu.fmi2Instantiate(b"no-guid", 1, None, b"file:///", byref(callbacks), 0, 0) is None


@pytest.mark.parametrize("model", MODELS)
def test_after_an_error_only_diagnosis_reset_set_state_and_free_are_legal(unpacked, model):
    """FMI 2.0 §2.1.3, through the raw C functions: after fmi2DoStep(t, -0.01) returns fmi2Error,
    every call that would continue the simulation returns fmi2Error with a logged reason; the get
    functions, the FMU-state functions and fmi2SetDebugLogging still work; fmi2SetFMUstate to a
    state got before the error, or fmi2Reset, makes the instance usable again."""
    s = fresh(unpacked, model, f"error-{model}")
    s.start(stop_time=10.0)
    f, c, dll = s.fmu, s.fmu.component, s.fmu.dll
    f.doStep(0.0, 0.01)
    before = f.getFMUstate()
    assert dll.fmi2DoStep(c, 0.01, -0.01, 1) == 3
    reals = [v for v in s.md.modelVariables if v.type == "Real"]
    vr = (c_uint * 1)(reals[-1].valueReference)
    value = (c_double * 1)(0.0)
    count = len(s.errors())
    forbidden = {
        "fmi2DoStep": lambda: dll.fmi2DoStep(c, 0.01, 0.01, 1),
        "fmi2Terminate": lambda: dll.fmi2Terminate(c),
        "fmi2SetupExperiment": lambda: dll.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
        "fmi2EnterInitializationMode": lambda: dll.fmi2EnterInitializationMode(c),
        "fmi2ExitInitializationMode": lambda: dll.fmi2ExitInitializationMode(c),
        "fmi2SetReal": lambda: dll.fmi2SetReal(c, vr, 1, value),
        "fmi2SetRealInputDerivatives": lambda: dll.fmi2SetRealInputDerivatives(
            c, vr, 1, (c_int * 1)(1), value
        ),
        "fmi2CancelStep": lambda: dll.fmi2CancelStep(c),
    }
    for name, call in forbidden.items():
        assert call() == 3, name
    new = s.errors()[count:]
    for name in forbidden:
        assert any(m.startswith(name) and "not allowed in state Error" in m for m in new), (name, new)
    assert dll.fmi2GetReal(c, vr, 1, value) == 0
    terminated = (c_int * 1)(7)
    assert dll.fmi2GetBooleanStatus(c, fmi2Terminated, terminated) == 0
    assert dll.fmi2SetDebugLogging(c, 1, 0, None) == 0
    diagnosis = f.getFMUstate()
    f.freeFMUstate(diagnosis)
    # Out through fmi2SetFMUstate: the run continues from before the error.
    f.setFMUstate(before)
    f.doStep(0.01, 0.01)
    # Out through fmi2Reset.
    assert dll.fmi2DoStep(c, 0.5, 0.01, 1) == 3
    assert dll.fmi2Terminate(c) == 3
    f.reset()
    s.start(stop_time=10.0)
    f.doStep(0.0, 0.01)
    f.terminate()
    f.freeFMUstate(before)
    s.free()


def test_null_arguments_and_unsupported_functions_are_errors(unpacked):
    s = fresh(unpacked, "Unicycle")
    s.start()
    f = s.fmu
    c = f.component
    vr = (c_uint * 1)(s.vr("x"))
    assert f.dll.fmi2GetReal(c, None, 1, (c_double * 1)()) == 3
    assert f.dll.fmi2GetReal(c, vr, 1, None) == 3
    assert f.dll.fmi2GetReal(c, None, 0, None) == 0
    assert f.dll.fmi2GetReal(None, vr, 1, (c_double * 1)()) == 3
    assert f.dll.fmi2GetDirectionalDerivative(c, vr, 1, vr, 1, None, None) == 3
    assert f.dll.fmi2SetRealInputDerivatives(c, vr, 1, None, None) == 3
    assert f.dll.fmi2GetRealOutputDerivatives(c, vr, 1, None, None) == 3
    assert f.dll.fmi2GetString(c, vr, 1, None) == 3
    assert f.dll.fmi2GetStatus(c, 0, byref(c_int())) == 2
    assert f.dll.fmi2GetFMUstate(c, None) == 3
    assert f.dll.fmi2SetFMUstate(c, None) == 3
    f.dll.fmi2FreeInstance(None)
    s.free()


def test_valgrind_finds_no_error_over_1000_lifecycles(tmp_path, fmus, unpacked):
    check_lifecycles_under_valgrind(tmp_path, unpacked, "tests/fmu/lifecycle.c", "Real", "linux64")
