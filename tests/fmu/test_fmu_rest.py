"""Issue 22 through the FMUs: with law.rest = auto the closed loop reports at_rest, the
source estimate and lost exactly as `esc simulate` summarises the same run (FMI 2.0 and 3.0),
and the controller alone comes to rest on readings that show no gradient, sends zero velocity
there, and restarts when the reading jumps."""

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from fmu_helpers import ROOT, Slave, esc_binary, esc_scenario, start_values
from test_fmi3 import Slave3, fmus3, unpacked3  # noqa: F401  (fixtures)

LAMP = (0.8035, -2.202)
REST_OUTPUTS = ["at_rest", "source_known", "lost", "source_x", "source_y", "source_radius", "x", "y", "v"]


def esc_summary(out_dir, preset, *assignments):
    args = [str(esc_binary()), "simulate", "--preset", preset, "--out", str(out_dir)]
    for a in assignments:
        args += ["--set", a]
    subprocess.run(args, check=True, capture_output=True)
    return json.loads((Path(out_dir) / "summary.json").read_text())


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_the_lamp_loop_rests_and_reports_the_summarys_estimate(fmus, tmp_path, version):
    fmu = fmus["EscUnicycle"] if version == "2.0" else ROOT / "target" / "fmu" / "fmi3" / "EscUnicycle.fmu"
    md = read_model_description(str(fmu))
    summary = esc_summary(tmp_path, "burger-lamp", "sim.t_end=100", "sim.output_interval=0.5")
    result = simulate_fmu(
        str(fmu),
        stop_time=100.0,
        output_interval=0.5,
        start_values=start_values(md, esc_scenario("burger-lamp")),
        output=REST_OUTPUTS,
    )
    resting = result["at_rest"].astype(bool)
    assert resting.any(), "never at rest"
    assert result["time"][np.argmax(resting)] == pytest.approx(summary["time_to_rest"], abs=1e-9)
    # At rest the robot stands still: zero velocity, not dither.
    assert np.all(result["v"][resting] == 0.0)
    estimate = summary["source_estimate"]
    last = result[-1]
    assert last["source_known"] and not last["lost"]
    assert (last["source_x"], last["source_y"], last["source_radius"]) == pytest.approx(
        (estimate["x"], estimate["y"], estimate["radius"]), abs=1e-9
    )
    # The lamp is where the estimate says, within its radius.
    assert np.hypot(last["source_x"] - LAMP[0], last["source_y"] - LAMP[1]) <= last["source_radius"]


@pytest.mark.parametrize(
    "version, order", [("2.0", "bounded"), ("3.0", "bounded"), ("2.0 items", "bounded"), ("2.0", "third"), ("3.0", "third")]
)
def test_the_controller_rests_on_a_flat_reading_and_restarts_when_it_jumps(unpacked, unpacked3, version, order):
    model = unpacked3["EscController"] if version == "3.0" else unpacked["EscController"]
    c = Slave3(model, "rest-controller-3") if version == "3.0" else Slave(model, f"rest-controller {version} {order}")
    item = lambda key, name: next(int(i.value) for i in c.variables[key].declaredType.items if i.name == name)
    # The bounded law and the paper's third-order law (the controller's default, Table 2) both
    # rest. A master that ignores Enumeration variables (libcosim) sets the Integer item aliases.
    keys = ("law.order_item", "law.rest_item") if version == "2.0 items" else ("law.order", "law.rest")
    choice = {keys[0]: item("law.order", order), keys[1]: item("law.rest", "auto")}
    c.start(stop_time=60.0, **choice)
    rng = np.random.default_rng(4)
    h, rested_at, restarted_at = 0.02, None, None
    for k in range(int(40.0 / h)):
        t = k * h
        jump = 100.0 if t >= 30.0 else 0.0
        c.set(J=1000.0 + jump + 10.0 * rng.standard_normal(), x=0.0, y=0.0)
        v, omega = c.get("v", "omega")
        at_rest = c.fmu.getBoolean([c.vr("at_rest")])[0]
        if at_rest and rested_at is None:
            rested_at = t
        if rested_at is not None and t < 30.0:
            assert at_rest and v == 0.0 and omega == 0.0, f"left rest at {t} without a change"
        if t >= 30.0 and not at_rest and restarted_at is None:
            restarted_at = t
        c.fmu.doStep(t, h)
    c.free()
    # τ = 2 s to judge, τ/2 held, then the decay from 1 to 0.02 over 2 ln 50 = 7.8 s.
    assert rested_at is not None and rested_at < 20.0, rested_at
    assert restarted_at is not None and restarted_at - 30.0 < 3.0, restarted_at
