//! The paper's scenarios (SPEC §2), one preset each.

use super::{ControlMode, ObjectiveKind, Scenario, ScenarioError};
use crate::law::{Order, RestMode};
use crate::objective::LightProfile;
use crate::unicycle::Quantisation;

/// TurtleBot3 Burger: 0.22 m/s, 2.84 rad/s.
pub const BURGER_V_MAX: f64 = 0.22;
/// TurtleBot3 Burger's turn-rate limit, rad/s.
pub const BURGER_OMEGA_MAX: f64 = 2.84;

/// Name and one-line description of every preset, in the paper's order.
pub const PRESETS: &[(&str, &str)] = &[
    (
        "table1",
        "Table 1 simulation, third-order law: converges within ~20 s; v(0) = 705.724",
    ),
    (
        "table1-first-order",
        "Table 1 with the first-order law (Dürr et al.): not converged at 100 s",
    ),
    (
        "table2",
        "Table 2 experiment, third order, HPF e = 1, Burger limits, sampled at 100 Hz; v(0) = 0.2199",
    ),
    (
        "table2-burger",
        "Table 2's a, ε, Ω, e on a Burger with 0.01 truncation, tuned: 200 Hz, c = 55, error-feedback commands",
    ),
    (
        "table2-first-order",
        "Table 2 experiment with the first-order law, Burger limits, sampled at 100 Hz",
    ),
    (
        "table3",
        "Table 3 low-rate simulation (a = 0.1, ε = 0.075); v(0) = 5.5382",
    ),
    (
        "table4-light",
        "Table 4 light seeking: flat-top light field, HPF e = 6, Burger limits, sampled at 100 Hz",
    ),
    (
        "burger-light-flat",
        "Beyond the paper: the bounded law on a Burger seeking the flat-top light from 0.85 m, odometry at 50 Hz aged 5–25 ms",
    ),
    (
        "burger-light-gaussian",
        "Beyond the paper: the same on the Gaussian (locally quadratic) light, where the paper's law circles",
    ),
    (
        "burger-lamp",
        "Beyond the paper: the bounded law resting at a lamp 0.33 m up, read as integer ADC counts with σ = 10 counts of noise on every 50 Hz sample",
    ),
    (
        "burger-lamp-noisy",
        "burger-lamp with σ = 30 counts (a noisy ADC) and a 4 s rest window",
    ),
    ("ic-a", "Table 1 from (0.6, −1.251)"),
    ("ic-b", "Table 1 from (1.6, −2.6)"),
    ("ic-c", "Table 1 from (1.7552, −1.6126)"),
    ("far-ic", "Table 1 from (−0.3, −0.7), farther from the target"),
    (
        "noise-low",
        "Table 1 with Gaussian noise of variance 1e-2 on J (held 0.01 s, seed 1)",
    ),
    (
        "noise-medium",
        "Table 1 with Gaussian noise of variance 1.5e-2 on J (held 0.01 s, seed 1)",
    ),
    (
        "noise-high",
        "Table 1 with Gaussian noise of variance 2e-2 on J (held 0.01 s, seed 1)",
    ),
    ("delay-0.05", "Table 1 with a 0.05 s transport delay on J"),
    ("delay-0.1", "Table 1 with a 0.1 s transport delay on J"),
    ("delay-0.2", "Table 1 with a 0.2 s transport delay on J"),
];

fn table1() -> Scenario {
    Scenario::default()
}

/// Burger's limits and a 100 Hz sampled loop: ten samples per period of the third-order law's
/// fastest harmonic 3ω (10 Hz for Table 2). At 50 Hz the hold's half-sample lag costs that
/// harmonic 36° of phase and the Table 2 robot wanders away instead of closing in.
fn burger_sampled(mut s: Scenario) -> Scenario {
    s.robot.v_max = BURGER_V_MAX;
    s.robot.omega_max = BURGER_OMEGA_MAX;
    s.control.mode = ControlMode::Sampled;
    s.control.rate_hz = 100.0;
    s
}

fn table2(order: Order) -> Scenario {
    let mut s = Scenario::default();
    s.law.order = order;
    s.law.a = 0.01121;
    s.law.c = 10.0;
    s.law.epsilon = 0.2992;
    s.filter.enabled = true;
    s.filter.e = 1.0;
    s.sim.t_end = 1200.0;
    s.sim.output_interval = 0.1;
    burger_sampled(s)
}

