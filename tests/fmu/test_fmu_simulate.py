"""Acceptance 2: simulate_fmu of EscUnicycle reproduces `esc simulate` at the common output
times to 1e-9 (the same discretisation), for Table 1, for output times off the integration grid,
and for the sampled loop of Table 2."""

import numpy as np
from fmpy import read_model_description, simulate_fmu

from fmu_helpers import Slave, esc_scenario, esc_simulate, start_values

COLUMNS = ("x", "y", "theta", "J", "J_measured", "v", "h")


def assert_same_rows(fmu_result, cli_rows):
    # fmpy steps to start + n * interval, esc prints its rows at n / 100 for 0.01 s: the times
    # may differ by one unit in the last place, which moves theta and v by less than 1e-9.
    assert len(fmu_result) == len(cli_rows)
    np.testing.assert_allclose(fmu_result["time"], cli_rows["time"], rtol=1e-15, atol=0)
    for c in COLUMNS:
        np.testing.assert_allclose(fmu_result[c], cli_rows[c], rtol=1e-12, atol=1e-9, err_msg=c)


def test_table1_defaults_reproduce_esc_simulate(fmus, tmp_path):
    cli = esc_simulate(tmp_path, "table1")
    result = simulate_fmu(str(fmus["EscUnicycle"]), output_interval=0.01)
    assert result["time"][-1] == 100.0
    assert_same_rows(result, cli)
    distance = np.hypot(result["x"] - 1.0, result["y"] + 2.0)
    np.testing.assert_allclose(result["distance"], distance, rtol=0, atol=1e-12)
    assert distance[-1] < 1e-3 and abs(result["v"][0] - 705.724) < 1e-3


def test_output_times_off_the_integration_grid(fmus, tmp_path):
    # 0.0137 s is no multiple of the 1e-5 s step: every communication step ends in a split step.
    cli = esc_simulate(tmp_path, "table1", "sim.t_end=2", "sim.output_interval=0.0137", "filter.enabled=true")
    result = simulate_fmu(
        str(fmus["EscUnicycle"]),
        stop_time=2.0,
        output_interval=0.0137,
        start_values={"filter.enabled": True},
    )
    assert_same_rows(result, cli)


def test_sampled_table2_reproduces_esc_simulate(fmus, tmp_path):
    """Output every 0.125 s, a time both sides write the same (k * 0.125 == k / 8): the sampled
    loop moves the robot to each output time, and the saturated Table 2 loop amplifies a
    one-ulp difference in that time to centimetres."""
    md = read_model_description(str(fmus["EscUnicycle"]))
    cli = esc_simulate(tmp_path, "table2", "sim.t_end=100", "sim.output_interval=0.125")
    result = simulate_fmu(
        str(fmus["EscUnicycle"]),
        stop_time=100.0,
        output_interval=0.125,
        start_values=start_values(md, esc_scenario("table2")),
    )
    assert_same_rows(result, cli)
    assert np.max(np.abs(result["v"])) <= 0.22


def quartic(x, y):
    """The paper's J, with the core's order of operations (the loop amplifies any rounding)."""
    dx2, dy2 = (x - 1.0) * (x - 1.0), (y + 2.0) * (y + 2.0)
    return 1.0 * dx2 * dx2 + 1.0 * dy2 * dy2 + 0.0


def test_external_objective_matches_the_internal_one(unpacked):
    """The importer's field model, fed through J_external at the control rate, gives the loop of
    the FMU's own objective in sampled mode. sim.step = the control period: one exact arc per
    period on both sides, so the arithmetic is the same."""
    scenario = esc_scenario("table2")
    period = 1.0 / scenario["control.rate_hz"]
    parameters = start_values(unpacked["EscUnicycle"].md, scenario) | {"sim.step": period}
    internal = Slave(unpacked["EscUnicycle"], "internal")
    external = Slave(unpacked["EscUnicycle"], "external")
    internal.start(**parameters)
    external.set(J_external=quartic(1.6, -1.4))
    external.start(**parameters, use_external_objective=True)
    worst = 0.0
    for k in range(5000):
        x, y = external.get("x", "y")
        external.set(J_external=quartic(x, y))
        t = k * period
        internal.fmu.doStep(t, (k + 1) * period - t)
        external.fmu.doStep(t, (k + 1) * period - t)
        worst = max(worst, *np.abs(np.subtract(external.get("x", "y"), internal.get("x", "y"))))
    assert worst <= 1e-9
    internal.free()
    external.free()


def test_bounded_burger_preset_reproduces_esc_simulate(fmus, tmp_path):
    """The bounded law with the jittered 50 Hz odometry (law.order = bounded, its gains, the
    sensor's rate and jitter): the same rows as `esc simulate --preset burger-light-flat`, and
    the robot within 0.05 m of the lamp within 60 s."""
    md = read_model_description(str(fmus["EscUnicycle"]))
    scenario = esc_scenario("burger-light-flat")
    assert scenario["law.order"] == "bounded" and scenario["measurement.delay_jitter"] > 0
    cli = esc_simulate(tmp_path, "burger-light-flat", "sim.t_end=60", "sim.output_interval=0.125")
    result = simulate_fmu(
        str(fmus["EscUnicycle"]),
        stop_time=60.0,
        output_interval=0.125,
        start_values=start_values(md, scenario),
    )
    assert_same_rows(result, cli)
    assert np.max(np.abs(result["v"])) <= 0.22
    assert result["distance"][-1] < 0.05
