//! `esc tune`: a design for a robot, an objective and a wanted convergence time, verified by
//! simulating it.

use crate::check::{format_report, status_word};
use crate::source::ScenarioSource;
use anyhow::{bail, Context, Result};
use esc_core::law::{Order, RestMode};
use esc_core::objective::Field;
use esc_core::scenario::ControlMode;
use esc_core::simulate::Summary;
use esc_core::tuning::{self, Proposal, RestDesign, RestRequest, TuneRequest, LOCK_IN_MARGIN};
use esc_core::Scenario;
use rayon::prelude::*;
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

/// Propose a, c, ε, Ω (and the filter) for a robot, then verify them in simulation.
///
/// The robot, the objective and the control loop come from the scenario (table1 by default);
/// the options below override them. Two laws (--law): `bounded`, the default, whose design
/// needs no model of J, no start distance and no exact delay, and `third`, the paper's, for a
/// quartic J, a known J(0) and a delay known exactly:
///   1. ω the largest with ω τ_eff (1 + u) ≤ 0.72 rad, at most 2π/ε_min and 25 samples a
///      period when sampled (a continuous scenario is sampled at 100 samples a period);
///   2. Ω = min(5 rad/s, ω/20, robot.omega_max/2), A = min(0.2 m · Ω, 0.95 robot.v_max);
///   3. κ = 0.3 ω, T_g = 1.5/Ω, increments clipped at 4 G Δt (held noise cannot kick φ).
///
/// The third-order method:
///   1. τ_eff = --delay (+ half a control period when sampled); ε_min = --epsilon, and at least
///      10 samples per period of 3ω when sampled.
///   2. ε = 2 τ_eff/k, the smallest such ε ≥ ε_min (ε = 6 τ_eff when τ_eff < ε_min/2, ε_min
///      when τ_eff ≤ ε_min/6), and law.delay_compensation = τ_eff: the averaged terms the delay
///      adds (∝ sin 3ωτ and sin 2ωτ) vanish and the bracket's own term is restored.
///   3. The averaged rate scales with k = 24 c a³: Ω/k is set where the averaged model's rate
///      per unit k is largest (above Theorem 1's bound), and k so that the rate reaches
///      ln(d0/0.01)/--time, reduced when Ω would exceed robot.omega_max or the peak speed
///      2 ω^(3/4) (a + 3 c J(0)) would exceed 95% of robot.v_max.
///   4. a⁴ = 3 J(0) k/8 (the smallest peak speed for that k), raised if the speed quantum would
///      exceed a tenth of the dither; c = k/(24 a³).
///   5. A constant offset in J gets the high-pass filter with e = ω/20, started at the first
///      reading.
///
/// Rest (--rest auto, or a scenario with law.rest = auto; the bounded law): the robot stands
/// still --stand seconds at its start and σ of its readings (from their second differences,
/// as the rest supervisor measures it) sets law.rest_window τ, the shortest with the lock-in
/// bound σ/(|∇J| d √(f τ)) at a sixth of --rest-tolerance (d = A/ω; |∇J| the field's least
/// gradient a sixth of the tolerance from the source), and at least 4 dither periods, and long
/// enough that the weakest gradient between the tolerance and twice the start's distance stands
/// clear of the noise (|∇J|² d² f τ/σ² ≥ 25, the supervisor's threshold of a clear gradient: a
/// robot must not settle on the way); law.rest_decay = 4 dither periods.
///
/// Writes the design as a scenario file (--out), checks it, and simulates it (sampled,
/// saturated and delayed as the scenario says) to report time_to_0.01 (with law.rest = auto:
/// the time to rest and the distance it rests at). It then runs the design from 16 other
/// starts, 8 directions at the start's distance and 8 at twice it (the robot does not know how
/// far the source is), and reports how many converge. The exit status is 1 when the verifying
/// run from the scenario's start does not converge.
#[derive(clap::Args)]
#[command(verbatim_doc_comment)]
pub struct TuneArgs {
    #[command(flatten)]
    pub source: ScenarioSource,

    /// Loop delay τ on the measurement, s [default: the scenario's measurement.delay]
    #[arg(long, value_name = "SECONDS")]
    pub delay: Option<f64>,

    /// Wanted time to within 0.01 m of the target, s
    #[arg(long, value_name = "SECONDS", default_value_t = 20.0)]
    pub time: f64,

    /// Smallest dither period ε the hardware admits, s [default: the scenario's law.epsilon
    /// when continuous; 30/control.rate_hz when sampled]
    #[arg(long, value_name = "SECONDS")]
    pub epsilon: Option<f64>,

