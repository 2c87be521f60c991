//! A complete closed-loop experiment: the sections `[law] [filter] [objective] [measurement]
//! [robot] [control] [sim]`, shared by scenario files, presets and `--set section.key=value`.
//! Defaults are the paper's Table 1.

use crate::law::{BoundedLaw, Order, VelocityLaw};
use crate::objective::{EvenPower, Light, LightProfile, Objective};
use crate::unicycle::{Limits, Quantisation};
use serde::{Deserialize, Serialize};

pub mod keys;
pub mod presets;

/// A scenario key with a value it cannot take, or a document that is not a scenario.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    #[error("`{key}` = {value}: {reason}")]
    Invalid {
        key: String,
        value: String,
        reason: String,
    },
    #[error(
        "`{key}` is not a scenario key ({value}); the sections and keys are listed by `esc scenario table1`"
    )]
    UnknownKey { key: String, value: String },
    #[error("not a scenario document: {0}")]
    Syntax(String),
    #[error("unknown preset `{0}`; `esc presets` lists them")]
    UnknownPreset(String),
}

fn invalid(key: &str, value: impl std::fmt::Display, reason: &str) -> ScenarioError {
    ScenarioError::Invalid {
        key: key.to_string(),
        value: value.to_string(),
        reason: reason.to_string(),
    }
}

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
        }
    }
}

/// `[filter]`: the optional high-pass filter `J̃ = J − e h`, `ḣ = J − e h`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FilterSection {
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
    Quartic,
    Quadratic,
    Power,
    Light,
}

/// `[objective]`: J(x, y); `xd, yd` is the minimiser (the lamp for `light`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ObjectiveSection {
    pub kind: ObjectiveKind,
    pub c1: f64,
    pub c2: f64,
    pub xd: f64,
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
        }
    }
}

/// `[robot]`: initial pose and command limits (`inf` and 0 disable a limit and a quantum).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotSection {
    pub x0: f64,
    pub y0: f64,
    pub theta0: f64,
    pub v_max: f64,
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
    pub mode: ControlMode,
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
    pub law: LawSection,
    pub filter: FilterSection,
    pub objective: ObjectiveSection,
    pub measurement: MeasurementSection,
    pub robot: RobotSection,
    pub control: ControlSection,
    pub sim: SimSection,
}

fn require(key: &str, value: f64, ok: bool, reason: &str) -> Result<(), ScenarioError> {
    if ok {
        Ok(())
    } else {
        Err(invalid(key, value, reason))
    }
}

fn positive(key: &str, value: f64) -> Result<(), ScenarioError> {
    require(
        key,
        value,
        value.is_finite() && value > 0.0,
        "must be a finite number > 0",
    )
}

fn non_negative(key: &str, value: f64) -> Result<(), ScenarioError> {
    require(
        key,
        value,
        value.is_finite() && value >= 0.0,
        "must be a finite number ≥ 0",
    )
}

fn finite(key: &str, value: f64) -> Result<(), ScenarioError> {
    require(key, value, value.is_finite(), "must be a finite number")
}

fn limit(key: &str, value: f64) -> Result<(), ScenarioError> {
    require(
        key,
        value,
        value > 0.0 && !value.is_nan(),
        "must be > 0 (inf for no limit)",
    )
}

