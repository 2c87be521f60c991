//! The section structs `[law] [filter] [objective] [measurement] [robot] [control] [sim]`, their
//! defaults (Table 1) and the scenario they make up.

use crate::law::rest::RestMode;
use crate::law::Order;
use crate::objective::{LightProfile, MotionKind};
use crate::unicycle::Quantisation;
use serde::{Deserialize, Serialize};

/// `[law]`: the velocity law of paper section 2.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LawSection {
    /// `third` (condition C3) or `first` (condition C1).
    pub order: Order,
    /// Dither gain a (`g2 = a`).
    pub a: f64,
    /// Feedback gain c (`g1 = c·J̃`).
    pub c: f64,
    /// Dither period ε, s (the dither frequency is ω = 2πκ/ε).
    pub epsilon: f64,
    /// Constant turn rate Ω of the unicycle, rad/s.
    pub omega: f64,
    /// Integer frequency multiplier κ.
    pub kappa: u32,
    /// Delay compensation τc, s: the feedback harmonic is evaluated at t − τc (0: none).
    pub delay_compensation: f64,
    /// `bounded`: the speed amplitude A, m/s (|v| ≤ A).
    pub speed_amplitude: f64,
    /// `bounded`: the phase gain κ, rad per normalised change of J (0: 0.3 ω).
    pub phase_gain: f64,
    /// `bounded`: T_g, the time constant of the running mean of |dJ/dt|, s.
    pub gradient_time: f64,
    /// `bounded`: G_min, the floor of that mean, J/s (0: none).
    pub gradient_floor: f64,
    /// `bounded`: each ΔJ is clipped to ±(this × G Δt) before it enters G and φ, so that a
    /// jump of held noise kicks the phase by at most this × κΔt (0: no clip).
    pub increment_clip: f64,
    /// `off`: the law dithers forever; `auto`: it comes to rest at the source and restarts
    /// when the readings change ([`crate::law::rest`]).
    pub rest: RestMode,
    /// The rest supervisor's averaging time τ, s.
    pub rest_window: f64,
    /// The time constant with which the speed decays to rest, s.
    pub rest_decay: f64,
    /// ρ: settle once the gradient has fallen to this share of the steepest the search
    /// measured (0: only once it is lost in the noise).
    pub rest_resolution: f64,
}

impl Default for LawSection {
    fn default() -> Self {
        Self {
            order: Order::Third,
            a: 0.5,
            c: 0.5,
            epsilon: 0.001,
            omega: 1.4,
            kappa: 1,
            delay_compensation: 0.0,
            speed_amplitude: 1.0,
            phase_gain: 0.0,
            gradient_time: 1.0,
            gradient_floor: 0.0,
            increment_clip: 0.0,
            rest: RestMode::Off,
            rest_window: 2.0,
            rest_decay: 2.0,
            rest_resolution: 0.0,
        }
    }
}

/// `[filter]`: the optional high-pass filter `J̃ = J − e h`, `ḣ = J − e h`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FilterSection {
    /// Whether the filter is in the loop.
    pub enabled: bool,
    /// Filter constant e, rad/s.
    pub e: f64,
    /// Initial filter state h(0).
    pub h0: f64,
}

impl Default for FilterSection {
    fn default() -> Self {
        Self {
            enabled: false,
            e: 1.0,
            h0: 0.0,
        }
    }
}

/// Which objective `[objective]` describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObjectiveKind {
    /// `C1 (x−xd)⁴ + C2 (y−yd)⁴`, the paper's objective.
    Quartic,
    /// `C1 (x−xd)² + C2 (y−yd)²`.
    Quadratic,
    /// `C1 (x−xd)^m + C2 (y−yd)^m` with m = `power`.
    Power,
    /// A light sensor's reading around a lamp.
    Light,
    /// A lamp above the floor read by a photoresistor into an ADC ([`crate::objective::Lamp`]).
    Lamp,
}

/// `[objective]`: J(x, y); `xd, yd` is the minimiser (the lamp for `light`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ObjectiveSection {
    /// Which objective.
    pub kind: ObjectiveKind,
    /// Coefficient C1 of the x term (not for `light`).
    pub c1: f64,
    /// Coefficient C2 of the y term (not for `light`).
    pub c2: f64,
    /// Minimiser x (the lamp for `light`), m.
    pub xd: f64,
    /// Minimiser y (the lamp for `light`), m.
    pub yd: f64,
    /// Even power m of `kind = "power"` (2, 4, 6 or 8).
    pub power: u32,
    /// Added to J (a sensor's constant reading).
    pub offset: f64,
    /// `light`: the reading far from the lamp.
    pub ambient: f64,
    /// `light`: how far the reading falls at the lamp.
    pub peak: f64,
    /// `light`: the radius scale σ of the lit spot, m.
    pub width: f64,
    /// `light`: `flat-top` (quartic near the lamp) or `gaussian` (quadratic).
    pub profile: LightProfile,
    /// lamp: its height h above the sensor, m.
    pub lamp_height: f64,
    /// lamp: its Lambertian order m (0: isotropic).
    pub lambertian_order: f64,
    /// lamp: the photoresistor's exponent γ in R ∝ E^(−γ).
    pub photo_gamma: f64,
    /// lamp: the divider's fixed resistor over the photoresistor's resistance below the lamp.
    pub divider_ratio: f64,
    /// lamp: the ADC's resolution in bits.
    pub adc_bits: u32,
    /// How the minimiser moves during the run.
    pub motion: MotionKind,
    /// When the motion starts (the step's time), s.
    pub motion_start: f64,
    /// When the ramp stops, s.
    pub motion_end: f64,
    /// step: the jump along x, m.
    pub motion_dx: f64,
    /// step: the jump along y, m.
    pub motion_dy: f64,
    /// ramp: the velocity along x, m/s.
    pub motion_vx: f64,
    /// ramp: the velocity along y, m/s.
    pub motion_vy: f64,
}