/// TurtleBot3 commands are truncated to 0.01 m/s and 0.01 rad/s.
pub const BURGER_QUANTUM: f64 = 0.01;

/// Table 2 on a real Burger, with the gain and rate the esc-node closed-loop test uses: the
/// J-term near the target is far below the 0.01 quantum, so commands go out by error
/// feedback; 200 Hz and c = 55 close in fastest without losing the saturated far field.
fn table2_burger() -> Scenario {
    let mut s = table2(Order::Third);
    s.law.c = 55.0;
    s.robot.v_quantum = BURGER_QUANTUM;
    s.robot.omega_quantum = BURGER_QUANTUM;
    s.control.rate_hz = 200.0;
    s.control.quantisation = Quantisation::ErrorFeedback;
    // One integration step per sample, as the virtual robot steps in lockstep.
    s.sim.step = Some(0.005);
    s.sim.t_end = 900.0;
    s
}

fn table3() -> Scenario {
    let mut s = Scenario::default();
    s.law.a = 0.1;
    s.law.epsilon = 0.075;
    s
}

/// The light field is a model of ours (the paper measures it): a lamp at the paper's peak
/// (0.8035, −2.202), a 12-bit reading of 3000 in ambient light falling by 2000 at the lamp,
/// flat-top profile (quartic near the lamp, as the third-order law needs) of width 0.5 m.
/// From (1.3, −1.7), 0.71 m away, the robot reaches the lamp and circles it at ~0.13 m.
fn table4_light() -> Scenario {
    let mut s = Scenario::default();
    s.law.a = 0.006665;
    s.law.c = 0.001;
    s.law.epsilon = 0.1496;
    s.filter.enabled = true;
    s.filter.e = 6.0;
    s.objective.kind = ObjectiveKind::Light;
    s.objective.xd = 0.8035;
    s.objective.yd = -2.202;
    s.objective.ambient = 3000.0;
    s.objective.peak = 2000.0;
    s.objective.width = 0.5;
    s.objective.profile = LightProfile::FlatTop;
    s.robot.x0 = 1.3;
    s.robot.y0 = -1.7;
    s.sim.t_end = 600.0;
    s.sim.output_interval = 0.1;
    burger_sampled(s)
}

/// The bounded law on a Burger: A = 0.21 m/s (inside the firmware's 0.2108 m/s clamp),
/// ε = 0.5 s, κ = 0.6 ω, T_g = 1 s, Ω = 1 rad/s, control at 50 Hz with error-feedback
/// commands, the light read from the pose of odometry at 50 Hz that is 5–25 ms old, from
/// 0.85 m (the direction of Table 4's start).
fn burger_light(profile: LightProfile) -> Scenario {
    let mut s = table4_light();
    s.law.order = Order::Bounded;
    s.law.epsilon = 0.5;
    s.law.omega = 1.0;
    s.law.speed_amplitude = 0.21;
    s.law.phase_gain = 0.6 * 2.0 * std::f64::consts::PI / s.law.epsilon;
    s.law.gradient_time = 1.0;
    s.filter.enabled = false;
    s.objective.profile = profile;
    let (dx, dy) = (1.3 - s.objective.xd, -1.7 - s.objective.yd);
    let scale = 0.85 / dx.hypot(dy);
    s.robot.x0 = s.objective.xd + scale * dx;
    s.robot.y0 = s.objective.yd + scale * dy;
    s.robot.v_quantum = BURGER_QUANTUM;
    s.robot.omega_quantum = BURGER_QUANTUM;
    s.control.rate_hz = 50.0;
    s.control.quantisation = Quantisation::ErrorFeedback;
    s.measurement.sample_rate_hz = 50.0;
    s.measurement.delay = 0.005;
    s.measurement.delay_jitter = 0.02;
    s.sim.t_end = 300.0;
    s
}