impl Scenario {
    /// Parses a TOML document over `base`: keys it leaves out keep the base's values.
    pub fn from_toml_over(base: &Scenario, text: &str) -> Result<Scenario, ScenarioError> {
        let table: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| ScenarioError::Syntax(e.message().to_string()))?;
        let mut overrides = Vec::new();
        for (section, body) in table {
            match body {
                toml::Value::Table(keys) => {
                    overrides.extend(keys.into_iter().map(|(k, v)| (format!("{section}.{k}"), v)));
                }
                other => {
                    return Err(ScenarioError::UnknownKey {
                        key: section,
                        value: other.to_string(),
                    })
                }
            }
        }
        base.with_overrides(overrides)
    }

    /// Parses a TOML document over the defaults (Table 1).
    pub fn from_toml(text: &str) -> Result<Scenario, ScenarioError> {
        Self::from_toml_over(&Scenario::default(), text)
    }

    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario always serialises")
    }

    /// Applies `section.key=value` assignments (the CLI's `--set`). The value is read as a TOML
    /// value (`0.002`, `true`, `"light"`), or as a bare string when it is not one (`light`).
    pub fn with_assignments<S: AsRef<str>>(&self, assignments: &[S]) -> Result<Scenario, ScenarioError> {
        let mut overrides = Vec::new();
        for a in assignments {
            let a = a.as_ref();
            let (key, raw) = a
                .split_once('=')
                .ok_or_else(|| invalid(a, "(none)", "expected section.key=value, e.g. law.epsilon=0.002"))?;
            overrides.push((key.trim().to_string(), parse_value(raw.trim())));
        }
        self.with_overrides(overrides)
    }

    /// Sets each `(section.key, value)` and validates the result, naming the first bad key.
    pub fn with_overrides(&self, overrides: Vec<(String, toml::Value)>) -> Result<Scenario, ScenarioError> {
        let mut doc = toml::Table::try_from(self).expect("a scenario always serialises");
        let known = Self::known_keys();
        for (key, value) in overrides {
            if !known.contains(&key) {
                return Err(ScenarioError::UnknownKey {
                    key,
                    value: value.to_string(),
                });
            }
            let (section, field) = key.split_once('.').expect("known keys have a section");
            let mut trial = doc.clone();
            section_of(&mut trial, section).insert(field.to_string(), value.clone());
            if let Err(e) = trial.clone().try_into::<Scenario>() {
                return Err(invalid(&key, &value, e.message().trim()));
            }
            doc = trial;
        }
        let scenario: Scenario = doc
            .try_into()
            .map_err(|e: toml::de::Error| ScenarioError::Syntax(e.message().to_string()))?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// Every `section.key` a scenario has, from the key table.
    pub fn known_keys() -> Vec<String> {
        keys::KEYS.iter().map(|k| k.name.to_string()).collect()
    }

    /// Every `section.key` a scenario serialises (the key table's test compares).
    #[cfg(test)]
    fn serialised_keys() -> Vec<String> {
        let mut full = Scenario::default();
        full.sim.step = Some(1.0);
        let doc = toml::Table::try_from(&full).expect("a scenario always serialises");
        doc.iter()
            .flat_map(|(s, body)| {
                body.as_table()
                    .into_iter()
                    .flat_map(move |t| t.keys().map(move |k| format!("{s}.{k}")))
            })
            .collect()
    }

    /// Checks every value's range; the error names the key and the value.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let l = &self.law;
        positive("law.a", l.a)?;
        positive("law.c", l.c)?;
        positive("law.epsilon", l.epsilon)?;
        finite("law.omega", l.omega)?;
        non_negative("law.delay_compensation", l.delay_compensation)?;
        if l.kappa == 0 {
            return Err(invalid("law.kappa", 0, "must be an integer ≥ 1"));
        }
        positive("law.speed_amplitude", l.speed_amplitude)?;
        non_negative("law.phase_gain", l.phase_gain)?;
        positive("law.gradient_time", l.gradient_time)?;
        non_negative("law.gradient_floor", l.gradient_floor)?;
        non_negative("law.increment_clip", l.increment_clip)?;
        if l.order == Order::Bounded && self.control.mode != ControlMode::Sampled {
            return Err(invalid(
                "law.order",
                "\"bounded\"",
                "the bounded law integrates the measured changes of J sample by sample: set \
                 control.mode = \"sampled\" (control.rate_hz = 100/law.epsilon is as fine as \
                 the continuous mode's step)",
            ));
        }
        let f = &self.filter;
        if f.enabled {
            positive("filter.e", f.e)?;
        }
        finite("filter.h0", f.h0)?;
        let o = &self.objective;
        finite("objective.xd", o.xd)?;
        finite("objective.yd", o.yd)?;
        finite("objective.offset", o.offset)?;
        match o.kind {
            ObjectiveKind::Light => {
                finite("objective.ambient", o.ambient)?;
                positive("objective.peak", o.peak)?;
                positive("objective.width", o.width)?;
            }
            _ => {
                positive("objective.c1", o.c1)?;
                positive("objective.c2", o.c2)?;
            }
        }
        if o.kind == ObjectiveKind::Power && ![2, 4, 6, 8].contains(&o.power) {
            return Err(invalid(
                "objective.power",
                o.power,
                "must be an even power: 2, 4, 6 or 8",
            ));
        }
        let m = &self.measurement;
        non_negative("measurement.noise_variance", m.noise_variance)?;
        positive("measurement.noise_sample_time", m.noise_sample_time)?;
        non_negative("measurement.delay", m.delay)?;
        non_negative("measurement.quantum", m.quantum)?;
        non_negative("measurement.sample_rate_hz", m.sample_rate_hz)?;
        non_negative("measurement.delay_jitter", m.delay_jitter)?;
        require(
            "measurement.delay_jitter",
            m.delay_jitter,
            m.delay_jitter == 0.0 || m.sample_rate_hz > 0.0,
            "needs measurement.sample_rate_hz > 0 (each sample gets its own age)",
        )?;
        let r = &self.robot;
        finite("robot.x0", r.x0)?;
        finite("robot.y0", r.y0)?;
        finite("robot.theta0", r.theta0)?;
        limit("robot.v_max", r.v_max)?;
        limit("robot.omega_max", r.omega_max)?;
        non_negative("robot.v_quantum", r.v_quantum)?;
        non_negative("robot.omega_quantum", r.omega_quantum)?;
        require(
            "robot.v_quantum",
            r.v_quantum,
            r.v_quantum < r.v_max,
            "must be below robot.v_max",
        )?;
        positive("control.rate_hz", self.control.rate_hz)?;
        if self.control.quantisation == Quantisation::ErrorFeedback
            && self.control.mode != ControlMode::Sampled
        {
            return Err(invalid(
                "control.quantisation",
                "\"error-feedback\"",
                "needs control.mode = \"sampled\" (it carries a remainder from sample to sample)",
            ));
        }
        let s = &self.sim;
        positive("sim.t_end", s.t_end)?;
        if let Some(h) = s.step {
            positive("sim.step", h)?;
            require(
                "sim.step",
                h,
                s.t_end / h <= 1e11,
                "more than 1e11 steps: raise sim.step",
            )?;
        }
        positive("sim.output_interval", s.output_interval)?;
        require(
            "sim.output_interval",
            s.output_interval,
            s.t_end / s.output_interval <= 1e8,
            "more than 1e8 rows: raise sim.output_interval",
        )?;
        positive("sim.divergence_distance", s.divergence_distance)?;
        require(
            "sim.divergence_factor",
            s.divergence_factor,
            s.divergence_factor > 1.0,
            "must be > 1",
        )?;
        Ok(())
    }

    /// The distance from the target beyond which a run is stopped as diverged:
    /// `min(divergence_distance, max(divergence_factor × initial distance, 0.5 m))`.
    pub fn divergence_bound(&self) -> f64 {
        let initial = (self.robot.x0 - self.objective.xd).hypot(self.robot.y0 - self.objective.yd);
        self.sim
            .divergence_distance
            .min((self.sim.divergence_factor * initial).max(0.5))
    }

    pub fn velocity_law(&self) -> VelocityLaw {
        let l = &self.law;
        let a = if l.order == Order::Bounded {
            l.speed_amplitude
        } else {
            l.a
        };
        VelocityLaw::new(l.order, a, l.c, l.epsilon, l.kappa).with_delay_compensation(l.delay_compensation)
    }

    /// The bounded law's gains (meaningful for `law.order = "bounded"`).
    pub fn bounded_law(&self) -> BoundedLaw {
        let l = &self.law;
        let dither_frequency = self.velocity_law().dither_frequency;
        BoundedLaw {
            dither_frequency,
            speed_amplitude: l.speed_amplitude,
            phase_gain: if l.phase_gain > 0.0 {
                l.phase_gain
            } else {
                0.3 * dither_frequency
            },
            gradient_time: l.gradient_time,
            gradient_floor: l.gradient_floor,
            increment_clip: l.increment_clip,
        }
    }

    pub fn objective(&self) -> Objective {
        let o = &self.objective;
        let (c1, c2, xd, yd, offset) = (o.c1, o.c2, o.xd, o.yd, o.offset);
        match (o.kind, o.power) {
            (ObjectiveKind::Quartic, _) | (ObjectiveKind::Power, 4) => Objective::Quartic(EvenPower {
                c1,
                c2,
                xd,
                yd,
                offset,
            }),
            (ObjectiveKind::Quadratic, _) | (ObjectiveKind::Power, 2) => Objective::Quadratic(EvenPower {
                c1,
                c2,
                xd,
                yd,
                offset,
            }),
            (ObjectiveKind::Power, 6) => Objective::Sextic(EvenPower {
                c1,
                c2,
                xd,
                yd,
                offset,
            }),
            (ObjectiveKind::Power, _) => Objective::Octic(EvenPower {
                c1,
                c2,
                xd,
                yd,
                offset,
            }),
            (ObjectiveKind::Light, _) => Objective::Light(Light {
                xd,
                yd,
                ambient: o.ambient,
                peak: o.peak,
                width: o.width,
                profile: o.profile,
                offset,
            }),
        }
    }

    pub fn limits(&self) -> Limits {
        let r = &self.robot;
        Limits {
            v_max: r.v_max,
            omega_max: r.omega_max,
            v_quantum: r.v_quantum,
            omega_quantum: r.omega_quantum,
        }
    }

    /// The integration step in use: `sim.step`, else ε/100 (continuous) or a tenth of the
    /// control period (sampled).
    pub fn step(&self) -> f64 {
        self.sim.step.unwrap_or(match self.control.mode {
            ControlMode::Continuous => self.law.epsilon / 100.0,
            ControlMode::Sampled => 0.1 / self.control.rate_hz,
        })
    }
}

