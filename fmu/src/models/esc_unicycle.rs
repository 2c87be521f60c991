//! `EscUnicycle`: the whole closed loop of a scenario. With the scenario's own objective it is
//! [`Simulation`], stepped to each communication point exactly as `esc simulate` steps to each
//! output row. With `use_external_objective` the importer's `J_external`, held over the
//! communication step, is the measurement: the controller samples it every control period
//! (`1/control.rate_hz` sampled, the internal step continuous) and the robot moves by exact arcs.

use super::esc_controller::SavedController;
use super::rest_outputs::{self, RestOutputs};
use super::scenario_parameters::{
    controller_table, extend_after_last, extend_with_parameters, scenario, Gains, BOUNDED_LAW_KEYS,
    LATER_LAW_KEYS, LATEST_REST_KEYS, LAW_AND_FILTER_KEYS, OBJECTIVE_KEYS, ROBOT_LIMIT_KEYS,
    ROBOT_START_KEYS,
};
use crate::model::{
    restore_state, save_state, ArrayVariable, DefaultExperiment, Kind, ModelError, ModelInfo, RealVar,
    Running, StepEnd, Value, Values, Variable,
};
use esc_core::estimate::SourceLocator;
use esc_core::objective::Field;
use esc_core::scenario::ControlMode;
use esc_core::unicycle::{Command, Limits, Pose};
use esc_core::{Controller, Scenario, Simulation};

/// The measurement's keys, after the objective's.
const MEASUREMENT_KEYS: &[&str] = &[
    "measurement.noise_variance",
    "measurement.noise_sample_time",
    "measurement.seed",
    "measurement.delay",
    "measurement.quantum",
];

/// The control mode and the integration, after the robot's keys.
const CONTROL_AND_SIM_KEYS: &[&str] = &[
    "control.mode",
    "control.rate_hz",
    "control.quantisation",
    "sim.step",
    "sim.divergence_distance",
    "sim.divergence_factor",
];

/// The scenario's keys first in the table, in value-reference order.
fn scenario_keys() -> Vec<&'static str> {
    [
        LAW_AND_FILTER_KEYS,
        OBJECTIVE_KEYS,
        MEASUREMENT_KEYS,
        ROBOT_START_KEYS,
        ROBOT_LIMIT_KEYS,
        CONTROL_AND_SIM_KEYS,
    ]
    .concat()
}

/// The sensor's rate and jitter, after the bounded law's keys.
const SENSOR_KEYS: &[&str] = &["measurement.sample_rate_hz", "measurement.delay_jitter"];

/// The rest supervisor, the lamp, the moving source and the sensor's lag: after every earlier
/// variable, so that their value references stay.
const REST_AND_LAMP_KEYS: &[&str] = &[
    "law.rest",
    "law.rest_window",
    "law.rest_decay",
    "objective.lamp_height",
    "objective.lambertian_order",
    "objective.photo_gamma",
    "objective.divider_ratio",
    "objective.adc_bits",
    "objective.motion",
    "objective.motion_start",
    "objective.motion_end",
    "objective.motion_dx",
    "objective.motion_dy",
    "objective.motion_vx",
    "objective.motion_vy",
    "measurement.lag",
];

/// The `EscUnicycle` FMU: its identity, variable table, default experiment and builder.
pub fn info() -> ModelInfo {
    let table1 = Scenario::default();
    let (variables, pose) = variables(&table1);
    ModelInfo {
        identifier: "EscUnicycle",
        description: "Extremum-seeking source seeking by a unicycle: the closed loop of a scenario",
        documentation: "<p>The whole closed loop of an <code>esc</code> scenario: objective, measurement, \
            optional high-pass filter, velocity law, robot limits and control mode. Parameters carry the \
            scenario's key names; the defaults are the paper's Table 1, and simulating it with a \
            communication step of 0.01 s reproduces <code>esc simulate --preset table1</code> row by row.</p>\
            <p>With <code>use_external_objective</code> the input <code>J_external</code> (held over the \
            communication step) is the measurement; the controller samples it every control period.</p>\
            <p>A run that leaves the finite numbers or <code>sim.divergence_distance</code> ends its step \
            with fmi2Discard; <code>fmi2LastSuccessfulTime</code> tells where.</p>",
        variables,
        experiment: DefaultExperiment {
            start: 0.0,
            stop: table1.sim.t_end,
            step: table1.sim.output_interval,
        },
        build,
        clock: None,
        arrays: vec![pose],
    }
}

