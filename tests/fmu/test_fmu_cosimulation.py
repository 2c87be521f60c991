"""Acceptance 3: a master on fmpy's FMU2Slave couples EscController + Unicycle + Objective at a
fixed communication step. At each point t_k it reads the pose, evaluates J, samples the
controller and hands the command to the robot, then steps all three: the sampled-data loop.

It must match EscUnicycle in sampled mode at the same rate to 1e-9. The saturated Table 2 loop
amplifies rounding differences by about 1e13 within 50 s, so both sides must do the same
arithmetic: EscUnicycle with sim.step = the control period moves one exact arc per period, as
the Unicycle FMU does (with its default ten sub-arcs per period the two agree only over the first
seconds)."""

import numpy as np

from fmu_helpers import Slave, esc_scenario, start_values


class Coupling:
    def __init__(self, unpacked, controller_parameters, robot_parameters, field_parameters):
        self.controller = Slave(unpacked["EscController"], "controller")
        self.robot = Slave(unpacked["Unicycle"], "robot")
        self.field = Slave(unpacked["Objective"], "field")
        self.controller.start(**controller_parameters)
        self.robot.start(**robot_parameters)
        self.field.start(**field_parameters)
        self.slaves = (self.controller, self.robot, self.field)

    def step(self, t, dt):
        x, y = self.robot.get("x", "y")
        self.field.set(x=x, y=y)
        (j,) = self.field.get("J")
        self.controller.set(J=j)
        v, omega = self.controller.get("v", "omega")
        self.robot.set(v=v, omega=omega)
        for s in self.slaves:
            s.fmu.doStep(t, dt)

    def pose(self):
        return self.robot.get("x", "y")

    def free(self):
        for s in self.slaves:
            s.free()


def run_both(unpacked, steps, loop_overrides=None, preset="table2", field=None):
    scenario = esc_scenario(preset) | (loop_overrides or {})
    period = 1.0 / scenario["control.rate_hz"]
    controller_parameters = start_values(unpacked["EscController"].md, scenario)
    robot = {k: scenario[k] for k in ("robot.x0", "robot.y0", "robot.theta0")}
    coupling = Coupling(unpacked, controller_parameters, robot, field or {})
    loop = Slave(unpacked["EscUnicycle"], "loop")
    loop.start(**start_values(unpacked["EscUnicycle"].md, scenario))
    gaps, distances = [], []
    for k in range(steps):
        t = k * period
        dt = (k + 1) * period - t
        coupling.step(t, dt)
        loop.fmu.doStep(t, dt)
        x, y = coupling.pose()
        gaps.append(np.max(np.abs(np.subtract((x, y), loop.get("x", "y")))))
        distances.append(np.hypot(x - scenario["objective.xd"], y - scenario["objective.yd"]))
    coupling.free()
    loop.free()
    return np.array(gaps), np.array(distances), period


def test_coupled_fmus_match_the_sampled_loop_and_converge_with_burger_limits(unpacked):
    scenario = esc_scenario("table2")
    assert (scenario["robot.v_max"], scenario["robot.omega_max"]) == (0.22, 2.84)
    period = 1.0 / scenario["control.rate_hz"]
    gaps, distances, _ = run_both(unpacked, int(round(400 / period)), {"sim.step": period})
    assert gaps.max() <= 1e-9
    # Table 2: from 0.85 m away to within 0.15 m of the source by 400 s (the robot of the paper
    # first reached it at about 350 s).
    assert distances[0] > 0.8 and distances[-1] < 0.15 and distances[-1] < distances[len(distances) // 2]


def test_coupled_fmus_match_the_default_sampled_grid_at_first(unpacked):
    gaps, _, period = run_both(unpacked, 500)
    assert gaps.max() <= 1e-9


def test_coupled_fmus_run_the_bounded_law_like_the_loop(unpacked):
    """EscController with law.order = bounded (Burger limits, 50 Hz, error feedback) on the
    Gaussian light: the same trajectory as EscUnicycle's sampled loop, the sensor ideal on both
    sides, and within 0.05 m of the lamp by 60 s."""
    scenario = esc_scenario("burger-light-gaussian")
    assert scenario["law.order"] == "bounded"
    ideal = {"measurement.sample_rate_hz": 0.0, "measurement.delay": 0.0, "measurement.delay_jitter": 0.0}
    field = {k: scenario[k] for k in scenario if k.startswith("objective.")}
    field = start_values(unpacked["Objective"].md, field)
    period = 1.0 / scenario["control.rate_hz"]
    gaps, distances, _ = run_both(
        unpacked, int(round(60 / period)), ideal | {"sim.step": period}, "burger-light-gaussian", field
    )
    assert gaps.max() <= 1e-9
    assert distances[0] > 0.8 and distances[-1] < 0.05
