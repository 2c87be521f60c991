//! `EscController`: the sampled-data controller alone. At each communication point t it
//! samples the measured `J`: the outputs `v`, `omega` are the command for J at t (direct
//! feedthrough), held over the step that follows, exactly as the sampled loop of `esc simulate`
//! holds them between samples. The defaults are the paper's Table 2 robot experiment; the copy
//! inside `EscLoop.ssp` ([`loop_info`]) starts at Table 1, the loop's default set, so that an
//! importer that applies no parameter set (Ecos's `init()`, fmpy's `simulate_ssp`) runs Table 1.
//!
//! In FMI 3.0 with event mode the input clock `tick` (period 1/`control.rate_hz`) samples
//! instead: at each tick, in Event Mode, `J` is sampled and `v`, `omega`, `h` are updated, and
//! they hold until the next tick, whatever the communication steps.

use super::rest_outputs::{self, RestOutputs};
use super::scenario_parameters::{
    controller_table, extend_after_last, extend_with_parameters, parameters, scenario, Gains,
    BOUNDED_LAW_KEYS, LATER_LAW_KEYS, LATEST_REST_KEYS, LAW_AND_FILTER_KEYS, ROBOT_LIMIT_KEYS,
};
use crate::model::{
    restore_state, save_state, ClockInfo, DefaultExperiment, ModelError, ModelInfo, RealVar, Running,
    StepEnd, Values, Variable,
};
use esc_core::controller::ControllerState;
use esc_core::estimate::SourceLocator;
use esc_core::unicycle::Command;
use esc_core::{preset, Controller, Scenario};

/// The scenario's keys first in the table, in value-reference order.
fn scenario_keys() -> Vec<&'static str> {
    [LAW_AND_FILTER_KEYS, ROBOT_LIMIT_KEYS, &["control.quantisation"]].concat()
}

/// The rate of the FMI 3.0 clock (FMI 2.0: the importer's communication step is the period).
const CLOCK_KEYS: &[&str] = &["control.rate_hz"];

/// The rest supervisor: after the clock, so that every earlier value reference stays.
const REST_KEYS: &[&str] = &["law.rest", "law.rest_window", "law.rest_decay"];

/// The inputs the rest outputs depend on at the same instant.
const REST_INPUTS: &[&str] = &["J", "x", "y"];

fn table2() -> Scenario {
    preset("table2").expect("table2 is a preset")
}

const DOCUMENTATION: &str =
    "<p>The sampled-data ESC controller that the robot runs. At each communication point \
    it samples the input <code>J</code> and outputs the command <code>v</code>, <code>omega</code> \
    (saturated and quantised as the robot's limits say), which the importer holds over the step. \
    The outputs depend on <code>J</code> at the same instant: set J, then read v and omega, then \
    step. The dither phase counts from the experiment's start time.</p>\
    <p>Defaults: the paper's Table 2 experiment (third-order law, high-pass filter e = 1, \
    TurtleBot3 Burger limits) at a 50 Hz communication rate.</p>";

const LOOP_DOCUMENTATION: &str = "<p>The sampled-data ESC controller of <code>EscLoop.ssp</code>: the same \
    model as the standalone EscController, whose defaults are Table 2, with the start values of the \
    loop's default parameter set, the paper's Table 1, so that an importer that applies no set runs \
    Table 1.</p>";

/// The `EscController` FMU: its identity, variable table, default experiment and builder.
pub fn info() -> ModelInfo {
    let defaults = table2();
    info_at(&defaults, DOCUMENTATION, 1.0 / defaults.control.rate_hz)
}

/// The `EscController` inside `EscLoop.ssp`: the same model starting at Table 1, whose step
/// the SSP's default experiment states.
pub fn loop_info() -> ModelInfo {
    let defaults = preset("table1").expect("table1 is a preset");
    info_at(
        &defaults,
        LOOP_DOCUMENTATION,
        crate::ssp::communication_step(&defaults),
    )
}

fn info_at(defaults: &Scenario, documentation: &'static str, step: f64) -> ModelInfo {
    let (variables, tick) = variables(defaults);
    ModelInfo {
        identifier: "EscController",
        description: "Extremum-seeking controller: measured J to unicycle speed and turn-rate commands",
        documentation,
        variables,
        experiment: DefaultExperiment {
            start: 0.0,
            stop: defaults.sim.t_end,
            step,
        },
        build,
        clock: Some(ClockInfo {
            name: "tick",
            value_reference: tick,
            description: "Samples J and updates v, omega, h in Event Mode",
            rate: "control.rate_hz",
            clocked: &["v", "omega", "h"],
        }),
        arrays: Vec::new(),
    }
}

/// The table in value-reference order (each group after every earlier one, so that their
/// value references stay) and the value reference of the FMI 3.0 clock, which it skips.
fn variables(defaults: &Scenario) -> (Vec<Variable>, u32) {
    let later = [BOUNDED_LAW_KEYS, LATER_LAW_KEYS];
    let mut variables = controller_table(defaults, &scenario_keys(), measurement_and_commands, &later);
    extend_with_parameters(&mut variables, defaults, CLOCK_KEYS);
    let tick = variables.len() as u32;
    variables.extend(parameters(defaults, REST_KEYS, tick + 1));
    let next = tick + 1 + REST_KEYS.len() as u32;
    variables.extend([
        Variable::input(
            "x",
            next,
            Some("m"),
            0.0,
            "Robot x where J was read (only the source estimate uses it)",
        ),
        Variable::input("y", next + 1, Some("m"), 0.0, "Robot y where J was read"),
    ]);
    rest_outputs::extend_with_rest_and_aliases(&mut variables, next + 2, REST_INPUTS, REST_KEYS);
    extend_after_last(&mut variables, defaults, LATEST_REST_KEYS);
    (variables, tick)
}