/// The table in value-reference order (each group after every earlier one, so that their
/// value references stay) and the FMI 3.0 pose array over it.
fn variables(table1: &Scenario) -> (Vec<Variable>, ArrayVariable) {
    let later = [BOUNDED_LAW_KEYS, SENSOR_KEYS, LATER_LAW_KEYS];
    let mut variables = controller_table(table1, &scenario_keys(), external_objective_and_outputs, &later);
    let next = variables.len() as u32;
    variables.push(arrival_parameter(next));
    extend_with_parameters(&mut variables, table1, REST_AND_LAMP_KEYS);
    let pose = ArrayVariable::pose(&variables);
    // After the FMI 3.0 pose array, whose value reference stays.
    rest_outputs::extend_with_rest_and_aliases(
        &mut variables,
        pose.value_reference + 1,
        &[],
        REST_AND_LAMP_KEYS,
    );
    extend_after_last(&mut variables, table1, LATEST_REST_KEYS);
    (variables, pose)
}

/// The switch to the importer's objective, its input, and the loop's outputs, from `next`.
fn external_objective_and_outputs(next: u32) -> [Variable; 11] {
    [
        Variable::parameter(
            "use_external_objective",
            next,
            Kind::Boolean,
            Value::Boolean(false),
            "Take the measurement from the input J_external instead of the objective parameters",
        ),
        Variable::input(
            "J_external",
            next + 1,
            None,
            0.0,
            "Measured objective supplied by the importer (used when use_external_objective)",
        ),
        Variable::output("x", next + 2, Some("m"), "Robot x"),
        Variable::output("y", next + 3, Some("m"), "Robot y"),
        Variable::output("theta", next + 4, Some("rad"), "Robot heading"),
        Variable::output("v", next + 5, Some("m/s"), "Speed applied to the robot"),
        Variable::output("omega", next + 6, Some("rad/s"), "Turn rate applied to the robot"),
        Variable::output(
            "J",
            next + 7,
            None,
            "Objective at (x, y) (J_external with an external objective)",
        ),
        Variable::output(
            "J_measured",
            next + 8,
            None,
            "What the controller sees: delayed, noisy, quantised J",
        ),
        Variable::output("h", next + 9, None, "State of the high-pass filter"),
        Variable::output(
            "distance",
            next + 10,
            Some("m"),
            "Distance to the target (objective.xd, objective.yd)",
        ),
    ]
}

fn arrival_parameter(vr: u32) -> Variable {
    Variable::parameter(
        "arrival_distance",
        vr,
        Kind::Real { unit: Some("m") },
        Value::Real(0.0),
        "End the run at the first integration step (external objective: control period) within this \
         distance of the target: FMI 3.0 returns early with terminateSimulation, FMI 2.0 gives \
         fmi2Discard with fmi2Terminated; 0: never",
    )
}

fn build(values: &Values) -> Result<Box<dyn Running>, ModelError> {
    let s = scenario(&Scenario::default(), values)?;
    let omega = Limits::limit(s.law.omega, s.robot.omega_max, s.robot.omega_quantum);
    let target = s.objective().target();
    let outputs = Outputs::resolve(values);
    let gains = Gains::resolve(values);
    let arrival = arrival_distance(values)?;
    if values.boolean("use_external_objective") {
        let j_external = values.real_var("J_external");
        let j0 = values.get(j_external);
        Ok(Box::new(ExternalLoop::new(
            &s, j0, target, outputs, j_external, arrival, gains,
        )))
    } else {
        let simulation = Simulation::new(&s)?;
        Ok(Box::new(Internal {
            simulation,
            omega,
            target,
            outputs,
            gains,
            arrival: arrival.map(|distance| Arrival {
                distance,
                grid_step: s.step(),
            }),
        }))
    }
}

/// `arrival_distance`, or None for 0 (never).
fn arrival_distance(values: &Values) -> Result<Option<f64>, ModelError> {
    let distance = values.get(values.real_var("arrival_distance"));
    if !(distance.is_finite() && distance >= 0.0) {
        return Err(ModelError::Parameter {
            key: "arrival_distance".into(),
            value: distance.to_string(),
            reason: "must be a finite distance ≥ 0 (0: never)".into(),
        });
    }
    Ok((distance > 0.0).then_some(distance))
}

