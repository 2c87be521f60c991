//! `Objective`: the field J(x, y) the robot minimises (the paper's quartic, a quadratic, an even
//! power or a light sensor's reading), evaluated at the inputs of the same instant.

use super::scenario_parameters::{extend_with_aliases, scenario, table_with, OBJECTIVE_KEYS};
use crate::model::{
    restore_state, save_state, DefaultExperiment, ModelError, ModelInfo, RealVar, Running, StepEnd, Values,
    Variable,
};
use esc_core::objective::{Field, Objective};
use esc_core::Scenario;

/// The `Objective` FMU: its identity, variable table, default experiment and builder.
pub fn info() -> ModelInfo {
    let defaults = Scenario::default();
    let mut variables = table_with(&defaults, OBJECTIVE_KEYS);
    let next = variables.len() as u32;
    variables.extend([
        Variable::input("x", next, Some("m"), defaults.robot.x0, "Position x"),
        Variable::input("y", next + 1, Some("m"), defaults.robot.y0, "Position y"),
        Variable::output("J", next + 2, None, "Objective J(x, y)").depending_on(&["x", "y"]),
    ]);
    extend_with_aliases(&mut variables, OBJECTIVE_KEYS);
    ModelInfo {
        identifier: "Objective",
        description: "Objective field J(x, y) for source seeking: quartic, quadratic, even power or light",
        documentation: "<p>The field the robot minimises, evaluated at the inputs <code>x</code>, \
            <code>y</code> of the same instant (direct feedthrough). Defaults: the paper's quartic \
            J = (x - 1)^4 + (y + 2)^4. The light field models a photoresistor whose reading falls toward \
            the lamp; its <code>flat-top</code> profile suits the third-order law, the \
            <code>gaussian</code> one the first-order law.</p>",
        variables,
        experiment: DefaultExperiment::TEN_SECONDS_AT_50_HZ,
        build,
        clock: None,
        arrays: Vec::new(),
    }
}

fn build(values: &Values) -> Result<Box<dyn Running>, ModelError> {
    let s = scenario(&Scenario::default(), values)?;
    Ok(Box::new(ObjectiveField {
        objective: s.objective(),
        io: [values.real_var("x"), values.real_var("y"), values.real_var("J")],
    }))
}

#[derive(Clone)]
struct ObjectiveField {
    objective: Objective,
    /// x, y (inputs), J (output).
    io: [RealVar; 3],
}

impl Running for ObjectiveField {
    fn step(&mut self, _values: &Values, _from: f64, _to: f64) -> Result<StepEnd, ModelError> {
        Ok(StepEnd::Completed)
    }

    fn outputs(&mut self, values: &mut Values, _now: f64) {
        let [x, y, j] = self.io;
        values.set(j, self.objective.value(values.get(x), values.get(y)));
    }

    fn save(&self) -> Vec<u8> {
        save_state(&())
    }

    fn restore(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        restore_state::<()>(bytes)
    }
}