/// The measured input and the commands it gives, from `next`.
fn measurement_and_commands(next: u32) -> [Variable; 4] {
    [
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
    ]
}

fn build(values: &Values) -> Result<Box<dyn Running>, ModelError> {
    let s = scenario(&table2(), values)?;
    Ok(Box::new(EscController {
        controller: Controller::from_scenario(&s),
        locator: SourceLocator::for_scenario(&s),
        rest: RestOutputs::resolve(values),
        pose: [values.real_var("x"), values.real_var("y")],
        gains: Gains::resolve(values),
        clocked: None,
        io: [
            values.real_var("J"),
            values.real_var("v"),
            values.real_var("omega"),
            values.real_var("h"),
        ],
    }))
}

/// The controller as of the last completed step; the command at the current point is
/// computed from a copy, so reading outputs never changes the state.
#[derive(Clone)]
struct EscController {
    controller: Controller,
    /// The source estimate from (x, y, J) at each sample.
    locator: SourceLocator,
    rest: RestOutputs,
    /// x, y (inputs).
    pose: [RealVar; 2],
    gains: Gains,
    /// In clocked operation: the outputs of the last tick (v, omega, h).
    clocked: Option<[f64; 3]>,
    /// J (input), v, omega, h (outputs).
    io: [RealVar; 4],
}

impl EscController {
    fn sampled(&self, now: f64, j: f64) -> (Controller, Command) {
        let mut next = self.controller.clone();
        let command = next.update(now, j).unwrap_or(Command::STOP);
        (next, command)
    }

    /// The locator after the sample `j` at `now`, which gave the controller `after`.
    fn located(&self, values: &Values, now: f64, j: f64, after: &Controller) -> SourceLocator {
        let mut next = self.locator;
        let [x, y] = self.pose.map(|var| values.get(var));
        next.observe(now, after.rest_state().phase, x, y, j);
        next
    }

    /// Takes the sample `j` at `now`: the controller and the locator move on.
    fn take_sample(&mut self, values: &Values, now: f64, j: f64) -> Command {
        let (next, command) = self.sampled(now, j);
        self.locator = self.located(values, now, j, &next);
        self.controller = next;
        command
    }

    fn write_rest(&self, values: &mut Values, controller: &Controller, locator: &SourceLocator) {
        let rest = controller.rest_state();
        self.rest.write(values, rest.phase, rest.lost, locator.estimate());
    }
}

impl Running for EscController {
    fn step(&mut self, values: &Values, from: f64, _to: f64) -> Result<StepEnd, ModelError> {
        if self.clocked.is_none() {
            self.take_sample(values, from, values.get(self.io[0]));
        }
        Ok(StepEnd::Completed)
    }

    fn outputs(&mut self, values: &mut Values, now: f64) {
        let [j, v, omega, h] = self.io;
        let held = match self.clocked {
            Some(held) => {
                self.write_rest(values, &self.controller, &self.locator);
                held
            }
            None => {
                let j = values.get(j);
                let (next, command) = self.sampled(now, j);
                let locator = self.located(values, now, j, &next);
                self.write_rest(values, &next, &locator);
                [command.v, command.omega, next.filter_state()]
            }
        };
        values.set(v, held[0]);
        values.set(omega, held[1]);
        values.set(h, held[2]);
    }

    fn use_clock(&mut self) {
        // Before the first tick the robot has had no command.
        self.clocked = Some([0.0, 0.0, self.controller.filter_state()]);
    }

    fn tick(&mut self, values: &Values, now: f64) -> Result<(), ModelError> {
        let command = self.take_sample(values, now, values.get(self.io[0]));
        self.clocked = Some([command.v, command.omega, self.controller.filter_state()]);
        Ok(())
    }

    fn tune(&mut self, values: &Values) -> Result<(), ModelError> {
        self.gains.tune(values, &mut self.controller)
    }

    fn save(&self) -> Vec<u8> {
        save_state(&(SavedController::of(&self.controller), self.clocked, self.locator))
    }

    fn restore(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let (saved, clocked, locator) =
            restore_state::<(SavedController, Option<[f64; 3]>, SourceLocator)>(bytes)?;
        saved.into(&mut self.controller);
        self.clocked = clocked;
        self.locator = locator;
        Ok(())
    }
}

/// A controller's state and its tunable gains, as both controller FMUs save them.
#[derive(serde::Serialize, serde::Deserialize)]
pub(crate) struct SavedController {
    controller: ControllerState,
    a: f64,
    c: f64,
}

impl SavedController {
    pub(crate) fn of(controller: &Controller) -> Self {
        Self {
            controller: controller.state(),
            a: controller.law.a,
            c: controller.law.c,
        }
    }

    pub(crate) fn into(self, controller: &mut Controller) {
        controller.set_state(self.controller);
        controller.law.a = self.a;
        controller.law.c = self.c;
    }
}