    /// Speed limit of the robot, m/s (robot.v_max)
    #[arg(long, value_name = "M/S")]
    pub v_max: Option<f64>,

    /// Turn-rate limit of the robot, rad/s (robot.omega_max)
    #[arg(long, value_name = "RAD/S")]
    pub omega_max: Option<f64>,

    /// Control rate, Hz: the loop is then sampled (control.mode = sampled, control.rate_hz)
    #[arg(long, value_name = "HZ")]
    pub rate_hz: Option<f64>,

    /// Speed-command quantum, m/s (robot.v_quantum)
    #[arg(long, value_name = "M/S")]
    pub v_quantum: Option<f64>,

    /// J at the start: scales the quartic's coefficients so that J(x0, y0) is this
    #[arg(long, value_name = "J")]
    pub j0: Option<f64>,

    /// The law to design: bounded or third (the paper's) [default: bounded]
    #[arg(long, value_name = "LAW", value_parser = parse_law)]
    pub law: Option<Order>,

    /// u: the true delay may be anywhere in [(1 − u) τ, (1 + u) τ]; the design (bounded) holds
    /// there and is verified at both ends
    #[arg(long, value_name = "FRACTION", default_value_t = 0.0)]
    pub delay_uncertainty: f64,

    /// Where to write the design as a scenario file
    #[arg(long, value_name = "FILE.toml", default_value = "tuned.toml")]
    pub out: PathBuf,

    /// Do not simulate the design
    #[arg(long)]
    pub no_verify: bool,

    /// Propose the rest settings (auto) or not (off) [default: the scenario's law.rest]
    #[arg(long, value_name = "MODE", value_parser = parse_rest)]
    pub rest: Option<RestMode>,

    /// With --rest auto: how long the robot stands still at its start to measure its noise, s
    #[arg(long, value_name = "SECONDS", default_value_t = 10.0)]
    pub stand: f64,

    /// With --rest auto: how far from the source the robot may rest, m (verifying runs count
    /// as converged when they rest within it)
    #[arg(long, value_name = "METRES", default_value_t = 0.05)]
    pub rest_tolerance: f64,
}

pub fn run(args: TuneArgs) -> Result<()> {
    let (name, base) = base_scenario(&args)?;
    let request = tune_request(&args, &base);
    let proposal = tuning::tune(&base, &request)?;
    let s = &proposal.scenario;
    std::fs::write(&args.out, s.to_toml()).with_context(|| format!("writing {}", args.out.display()))?;

    let mut text = describe(&name, &request, &proposal);
    add_line(&mut text, format!("  wrote {}", args.out.display()));
    let report = tuning::check(s);
    text.push_str(&format_report("  check", &report));
    let mut converged = true;
    if !args.no_verify {
        converged = verify_delays(s, &request, args.rest_tolerance, &mut text)?;
        verify_starts(s, args.rest_tolerance, &mut text)?;
        add_line(
            &mut text,
            format!(
                "  repeat: esc simulate --scenario {} (check status: {})",
                args.out.display(),
                status_word(report.status)
            ),
        );
    }
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    if !converged {
        bail!(
            "the verifying simulation did not converge within {} s",
            s.sim.t_end
        );
    }
    Ok(())
}

/// The scenario with the robot options and --j0 applied, and its name.
fn base_scenario(args: &TuneArgs) -> Result<(String, Scenario)> {
    let (name, scenario) = args.source.resolve()?;
    let mut set = Vec::new();
    let mut push = |key: &str, value: Option<f64>| {
        if let Some(v) = value {
            set.push(format!("{key}={v:?}"));
        }
    };
    push("robot.v_max", args.v_max);
    push("robot.omega_max", args.omega_max);
    push("robot.v_quantum", args.v_quantum);
    push("control.rate_hz", args.rate_hz);
    if args.rate_hz.is_some() {
        set.push("control.mode=\"sampled\"".to_string());
    }
    let mut base = scenario.with_assignments(&set).context("in the robot options")?;
    if let Some(j0) = args.j0 {
        let j = base.objective().value(base.robot.x0, base.robot.y0) - base.objective.offset;
        if !(j0.is_finite() && j0 > 0.0 && j > 0.0) {
            bail!("--j0 = {j0}: must be a finite number > 0, and the start must not be the target");
        }
        base.objective.c1 *= j0 / j;
        base.objective.c2 *= j0 / j;
    }
    Ok((name, base))
}

