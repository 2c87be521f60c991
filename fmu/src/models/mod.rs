//! One adapter per FMU over the core: its variable table and its running model.

pub mod esc_controller;
pub mod esc_unicycle;
pub mod objective;
pub mod rest_outputs;
pub mod scenario_parameters;
pub mod unicycle;

use crate::model::ModelInfo;

/// Every FMU this library implements.
pub fn all() -> Vec<ModelInfo> {
    vec![
        esc_unicycle::info(),
        esc_controller::info(),
        unicycle::info(),
        objective::info(),
    ]
}

/// Every model an instance can be made of: those of [`all`] and the EscController of
/// `EscLoop.ssp`, whose start values (and so whose GUID) are Table 1's.
pub fn instantiable() -> Vec<ModelInfo> {
    let mut models = all();
    models.push(esc_controller::loop_info());
    models
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{restore_state, start_values, Causality, Value, Values};

    /// Every model builds from its start values (each adapter resolves its variables by name
    /// there, so a misspelt name fails here), computes finite outputs, and restores what it
    /// saved; EscUnicycle also with the external objective.
    #[test]
    fn every_model_builds_steps_and_round_trips_its_state() {
        for info in all() {
            for external in [false, true] {
                let mut data = start_values(&info.variables);
                let flag = info
                    .variables
                    .iter()
                    .position(|v| v.name == "use_external_objective");
                match (flag, external) {
                    (Some(i), true) => data[i] = Value::Boolean(true),
                    (None, true) => continue,
                    _ => {}
                }
                let mut values = Values {
                    variables: &info.variables,
                    data: &mut data,
                };
                let mut running =
                    (info.build)(&values).unwrap_or_else(|e| panic!("{}: {e}", info.identifier));
                running.step(&values, 0.0, info.experiment.step).unwrap();
                running.outputs(&mut values, info.experiment.step);
                for (v, x) in values.variables.iter().zip(values.data.iter()) {
                    if let (Causality::Output, Value::Real(x)) = (v.causality, x) {
                        assert!(x.is_finite(), "{}: {} = {x}", info.identifier, v.name);
                    }
                }
                let saved = running.save();
                let mut copy = running.boxed_clone();
                copy.restore(&saved).unwrap();
                assert_eq!(copy.save(), saved, "{}", info.identifier);
                assert!(restore_state::<u8>(&saved[..saved.len() - 1]).is_err());
            }
        }
    }
}