fn arrived(distance: f64, within: f64, t: f64) -> String {
    format!("arrived at t = {t}: {distance} m from the target, within arrival_distance = {within} m")
}

/// Where the internal loop ends a run on arrival: checked at every integration grid point.
#[derive(Clone, Copy)]
struct Arrival {
    distance: f64,
    grid_step: f64,
}

/// The outputs x, y, theta, v, omega, J, J_measured, h, distance and the rest outputs,
/// resolved once.
#[derive(Clone, Copy)]
struct Outputs([RealVar; 9], RestOutputs);

impl Outputs {
    const NAMES: [&'static str; 9] = [
        "x",
        "y",
        "theta",
        "v",
        "omega",
        "J",
        "J_measured",
        "h",
        "distance",
    ];

    fn resolve(values: &Values) -> Self {
        Self(
            Self::NAMES.map(|name| values.real_var(name)),
            RestOutputs::resolve(values),
        )
    }

    /// Writes the nine values in [`Outputs::NAMES`] order.
    fn write(&self, values: &mut Values, xs: [f64; 9]) {
        for (var, x) in self.0.into_iter().zip(xs) {
            values.set(var, x);
        }
    }
}

fn distance(x: f64, y: f64, target: (f64, f64)) -> f64 {
    (x - target.0).hypot(y - target.1)
}

#[derive(Clone)]
struct Internal {
    simulation: Simulation,
    gains: Gains,
    omega: f64,
    target: (f64, f64),
    outputs: Outputs,
    arrival: Option<Arrival>,
}

impl Internal {
    /// Advances to `t`; why the run ends there, if it does.
    fn advance(&mut self, t: f64) -> Option<String> {
        self.simulation.advance_to(t);
        if let Some(d) = self.simulation.divergence() {
            return Some(format!("the loop diverged at t = {} ({:?})", d.time, d.reason));
        }
        let within = self.arrival?.distance;
        let sample = self.simulation.sample();
        let distance = distance(sample.x, sample.y, self.target);
        (distance <= within).then(|| arrived(distance, within, self.simulation.time()))
    }

    fn stopped(&self, reason: String) -> StepEnd {
        StepEnd::Stopped {
            time: self.simulation.time(),
            reason,
        }
    }
}

impl Running for Internal {
    fn step(&mut self, _values: &Values, _from: f64, to: f64) -> Result<StepEnd, ModelError> {
        if let Some(arrival) = self.arrival {
            // Grid point by grid point (the trajectory does not depend on where it stops).
            let h = arrival.grid_step;
            let mut k = (self.simulation.time() / h + 1e-6).floor() + 1.0;
            while k * h < to - 1e-6 * h {
                if let Some(reason) = self.advance(k * h) {
                    return Ok(self.stopped(reason));
                }
                k += 1.0;
            }
        }
        Ok(match self.advance(to) {
            None => StepEnd::Completed,
            Some(reason) => self.stopped(reason),
        })
    }

    fn outputs(&mut self, values: &mut Values, _now: f64) {
        let s = self.simulation.sample();
        let distance = distance(s.x, s.y, self.target);
        let xs = [
            s.x,
            s.y,
            s.theta,
            s.v,
            self.omega,
            s.j,
            s.j_measured,
            s.h,
            distance,
        ];
        self.outputs.write(values, xs);
        self.outputs.1.write(values, s.rest, s.lost, s.estimate);
    }

    fn tune(&mut self, values: &Values) -> Result<(), ModelError> {
        let (a, c) = self.gains.read(values)?;
        self.simulation.set_gains(a, c);
        Ok(())
    }

    fn save(&self) -> Vec<u8> {
        self.simulation.save_state()
    }

    fn restore(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        Ok(self.simulation.restore_state(bytes)?)
    }
}

/// The sampled-data loop around a measurement the importer supplies.
#[derive(Clone)]
struct ExternalLoop {
    controller: Controller,
    period: f64,
    target: (f64, f64),
    max_distance: f64,
    arrival: Option<f64>,
    dynamic: ExternalState,
    outputs: Outputs,
    j_external: RealVar,
    gains: Gains,
}