fn tune_request(args: &TuneArgs, base: &Scenario) -> TuneRequest {
    let rest = args.rest.unwrap_or(base.law.rest);
    TuneRequest {
        delay: args.delay.unwrap_or(base.measurement.delay),
        convergence_time: args.time,
        epsilon_min: args.epsilon.unwrap_or(match base.control.mode {
            ControlMode::Continuous => base.law.epsilon,
            ControlMode::Sampled => f64::MIN_POSITIVE,
        }),
        delay_uncertainty: args.delay_uncertainty,
        law: args.law,
        rest: (rest == RestMode::Auto).then_some(RestRequest {
            stand: args.stand,
            tolerance: args.rest_tolerance,
        }),
    }
}

/// The design's report: the law's gains, the filter, the rate and the rest settings.
fn describe(name: &str, request: &TuneRequest, proposal: &Proposal) -> String {
    let mut text = String::new();
    add_line(
        &mut text,
        format!(
            "{name}: design for τ = {} s (effective {:.6} s), wanted time to 0.01 m {} s",
            request.delay, proposal.effective_delay, request.convergence_time
        ),
    );
    add_line(&mut text, describe_law(proposal));
    add_line(
        &mut text,
        match proposal.filter_e {
            Some(e) => format!("  filter: on, e = {e:.4} rad/s (ω/20), h0 = J(x0, y0)/e"),
            None => "  filter: off (J has no offset)".to_string(),
        },
    );
    add_line(
        &mut text,
        format!(
            "  {} {:.4} /s (wanted {:.4} /s): predicted time to 0.01 m {}",
            match &proposal.bounded {
                Some(b) => format!("drift {:.4} m/s, equivalent rate", b.drift_speed),
                None => "averaged rate".to_string(),
            },
            proposal.rate,
            proposal.wanted_rate,
            proposal
                .predicted_time
                .map_or("none".to_string(), |t| format!("{t:.2} s"))
        ),
    );
    if let Some(why) = &proposal.limited_by {
        add_line(&mut text, format!("  slower than wanted: limited by {why}"));
    }
    if let Some(rest) = &proposal.rest {
        add_line(&mut text, describe_rest(rest, request));
    }
    text
}

fn describe_law(proposal: &Proposal) -> String {
    match &proposal.bounded {
        Some(b) => format!(
            "  law.order = bounded: law.epsilon = {:.6e} s (ε_min {:.4e}), law.omega = {:.6} rad/s, \
             law.speed_amplitude = {:.6} m/s, law.phase_gain = {:.6}, law.gradient_time = {:.6} s, \
             law.increment_clip = {}, control.rate_hz = {:.6} Hz; ω τ_eff (1 + {}) = {:.3} rad",
            proposal.epsilon,
            proposal.epsilon_min,
            proposal.omega,
            b.speed_amplitude,
            b.phase_gain,
            b.gradient_time,
            b.increment_clip,
            b.control_rate_hz,
            b.delay_uncertainty,
            b.worst_phase_lag
        ),
        None => format!(
            "  law.a = {:.6e}, law.c = {:.6e}, law.epsilon = {:.6e} s (ε_min {:.4e}), law.omega = {:.6} rad/s, \
             law.delay_compensation = {:.6e} s\n{THIRD_ORDER_LIMITS}",
            proposal.a, proposal.c, proposal.epsilon, proposal.epsilon_min, proposal.omega, proposal.delay_compensation
        ),
    }
}

fn describe_rest(rest: &RestDesign, request: &TuneRequest) -> String {
    let tolerance = request.rest.map_or(f64::NAN, |r| r.tolerance);
    format!(
        "  rest: stood still {} s at the start ({} readings): σ = {:.4e}; law.rest = auto, \
         law.rest_window = {:.4} s, law.rest_decay = {:.4} s ({}); the lock-in bound σ/(H d √(f τ)) is \
         {:.4e} m with d = {:.4e} m and |∇J| = {:.4e} at {:.4} m (a {LOCK_IN_MARGIN}th of the tolerance {tolerance} m)",
        rest.stood,
        rest.readings,
        rest.noise_sigma,
        rest.window,
        rest.decay,
        rest.limited_by
            .as_deref()
            .map_or("τ from the noise".to_string(), |why| format!("τ limited by {why}")),
        rest.lock_in_bound,
        rest.dither_displacement,
        rest.gradient,
        tolerance / LOCK_IN_MARGIN,
    )
}

