//! `<ns>/esc/params`: a queryable that answers the robot's parameters (json) and accepts
//! validated updates of the tunable ones, `law.a` and `law.c`, as selector parameters
//! (`tb3_0/esc/params?law.c=20;law.a=0.01`); any other key is refused with the reason.

use crate::control::RobotControl;
use crate::node::lock;
use crate::session::{declare_error, SessionError};
use esc_core::Scenario;
use std::sync::{Arc, Mutex};
use zenoh::query::Queryable;
use zenoh::Wait;

/// The keys that may change while the robot runs.
pub const TUNABLE: &[&str] = &["law.a", "law.c"];

/// Applies `law.a=…;law.c=…` to `scenario` if every key is tunable and the result validates.
pub fn update(scenario: &Scenario, assignments: &[(String, String)]) -> Result<Scenario, String> {
    let mut overrides = Vec::new();
    for (key, raw) in assignments {
        if !TUNABLE.contains(&key.as_str()) {
            return Err(format!(
                "`{key}` = {raw}: not tunable while running (tunable: {})",
                TUNABLE.join(", ")
            ));
        }
        let value: f64 = raw
            .parse()
            .map_err(|_| format!("`{key}` = {raw}: not a number"))?;
        overrides.push((key.clone(), toml::Value::Float(value)));
    }
    scenario.with_overrides(overrides).map_err(|e| e.to_string())
}

/// The parameters as a json object.
pub fn describe(s: &Scenario, enabled: bool) -> String {
    let order = s.law.order.name();
    format!(
        "{{\"law.order\":\"{order}\",\"law.a\":{},\"law.c\":{},\"law.epsilon\":{},\"law.omega\":{},\
         \"law.kappa\":{},\"filter.enabled\":{},\"filter.e\":{},\"control.rate_hz\":{},\"enabled\":{enabled}}}",
        s.law.a, s.law.c, s.law.epsilon, s.law.omega, s.law.kappa, s.filter.enabled, s.filter.e, s.control.rate_hz
    )
}

pub async fn declare(
    session: &zenoh::Session,
    key: String,
    scenario: Scenario,
    control: Arc<Mutex<RobotControl>>,
) -> Result<Queryable<()>, SessionError> {
    let scenario = Mutex::new(scenario);
    session
        .declare_queryable(key.clone())
        .callback(move |query| {
            let assignments: Vec<(String, String)> = query
                .parameters()
                .iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect();
            let mut current = lock(&scenario);
            let answer = if assignments.is_empty() {
                Ok(current.clone())
            } else {
                update(&current, &assignments)
            };
            let sent = match answer {
                Ok(next) => {
                    let mut c = lock(&control);
                    c.controller.law.a = next.law.a;
                    c.controller.law.c = next.law.c;
                    let text = describe(&next, c.enabled);
                    *current = next;
                    query.reply(query.key_expr().clone(), text).wait()
                }
                Err(reason) => query.reply_err(reason).wait(),
            };
            if let Err(e) = sent {
                eprintln!("esc-node: params reply failed: {e}");
            }
        })
        .await
        .map_err(|e| declare_error(&key, e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use esc_core::preset;

    #[test]
    fn only_gains_change_and_are_validated() {
        let s = preset("table2").unwrap();
        let up = update(&s, &[("law.c".into(), "25".into())]).unwrap();
        assert_eq!(up.law.c, 25.0);
        let e = update(&s, &[("law.epsilon".into(), "0.1".into())]).unwrap_err();
        assert!(e.contains("law.epsilon") && e.contains("not tunable"), "{e}");
        let e = update(&s, &[("law.a".into(), "-1".into())]).unwrap_err();
        assert!(e.contains("law.a") && e.contains("-1"), "{e}");
        assert!(update(&s, &[("law.c".into(), "x".into())])
            .unwrap_err()
            .contains("not a number"));
        assert!(describe(&s, true).contains("\"law.c\":10"));
    }
}
