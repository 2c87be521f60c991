//! The outputs of a controller that comes to rest (`law.rest = "auto"`): whether it rests,
//! whether it has lost the source, and where it says the source is. Both controller FMUs
//! declare and write them the same way.

use super::scenario_parameters::{after_last, item_aliases};
use crate::model::{BoolVar, RealVar, Values, Variable};
use esc_core::estimate::SourceEstimate;
use esc_core::law::RestPhase;

/// The variables, value references from `first` on.
pub fn variables(first: u32, inputs: &'static [&'static str]) -> Vec<Variable> {
    let real = |name, vr, description| {
        Variable::output(name, vr, Some("m"), description)
            .discrete()
            .depending_on(inputs)
    };
    let flag = |name, vr, description| Variable::boolean_output(name, vr, description).depending_on(inputs);
    vec![
        real(
            "source_x",
            first,
            "Estimated source x (while settling or at rest; 0 while source_known is false)",
        ),
        real("source_y", first + 1, "Estimated source y (0 while source_known is false)"),
        real(
            "source_radius",
            first + 2,
            "Radius around (source_x, source_y) that holds the source with 99 % confidence (0 while source_known is false)",
        ),
        flag(
            "at_rest",
            first + 3,
            "The controller is at rest at the source, sending zero velocity (law.rest = auto)",
        ),
        flag("source_known", first + 4, "source_x, source_y and source_radius hold an estimate"),
        flag(
            "lost",
            first + 5,
            "The readings keep rising while the law seeks: the source gets away faster than it follows",
        ),
    ]
}

/// Appends the rest outputs, value references from `first` on, then the item aliases of
/// `later_keys` after every value reference so far: the last variables of both controller
/// FMUs.
pub fn extend_with_rest_and_aliases(
    variables: &mut Vec<Variable>,
    first: u32,
    inputs: &'static [&'static str],
    later_keys: &[&str],
) {
    variables.extend(self::variables(first, inputs));
    let next = after_last(variables);
    variables.extend(item_aliases(later_keys, next));
}

/// The six outputs, resolved once.
#[derive(Debug, Clone, Copy)]
pub struct RestOutputs {
    estimate: [RealVar; 3],
    flags: [BoolVar; 3],
}

impl RestOutputs {
    /// Resolves the variables [`variables`] declares.
    pub fn resolve(values: &Values) -> Self {
        Self {
            estimate: ["source_x", "source_y", "source_radius"].map(|name| values.real_var(name)),
            flags: ["at_rest", "source_known", "lost"].map(|name| values.bool_var(name)),
        }
    }

    /// Writes whether the controller rests and has lost the source, and its estimate.
    pub fn write(&self, values: &mut Values, phase: RestPhase, lost: bool, estimate: Option<SourceEstimate>) {
        let numbers = estimate.map_or([0.0; 3], |e| [e.x, e.y, e.radius]);
        for (var, x) in self.estimate.into_iter().zip(numbers) {
            values.set(var, x);
        }
        let flags = [phase == RestPhase::Resting, estimate.is_some(), lost];
        for (var, b) in self.flags.into_iter().zip(flags) {
            values.set_bool(var, b);
        }
    }
}
