//! `EscController`: the sampled-data controller alone. At each communication point t it
//! samples the measured `J`: the outputs `v`, `omega` are the command for J at t (direct
//! feedthrough), held over the step that follows, exactly as the sampled loop of `esc simulate`
//! holds them between samples. The defaults are the paper's Table 2 robot experiment.

use super::scenario_parameters::{gains, parameters, scenario, BOUNDED_LAW_KEYS, LATER_LAW_KEYS};
use crate::model::{DefaultExperiment, ModelInfo, Running, StepEnd, Values, Variable};
use esc_core::controller::ControllerState;
use esc_core::unicycle::Command;
use esc_core::{preset, Controller, Scenario};

const SCENARIO_KEYS: &[&str] = &[
    "law.order",
    "law.a",
    "law.c",
    "law.epsilon",
    "law.omega",
    "law.kappa",
    "law.delay_compensation",
    "filter.enabled",
    "filter.e",
    "filter.h0",
    "robot.v_max",
    "robot.omega_max",
    "robot.v_quantum",
    "robot.omega_quantum",
    "control.quantisation",
];

fn table2() -> Scenario {
    preset("table2").expect("table2 is a preset")
}

pub fn info() -> ModelInfo {
    let defaults = table2();
    let mut variables = vec![Variable::independent_time()];
    variables.extend(parameters(&defaults, SCENARIO_KEYS, 1));
    let next = variables.len() as u32;
    variables.extend([
        Variable::input(
            "J",
            next,
            None,
            0.0,
            "Measured objective, sampled at each communication point",
        ),
        Variable::output(
            "v",
            next + 1,
            Some("m/s"),
            "Speed command for J at this communication point",
        )
        .discrete()
        .depending_on(&["J"]),
        Variable::output("omega", next + 2, Some("rad/s"), "Turn-rate command")
            .discrete()
            .depending_on(&["J"]),
        Variable::output(
            "h",
            next + 3,
            None,
            "State of the high-pass filter at this communication point",
        )
        .discrete(),
    ]);
    let next = variables.len() as u32;
    variables.extend(parameters(&defaults, BOUNDED_LAW_KEYS, next));
    let next = variables.len() as u32;
    variables.extend(parameters(&defaults, LATER_LAW_KEYS, next));
    ModelInfo {
        identifier: "EscController",
        description: "Extremum-seeking controller: measured J to unicycle speed and turn-rate commands",
        documentation: "<p>The sampled-data ESC controller that the robot runs. At each communication point \
            it samples the input <code>J</code> and outputs the command <code>v</code>, <code>omega</code> \
            (saturated and quantised as the robot's limits say), which the importer holds over the step. \
            The outputs depend on <code>J</code> at the same instant: set J, then read v and omega, then \
            step. The dither phase counts from the experiment's start time.</p>\
            <p>Defaults: the paper's Table 2 experiment (third-order law, high-pass filter e = 1, \
            TurtleBot3 Burger limits) at a 50 Hz communication rate.</p>",
        variables,
        experiment: DefaultExperiment {
            start: 0.0,
            stop: defaults.sim.t_end,
            step: 1.0 / defaults.control.rate_hz,
        },
        build,
    }
}

fn build(values: &Values) -> Result<Box<dyn Running>, String> {
    let s = scenario(&table2(), values)?;
    Ok(Box::new(EscController {
        controller: Controller::from_scenario(&s),
    }))
}

/// The controller as of the last completed step; the command at the current point is
/// computed from a copy, so reading outputs never changes the state.
#[derive(Clone)]
struct EscController {
    controller: Controller,
}

impl EscController {
    fn sampled(&self, now: f64, j: f64) -> (Controller, Command) {
        let mut next = self.controller.clone();
        let command = next.update(now, j).unwrap_or(Command::STOP);
        (next, command)
    }
}

impl Running for EscController {
    fn step(&mut self, values: &Values, from: f64, _to: f64) -> Result<StepEnd, String> {
        self.controller = self.sampled(from, values.real("J")).0;
        Ok(StepEnd::Completed)
    }

    fn outputs(&mut self, values: &mut Values, now: f64) {
        let (next, command) = self.sampled(now, values.real("J"));
        values.set_real("v", command.v);
        values.set_real("omega", command.omega);
        values.set_real("h", next.filter_state());
    }

    fn tune(&mut self, values: &Values) -> Result<(), String> {
        let (a, c) = gains(values)?;
        self.controller.law.a = a;
        self.controller.law.c = c;
        Ok(())
    }

    fn save(&self) -> Vec<u8> {
        esc_core::snapshot::seal(&serde_json::json!({
            "controller": self.controller.state(), "a": self.controller.law.a, "c": self.controller.law.c,
        }))
    }

    fn restore(&mut self, bytes: &[u8]) -> Result<(), String> {
        #[derive(serde::Deserialize)]
        struct Saved {
            controller: ControllerState,
            a: f64,
            c: f64,
        }
        let value = esc_core::snapshot::open(bytes).map_err(|e| e.to_string())?;
        let saved: Saved =
            serde_json::from_value(value).map_err(|e| format!("not a state of this model: {e}"))?;
        self.controller.set_state(saved.controller);
        self.controller.law.a = saved.a;
        self.controller.law.c = saved.c;
        Ok(())
    }

    fn boxed_clone(&self) -> Box<dyn Running> {
        Box::new(self.clone())
    }
}
