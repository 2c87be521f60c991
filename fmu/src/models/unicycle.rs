//! `Unicycle`: the robot's kinematics `ẋ = v cos θ`, `ẏ = v sin θ`, `θ̇ = ω`. The commands `v`,
//! `omega` are held over the communication step, saturated and truncated by the robot's limits,
//! and the pose moves along the exact arc.

use super::scenario_parameters::{scenario, table_with, ROBOT_LIMIT_KEYS, ROBOT_START_KEYS};
use crate::model::{
    restore_state, save_state, ArrayVariable, DefaultExperiment, ModelError, ModelInfo, RealVar, Running,
    StepEnd, Values, Variable,
};
use esc_core::unicycle::{Command, Limits, Pose};
use esc_core::Scenario;

/// The `Unicycle` FMU: its identity, variable table, default experiment and builder.
pub fn info() -> ModelInfo {
    let defaults = Scenario::default();
    let mut variables = table_with(&defaults, &[ROBOT_START_KEYS, ROBOT_LIMIT_KEYS].concat());
    let next = variables.len() as u32;
    variables.extend([
        Variable::input(
            "v",
            next,
            Some("m/s"),
            0.0,
            "Speed command, held over the communication step",
        ),
        Variable::input(
            "omega",
            next + 1,
            Some("rad/s"),
            0.0,
            "Turn-rate command, held over the step",
        ),
        Variable::output("x", next + 2, Some("m"), "Robot x"),
        Variable::output("y", next + 3, Some("m"), "Robot y"),
        Variable::output("theta", next + 4, Some("rad"), "Robot heading"),
    ]);
    let pose = ArrayVariable::pose(&variables);
    ModelInfo {
        identifier: "Unicycle",
        description: "Unicycle kinematics with speed limits and command quantisation, exact arcs",
        documentation: "<p>A unicycle robot: the inputs <code>v</code> and <code>omega</code> are held over \
            the communication step, limited and truncated as the robot's limits say (0: none), and the \
            pose follows the exact arc. The outputs do not depend on the inputs at the same instant.</p>",
        variables,
        experiment: DefaultExperiment::TEN_SECONDS_AT_50_HZ,
        build,
        clock: None,
        arrays: vec![pose],
    }
}

fn build(values: &Values) -> Result<Box<dyn Running>, ModelError> {
    let s = scenario(&Scenario::default(), values)?;
    Ok(Box::new(Unicycle {
        io: [
            values.real_var("v"),
            values.real_var("omega"),
            values.real_var("x"),
            values.real_var("y"),
            values.real_var("theta"),
        ],
        limits: s.limits(),
        pose: Pose {
            x: s.robot.x0,
            y: s.robot.y0,
            theta: s.robot.theta0,
        },
    }))
}

#[derive(Clone)]
struct Unicycle {
    /// v, omega (inputs), x, y, theta (outputs).
    io: [RealVar; 5],
    limits: Limits,
    pose: Pose,
}

impl Running for Unicycle {
    fn step(&mut self, values: &Values, from: f64, to: f64) -> Result<StepEnd, ModelError> {
        let command = self.limits.apply(Command {
            v: values.get(self.io[0]),
            omega: values.get(self.io[1]),
        });
        let pose = self.pose.advanced(command, to - from);
        if !(pose.x.is_finite() && pose.y.is_finite() && pose.theta.is_finite()) {
            return Ok(StepEnd::Stopped {
                time: from,
                reason: format!("the pose left the finite numbers at t = {to}"),
            });
        }
        self.pose = pose;
        Ok(StepEnd::Completed)
    }

    fn outputs(&mut self, values: &mut Values, _now: f64) {
        let [_, _, x, y, theta] = self.io;
        values.set(x, self.pose.x);
        values.set(y, self.pose.y);
        values.set(theta, self.pose.theta);
    }

    fn save(&self) -> Vec<u8> {
        save_state(&Saved { pose: self.pose })
    }

    fn restore(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        self.pose = restore_state::<Saved>(bytes)?.pose;
        Ok(())
    }
}

#[derive(serde::Serialize, serde::Deserialize)]
struct Saved {
    pose: Pose,
}