#[derive(Clone, serde::Serialize, serde::Deserialize)]
struct ExternalState {
    pose: Pose,
    command: Command,
    t: f64,
    next_sample: u64,
    last_measured: f64,
    #[serde(default)]
    locator: SourceLocator,
}

impl ExternalLoop {
    fn new(
        s: &Scenario,
        j0: f64,
        target: (f64, f64),
        outputs: Outputs,
        j_external: RealVar,
        arrival: Option<f64>,
        gains: Gains,
    ) -> Self {
        let controller = Controller::from_scenario(s);
        Self {
            gains,
            dynamic: ExternalState {
                pose: Pose {
                    x: s.robot.x0,
                    y: s.robot.y0,
                    theta: s.robot.theta0,
                },
                command: Command::STOP,
                t: 0.0,
                next_sample: 0,
                last_measured: j0,
                locator: SourceLocator::for_scenario(s),
            },
            controller,
            period: match s.control.mode {
                ControlMode::Sampled => 1.0 / s.control.rate_hz,
                ControlMode::Continuous => s.step(),
            },
            target,
            max_distance: s.divergence_bound(),
            arrival,
            outputs,
            j_external,
        }
    }

    fn move_to(&mut self, t: f64) -> Option<String> {
        let d = &mut self.dynamic;
        let pose = d.pose.advanced(d.command, t - d.t);
        let far = distance(pose.x, pose.y, self.target);
        if far.is_nan() || far > self.max_distance {
            return Some(format!(
                "the loop diverged at t = {t}: {far} m from the target (the bound is {} m)",
                self.max_distance
            ));
        }
        d.pose = pose;
        d.t = t;
        self.arrival
            .filter(|&within| far <= within)
            .map(|within| arrived(far, within, t))
    }
}

impl Running for ExternalLoop {
    fn step(&mut self, values: &Values, _from: f64, to: f64) -> Result<StepEnd, ModelError> {
        let j = values.get(self.j_external);
        let snap = 1e-9 * self.period;
        loop {
            let sample_time = self.dynamic.next_sample as f64 * self.period;
            // A sample at `to` belongs to the next step, which sees the input set for it.
            if sample_time >= to - snap {
                break;
            }
            if let Some(reason) = self.move_to(sample_time.max(self.dynamic.t)) {
                return Ok(StepEnd::Stopped {
                    time: self.dynamic.t,
                    reason,
                });
            }
            let d = &mut self.dynamic;
            d.command = self.controller.update(sample_time, j).unwrap_or(Command::STOP);
            let phase = self.controller.rest_state().phase;
            d.locator.observe(sample_time, phase, d.pose.x, d.pose.y, j);
            d.last_measured = j;
            d.next_sample += 1;
        }
        if let Some(reason) = self.move_to(to) {
            return Ok(StepEnd::Stopped {
                time: self.dynamic.t,
                reason,
            });
        }
        Ok(StepEnd::Completed)
    }

    fn outputs(&mut self, values: &mut Values, _now: f64) {
        let d = &self.dynamic;
        let (pose, command) = (d.pose, d.command);
        let distance = distance(pose.x, pose.y, self.target);
        let h = self.controller.filter_state();
        let xs = [
            pose.x,
            pose.y,
            pose.theta,
            command.v,
            command.omega,
            d.last_measured,
            d.last_measured,
            h,
            distance,
        ];
        self.outputs.write(values, xs);
        let rest = self.controller.rest_state();
        let estimate = d.locator.estimate();
        self.outputs.1.write(values, rest.phase, rest.lost, estimate);
    }

    fn tune(&mut self, values: &Values) -> Result<(), ModelError> {
        self.gains.tune(values, &mut self.controller)
    }

    fn save(&self) -> Vec<u8> {
        save_state(&SavedExternal {
            dynamic: self.dynamic.clone(),
            controller: SavedController::of(&self.controller),
        })
    }

    fn restore(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let saved: SavedExternal = restore_state(bytes)?;
        self.dynamic = saved.dynamic;
        saved.controller.into(&mut self.controller);
        Ok(())
    }
}

#[derive(serde::Serialize, serde::Deserialize)]
struct SavedExternal {
    dynamic: ExternalState,
    #[serde(flatten)]
    controller: SavedController,
}