/// The Burger of [`burger_light`] at a lamp above Table 4's peak (≈ 1000 counts below it,
/// ≈ 3000 at the start 0.85 m away): a GL5528's 25 ms lag, per-sample Gaussian noise of
/// `sigma` counts, integer counts, and the rest supervisor on.
/// The lamp read with noise σ (counts); the rest window grows with σ as the lock-in bound
/// σ / (d H √(f τ)) asks: τ = 4 s at σ = 30 held all 100 seeds within 0.07 m, τ = 2 s left
/// them up to 0.1 m away.
///
/// The law is tuned for a moving lamp: ε = 0.75 s, κ = 2 ω and Ω = 2 rad/s follow a lamp
/// moving at 0.03 m/s within 0.1 m (16 of 16 seeds; ε = 0.5 s, κ = 0.6 ω, Ω = 1 rad/s fell
/// 0.5 m behind and lost it), and rest in half the time. A higher gain (κ ≥ 2.2 ω) lost the
/// lamp in a third of the seeds.
///
/// It settles once the gradient has fallen to a tenth of the steepest its search measured
/// (z below 1 % of z's peak, 14 on `burger-lamp`) and decays with T_d = 1 s: at rest 20.2 s
/// into the run, where at the noise floor with T_d = 2 s it rested at 30.0 s, the robot
/// hovering 5–9 mm from the lamp for 9 s while z flickered about 6 (100 seeds: median 21.1 s,
/// largest 28.0 s, against 29.6 s and 45.9 s). With σ = 30 the resolution changed nothing
/// over 100 seeds (z's peak stays below 600): the noise floor decides.
fn burger_lamp(sigma: f64) -> Scenario {
    let mut s = burger_light(LightProfile::Gaussian);
    s.law.epsilon = 0.75;
    s.law.phase_gain = 2.0 * 2.0 * std::f64::consts::PI / s.law.epsilon;
    s.law.omega = 2.0;
    s.objective.kind = ObjectiveKind::Lamp;
    s.measurement.lag = 0.025;
    s.measurement.noise_variance = sigma * sigma;
    s.measurement.noise_sample_time = 0.0;
    s.measurement.quantum = 1.0;
    s.law.rest = RestMode::Auto;
    s.law.rest_window = if sigma > 10.0 { 4.0 } else { 2.0 };
    s.law.rest_resolution = 0.1;
    s.law.rest_decay = 1.0;
    s
}

/// [`burger_light`] on the Gaussian light, whose readings' noise floor lies 0.2 mm from it:
/// with `law.rest = "auto"` it settles once the gradient has fallen to 3 % of the steepest and
/// decays with T_d = 1 s, at rest 21.2 s after the start, 2.7 mm from the light (30.1 s and
/// 0.2 mm at the noise floor with T_d = 2 s). The flat-top light keeps the noise floor: its
/// gradient falls as r³, so 3 % of the steepest lies 0.12 m out.
fn burger_light_gaussian() -> Scenario {
    let mut s = burger_light(LightProfile::Gaussian);
    s.law.rest_resolution = 0.03;
    s.law.rest_decay = 1.0;
    s
}

fn from(x0: f64, y0: f64) -> Scenario {
    let mut s = Scenario::default();
    s.robot.x0 = x0;
    s.robot.y0 = y0;
    s
}

fn noisy(variance: f64) -> Scenario {
    let mut s = Scenario::default();
    s.measurement.noise_variance = variance;
    s
}

fn delayed(delay: f64) -> Scenario {
    let mut s = Scenario::default();
    s.measurement.delay = delay;
    s
}

/// The preset of this name.
pub fn preset(name: &str) -> Result<Scenario, ScenarioError> {
    Ok(match name {
        "table1" => table1(),
        "table1-first-order" => {
            let mut s = table1();
            s.law.order = Order::First;
            s
        }
        "table2" => table2(Order::Third),
        "table2-burger" => table2_burger(),
        "table2-first-order" => table2(Order::First),
        "table3" => table3(),
        "table4-light" => table4_light(),
        "burger-light-flat" => burger_light(LightProfile::FlatTop),
        "burger-light-gaussian" => burger_light_gaussian(),
        "burger-lamp" => burger_lamp(10.0),
        "burger-lamp-noisy" => burger_lamp(30.0),
        "ic-a" => from(0.6, -1.251),
        "ic-b" => from(1.6, -2.6),
        "ic-c" => from(1.7552, -1.6126),
        "far-ic" => from(-0.3, -0.7),
        "noise-low" => noisy(1e-2),
        "noise-medium" => noisy(1.5e-2),
        "noise-high" => noisy(2e-2),
        "delay-0.05" => delayed(0.05),
        "delay-0.1" => delayed(0.1),
        "delay-0.2" => delayed(0.2),
        other => return Err(ScenarioError::UnknownPreset(other.to_string())),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_preset_exists_and_is_valid() {
        for (name, _) in PRESETS {
            let s = preset(name).unwrap();
            s.validate().unwrap();
            assert_eq!(Scenario::from_toml(&s.to_toml()).unwrap(), s, "{name}");
        }
        assert!(preset("table9").is_err());
    }
}
