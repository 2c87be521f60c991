//! The paper's closed loop written straight from its equation (sin/cos at every evaluation),
//! as an independent reference for the engine.

use esc_core::objective::{Field, Objective};
use esc_core::Scenario;
use nalgebra::Vector2;
use std::f64::consts::PI;

/// `ż = v (cos Ωt, sin Ωt)` with `v = 2 (2π/ε)^(3/4) (3 c J sin(6πt/ε) + a cos(2πt/ε))`.
pub fn paper_third_order(s: &Scenario) -> impl Fn(f64, &Vector2<f64>) -> Vector2<f64> {
    let field: Objective = s.objective();
    let (a, c, eps, omega) = (s.law.a, s.law.c, s.law.epsilon, s.law.omega);
    move |t, z| {
        let j = field.value(z[0], z[1]);
        let v = 2.0
            * (2.0 * PI / eps).powf(0.75)
            * (3.0 * c * j * (6.0 * PI * t / eps).sin() + a * (2.0 * PI * t / eps).cos());
        Vector2::new(v * (omega * t).cos(), v * (omega * t).sin())
    }
}
