"""Acceptance 4: FMU state get/set and serialise/deserialise mid-run continue bit-identically,
a corrupt state is rejected, Reset then rerun repeats the run, and 8 instances in 8 threads give
the results of one."""

import gc
import threading

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2CallbackLoggerTYPE

from fmu_helpers import Slave

# The loop with a delay line and held noise (the most state there is), continuous and sampled.
TABLE2_SAMPLED = {"control.mode": 2, "control.rate_hz": 100.0, "robot.v_max": 0.22, "law.a": 0.01121,
                  "law.c": 10.0, "law.epsilon": 0.2992, "filter.enabled": True}
LOOP_CASES = {
    "continuous": {"measurement.delay": 0.05, "measurement.noise_variance": 0.01, "filter.enabled": True},
    "sampled": TABLE2_SAMPLED | {"measurement.delay": 0.05, "measurement.noise_variance": 1e-4},
    "external": TABLE2_SAMPLED | {"use_external_objective": True},
}
OUTPUTS = {"EscUnicycle": ("x", "y", "theta", "v", "J", "J_measured", "h"), "EscController": ("v", "omega", "h"),
           "Unicycle": ("x", "y", "theta"), "Objective": ("J",)}


def drive(slave, model, t):
    """Inputs that change with time, so that held inputs are part of what a state must carry."""
    if model == "EscController":
        slave.set(J=0.26 + 0.01 * t)
    elif model == "Unicycle":
        slave.set(v=0.2 - 0.01 * t, omega=1.4)
    elif model == "Objective":
        slave.set(x=1.6 - 0.01 * t, y=-1.4)
    elif "use_external_objective" in slave.parameters:
        slave.set(J_external=0.26 + 0.01 * t)


def run(slave, model, t0, t1, step=0.0137):
    """Uneven steps from t0 to t1; the outputs after each."""
    rows, t = [], t0
    while t < t1 - 1e-12:
        h = min(step, t1 - t)
        drive(slave, model, t)
        slave.fmu.doStep(t, h)
        t += h
        rows.append(slave.get(*OUTPUTS[model]))
    return rows


def started(unpacked, model, parameters, name="instance"):
    s = Slave(unpacked[model], name)
    s.parameters = parameters
    s.start(**parameters)
    return s


CASES = [("EscUnicycle", p) for p in LOOP_CASES.values()] + [(m, {}) for m in ("EscController", "Unicycle", "Objective")]
IDS = [f"EscUnicycle-{k}" for k in LOOP_CASES] + ["EscController", "Unicycle", "Objective"]


@pytest.mark.parametrize("model,parameters", CASES, ids=IDS)
def test_get_set_and_serialized_state_continue_bit_identically(unpacked, model, parameters):
    a = started(unpacked, model, parameters)
    run(a, model, 0.0, 0.5)
    state = a.fmu.getFMUstate()
    serialized = a.fmu.serializeFMUstate(state)
    reference = run(a, model, 0.5, 1.0)

    a.fmu.setFMUstate(state)
    assert run(a, model, 0.5, 1.0) == reference
    a.fmu.freeFMUstate(state)

    b = started(unpacked, model, parameters, "restored")
    restored = b.fmu.deSerializeFMUstate(serialized)
    b.fmu.setFMUstate(restored)
    b.fmu.freeFMUstate(restored)
    assert run(b, model, 0.5, 1.0) == reference
    a.free()
    b.free()


@pytest.mark.parametrize("model", OUTPUTS)
def test_corrupt_serialized_state_is_rejected(unpacked, model):
    a = started(unpacked, model, {})
    run(a, model, 0.0, 0.1)
    state = a.fmu.getFMUstate()
    serialized = bytearray(a.fmu.serializeFMUstate(state))
    before = a.get(*OUTPUTS[model])
    for corrupt in (serialized[:10], serialized[:-1] + bytes([serialized[-1] ^ 1]), b"nonsense" * 4):
        with pytest.raises(FMICallException):
            a.fmu.deSerializeFMUstate(bytes(corrupt))
        assert "rejected" in a.errors()[-1]
    other = started(unpacked, "Objective" if model != "Objective" else "Unicycle", {}, "other")
    foreign = other.fmu.serializeFMUstate(other.fmu.getFMUstate())
    with pytest.raises(FMICallException):
        a.fmu.deSerializeFMUstate(foreign)
    assert "another" in a.errors()[-1] or "GUID" in a.errors()[-1]
    assert a.get(*OUTPUTS[model]) == before
    a.fmu.freeFMUstate(state)
    a.free()
    other.free()


@pytest.mark.parametrize("model,parameters", CASES, ids=IDS)
def test_reset_then_rerun_repeats_the_run(unpacked, model, parameters):
    a = started(unpacked, model, parameters)
    first = run(a, model, 0.0, 0.6)
    a.fmu.terminate()
    a.fmu.reset()
    a.start(**parameters)
    assert run(a, model, 0.0, 0.6) == first
    a.free()


def test_tunable_gains_change_between_steps_and_states_keep_them(unpacked):
    a = started(unpacked, "EscUnicycle", {})
    run(a, "EscUnicycle", 0.0, 0.2)
    state = a.fmu.getFMUstate()
    a.set(**{"law.a": 0.25})
    tuned = run(a, "EscUnicycle", 0.2, 0.4)
    a.fmu.setFMUstate(state)
    assert run(a, "EscUnicycle", 0.2, 0.4) != tuned
    a.fmu.setFMUstate(state)
    a.set(**{"law.a": 0.25})
    tuned_state = a.fmu.getFMUstate()
    a.fmu.setFMUstate(state)
    a.fmu.setFMUstate(tuned_state)
    a.fmu.freeFMUstate(tuned_state)
    assert run(a, "EscUnicycle", 0.2, 0.4) == tuned
    a.fmu.freeFMUstate(state)
    a.free()


def test_an_instance_logs_to_its_own_callback_after_a_later_one_is_collected(unpacked):
    """The crash of issue 21, made deterministic: a later instance's helper is freed and
    collected and its memory reused by other callbacks; the first instance's error must still
    reach its own messages (with fmpy's one process-wide proxy target it went to the freed one)."""
    first = Slave(unpacked["Objective"], "first")
    second = Slave(unpacked["Objective"], "second")
    second.free()
    del second
    gc.collect()
    churn = [fmi2CallbackLoggerTYPE(lambda *_: None) for _ in range(5000)]
    with pytest.raises(FMICallException):
        first.fmu.getReal([999])
    assert any(text.startswith("fmi2GetReal") for text in first.errors()), first.messages
    first.free()
    del churn


def test_eight_instances_in_eight_threads_match_one(unpacked):
    starts = [{"robot.x0": 1.6 + 0.05 * i, "filter.enabled": i % 2 == 0} for i in range(8)]

    def one(i, results):
        s = started(unpacked, "EscUnicycle", starts[i], f"thread{i}")
        results[i] = run(s, "EscUnicycle", 0.0, 3.0, step=0.01)
        s.free()

    sequential = {}
    for i in range(8):
        one(i, sequential)
    parallel = {}
    threads = [threading.Thread(target=one, args=(i, parallel)) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert parallel == sequential
    assert len({tuple(r[-1]) for r in sequential.values()}) == 8