impl Default for ObjectiveSection {
    fn default() -> Self {
        Self {
            kind: ObjectiveKind::Quartic,
            c1: 1.0,
            c2: 1.0,
            xd: 1.0,
            yd: -2.0,
            power: 4,
            offset: 0.0,
            ambient: 3000.0,
            peak: 2000.0,
            width: 0.5,
            profile: LightProfile::FlatTop,
            lamp_height: 0.33,
            lambertian_order: 0.0,
            photo_gamma: 0.7,
            divider_ratio: 3.095,
            adc_bits: 12,
            motion: MotionKind::None,
            motion_start: 0.0,
            motion_end: 0.0,
            motion_dx: 0.0,
            motion_dy: 0.0,
            motion_vx: 0.0,
            motion_vy: 0.0,
        }
    }
}

/// `[measurement]`: delay, noise and quantisation between J and the controller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MeasurementSection {
    /// Variance of the zero-mean Gaussian noise added to J.
    pub noise_variance: f64,
    /// Each noise draw is held this long, s (the paper does not say; 0.01 s is ten Table 1 dither periods).
    pub noise_sample_time: f64,
    /// Seed of the noise (and of the sensor's random ages).
    pub seed: u64,
    /// Transport delay τ on J, s (any τ ≥ 0; J(0) is seen before τ).
    pub delay: f64,
    /// J is rounded to a multiple of this (0: off).
    pub quantum: f64,
    /// The sensor's own rate, Hz (0: J is seen continuously): each sample is held until the
    /// next, as odometry at 50 Hz.
    pub sample_rate_hz: f64,
    /// With `sample_rate_hz`: each sample's age is `delay + U(0, delay_jitter)`, s.
    pub delay_jitter: f64,
    /// The sensor's first-order lag (time constant), s (0: none).
    pub lag: f64,
}

impl Default for MeasurementSection {
    fn default() -> Self {
        Self {
            noise_variance: 0.0,
            noise_sample_time: 0.01,
            seed: 1,
            delay: 0.0,
            quantum: 0.0,
            sample_rate_hz: 0.0,
            delay_jitter: 0.0,
            lag: 0.0,
        }
    }
}

/// `[robot]`: initial pose and command limits (`inf` and 0 disable a limit and a quantum).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotSection {
    /// Initial x, m.
    pub x0: f64,
    /// Initial y, m.
    pub y0: f64,
    /// Initial heading θ0, rad.
    pub theta0: f64,
    /// Speed limit, m/s (`inf`: none).
    pub v_max: f64,
    /// Turn-rate limit, rad/s (`inf`: none).
    pub omega_max: f64,
    /// Speed commands are truncated to multiples of this, m/s (TurtleBot3: 0.01).
    pub v_quantum: f64,
    /// Turn-rate commands are truncated to multiples of this, rad/s (TurtleBot3: 0.01).
    pub omega_quantum: f64,
}

impl Default for RobotSection {
    fn default() -> Self {
        Self {
            x0: 1.6,
            y0: -1.4,
            theta0: 0.0,
            v_max: f64::INFINITY,
            omega_max: f64::INFINITY,
            v_quantum: 0.0,
            omega_quantum: 0.0,
        }
    }
}

/// How the law reaches the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ControlMode {
    /// The law evaluated inside the integrator (the paper's simulations).
    Continuous,
    /// The law evaluated at `rate_hz`, commands held in between (the robot).
    Sampled,
}

/// `[control]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControlSection {
    /// Continuous or sampled control.
    pub mode: ControlMode,
    /// Control rate of the sampled mode, Hz.
    pub rate_hz: f64,
    /// How sampled commands meet the robot's quanta: `truncate` or `error-feedback`.
    pub quantisation: Quantisation,
}

impl Default for ControlSection {
    fn default() -> Self {
        Self {
            mode: ControlMode::Continuous,
            rate_hz: 50.0,
            quantisation: Quantisation::Truncate,
        }
    }
}

/// `[sim]`: horizon and resolution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimSection {
    /// The run ends at this time, s.
    pub t_end: f64,
    /// Integration step, s. Absent: ε/100 (continuous) or a tenth of the control period (sampled).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step: Option<f64>,
    /// Time between CSV rows, s.
    pub output_interval: f64,
    /// A run whose distance to the target exceeds this is stopped as diverged, m.
    pub divergence_distance: f64,
    /// … or exceeds this many times its initial distance (never less than 0.5 m): a robot
    /// that ends up that far has been driven away, not merely failed to converge.
    pub divergence_factor: f64,
}

impl Default for SimSection {
    fn default() -> Self {
        Self {
            t_end: 100.0,
            step: None,
            output_interval: 0.01,
            divergence_distance: 100.0,
            divergence_factor: 2.0,
        }
    }
}

/// One closed-loop experiment.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// The velocity law (`[law]`).
    pub law: LawSection,
    /// The high-pass filter (`[filter]`).
    pub filter: FilterSection,
    /// The objective J (`[objective]`).
    pub objective: ObjectiveSection,
    /// What the controller sees of J (`[measurement]`).
    pub measurement: MeasurementSection,
    /// Initial pose and command limits (`[robot]`).
    pub robot: RobotSection,
    /// Continuous or sampled control (`[control]`).
    pub control: ControlSection,
    /// Horizon and resolution (`[sim]`).
    pub sim: SimSection,
}