/// Simulates `s` at the request's delay, and at both ends of its uncertainty; true when every
/// run converged.
fn verify_delays(s: &Scenario, request: &TuneRequest, tolerance: f64, text: &mut String) -> Result<bool> {
    let u = request.delay_uncertainty;
    let delays: Vec<f64> = if u > 0.0 {
        vec![
            (1.0 - u) * request.delay,
            request.delay,
            (1.0 + u) * request.delay,
        ]
    } else {
        vec![request.delay]
    };
    let mut converged = true;
    for delay in delays {
        let mut run = s.clone();
        run.measurement.delay = delay;
        converged &= verify(&run, tolerance, text)?;
    }
    Ok(converged)
}

/// What `--law third` cannot promise, printed with its design.
const THIRD_ORDER_LIMITS: &str =
    "  the paper's third-order law: the design assumes a quartic J, the start's J(0) and an \
exactly known delay; from other starts, or with the delay off by its jitter, it may not converge \
(the starts below say how often it does); without --law, esc tune designs the bounded law, which \
needs none of these";

/// Whether a run reached the source: at rest within `tolerance` with `law.rest = "auto"`, else
/// its orbit centre within 0.01 m.
fn converged(s: &Scenario, summary: &Summary, tolerance: f64) -> bool {
    if summary.diverged {
        return false;
    }
    match s.law.rest {
        RestMode::Auto => summary.rest_distance.is_some_and(|d| d <= tolerance),
        RestMode::Off => summary.time_to_tolerance.is_some(),
    }
}

/// Runs `s` from 8 directions at the start's distance from the target and 8 at twice it (with
/// twice the time), in parallel, and reports how many converge.
fn verify_starts(s: &Scenario, tolerance: f64, text: &mut String) -> Result<()> {
    let (tx, ty) = s.objective().target();
    let distance = (s.robot.x0 - tx).hypot(s.robot.y0 - ty);
    let starts: Vec<Scenario> = [1.0, 2.0]
        .into_iter()
        .flat_map(|scale| (0..8).map(move |k| (scale, f64::from(k) * std::f64::consts::TAU / 8.0)))
        .map(|(scale, angle)| {
            let mut run = s.clone();
            run.robot.x0 = tx + scale * distance * angle.cos();
            run.robot.y0 = ty + scale * distance * angle.sin();
            run.sim.t_end *= scale;
            run
        })
        .collect();
    let results = starts
        .par_iter()
        .map(|run| Ok(converged(run, &esc_core::run(run, |_| {})?, tolerance)))
        .collect::<Result<Vec<bool>>>()?;
    let count = |half: &[bool]| half.iter().filter(|&&c| c).count();
    add_line(text, format!(
        "  from other starts (8 directions each, t_end scaled with the distance): {}/8 converged at {distance:.3} m, {}/8 at {:.3} m",
        count(&results[..8]),
        count(&results[8..]),
        2.0 * distance
    ));
    Ok(())
}

/// Simulates `s` and reports it; true when it converged.
fn verify(s: &Scenario, tolerance: f64, text: &mut String) -> Result<bool> {
    let started = Instant::now();
    let summary = esc_core::run(s, |_| {})?;
    let wall = started.elapsed().as_secs_f64();
    if s.law.rest == RestMode::Auto {
        add_line(text, format!(
            "  at rest (law.rest = auto): time_to_rest = {}, rest_distance = {} (a run converges when it rests within {tolerance} m)",
            summary.time_to_rest.map_or("null".to_string(), |t| format!("{t} s")),
            summary.rest_distance.map_or("null".to_string(), |d| format!("{d:.3e} m")),
        ));
    }
    add_line(text, format!(
        "  verified ({}, measurement.delay = {} s, t_end = {} s, {:.2} s wall): time_to_0.01 = {}, final distance {:.3e} m, diverged: {}",
        match s.control.mode {
            ControlMode::Continuous => "continuous".to_string(),
            ControlMode::Sampled => format!("sampled at {} Hz", s.control.rate_hz),
        },
        s.measurement.delay,
        s.sim.t_end,
        wall,
        summary
            .time_to_tolerance
            .map_or("null".to_string(), |t| format!("{t} s")),
        summary.final_distance,
        summary.diverged
    ));
    Ok(converged(s, &summary, tolerance))
}

fn parse_law(text: &str) -> Result<Order, String> {
    match text {
        "bounded" => Ok(Order::Bounded),
        "third" => Ok(Order::Third),
        other => Err(format!("`{other}`: esc tune designs `third` or `bounded`")),
    }
}

fn parse_rest(text: &str) -> Result<RestMode, String> {
    match text {
        "auto" => Ok(RestMode::Auto),
        "off" => Ok(RestMode::Off),
        other => Err(format!("`{other}`: --rest is `auto` or `off`")),
    }
}

fn add_line(text: &mut String, line: String) {
    text.push_str(&line);
    text.push('\n');
}