fn section_of<'a>(doc: &'a mut toml::Table, section: &str) -> &'a mut toml::Table {
    doc.entry(section.to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()))
        .as_table_mut()
        .expect("scenario sections are tables")
}

/// A `--set` value as TOML: a number, boolean, quoted string or array, else the bare text as a
/// string (`law.order=third`).
pub fn parse_value(raw: &str) -> toml::Value {
    format!("v = {raw}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_table_1_and_round_trip() {
        let s = Scenario::default();
        assert_eq!(
            (s.law.a, s.law.c, s.law.epsilon, s.law.omega),
            (0.5, 0.5, 0.001, 1.4)
        );
        let back = Scenario::from_toml(&s.to_toml()).unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn assignments_set_keys_and_read_bare_strings() {
        let s = Scenario::default()
            .with_assignments(&[
                "law.epsilon=0.002",
                "objective.kind=light",
                "filter.enabled=true",
                "robot.v_max=0.22",
            ])
            .unwrap();
        assert_eq!(s.law.epsilon, 0.002);
        assert_eq!(s.objective.kind, ObjectiveKind::Light);
        assert!(s.filter.enabled);
        assert_eq!(s.robot.v_max, 0.22);
    }

    #[test]
    fn errors_name_the_key_and_the_value() {
        let e = Scenario::default()
            .with_assignments(&["law.epsilon=-1"])
            .unwrap_err();
        assert_eq!(e, invalid("law.epsilon", -1, "must be a finite number > 0"));
        let e = Scenario::from_toml("[law]\nepsilon = 0.001\nfoo = 3\n").unwrap_err();
        assert!(
            matches!(&e, ScenarioError::UnknownKey { key, value } if key == "law.foo" && value == "3"),
            "{e}"
        );
        let e = Scenario::from_toml("[law]\na = \"big\"\n").unwrap_err();
        assert!(
            matches!(&e, ScenarioError::Invalid { key, value, .. } if key == "law.a" && value == "\"big\""),
            "{e}"
        );
        let e = Scenario::from_toml("[lawz]\na = 1\n").unwrap_err();
        assert!(e.to_string().contains("lawz.a"), "{e}");
        let e = Scenario::from_toml("[control]\nmode = \"warp\"\n").unwrap_err();
        assert!(
            e.to_string().contains("control.mode") && e.to_string().contains("warp"),
            "{e}"
        );
        let e = Scenario::from_toml("[objective]\nkind = \"power\"\npower = 3\n").unwrap_err();
        assert!(e.to_string().contains("objective.power"), "{e}");
        assert!(matches!(
            Scenario::from_toml("[law\n"),
            Err(ScenarioError::Syntax(_))
        ));
        assert!(Scenario::default().with_assignments(&["law.a"]).is_err());
    }

    #[test]
    fn known_keys_cover_the_issue_list() {
        let keys = Scenario::known_keys();
        for k in [
            "law.order",
            "law.a",
            "law.c",
            "law.epsilon",
            "law.omega",
            "law.kappa",
            "filter.enabled",
            "filter.e",
            "filter.h0",
            "objective.kind",
            "objective.c1",
            "objective.c2",
            "objective.xd",
            "objective.yd",
            "objective.power",
            "objective.offset",
            "measurement.noise_variance",
            "measurement.noise_sample_time",
            "measurement.seed",
            "measurement.delay",
            "measurement.quantum",
            "robot.x0",
            "robot.y0",
            "robot.theta0",
            "robot.v_max",
            "robot.omega_max",
            "robot.v_quantum",
            "control.mode",
            "control.rate_hz",
            "control.quantisation",
            "sim.t_end",
            "sim.step",
            "sim.output_interval",
        ] {
            assert!(keys.iter().any(|x| x == k), "{k}");
        }
    }
}
