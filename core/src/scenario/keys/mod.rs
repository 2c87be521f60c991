//! The scenario keys, once: for each its type, unit, valid range, description, whether it may
//! change during a run, and whether 0 stands for "no limit". The FMU parameters, the tunable
//! sets of the FMUs and of the node, `esc keys` and the key table of docs/simulation.md are derived from it;
//! tests keep it equal to the scenario's sections and to `Scenario::validate`.

use std::fmt;

/// An enumeration key's items `(name, description)`, numbered from 1 (FMI's Enumeration).
#[derive(Debug, PartialEq, Eq)]
pub struct Choices {
    /// The enumeration type's name, e.g. `LawOrder`.
    pub name: &'static str,
    /// `(name, description)` of each item, in number order.
    pub items: &'static [(&'static str, &'static str)],
}

impl Choices {
    /// The number of item `item` (from 1).
    pub fn value_of(&self, item: &str) -> Option<i32> {
        self.items
            .iter()
            .position(|(n, _)| *n == item)
            .map(|i| i as i32 + 1)
    }

    /// The item numbered `value` (from 1).
    pub fn item(&self, value: i32) -> Option<&'static str> {
        usize::try_from(value - 1)
            .ok()
            .and_then(|i| self.items.get(i))
            .map(|(n, _)| *n)
    }
}

/// A key's value type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeyType {
    /// A floating-point number.
    Real,
    /// An integer.
    Integer,
    /// `true` or `false`.
    Boolean,
    /// One item of an enumeration.
    Choice(&'static Choices),
}

/// The values `Scenario::validate` accepts for a key (some only in the context named).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Range {
    /// A finite number > 0.
    Positive,
    /// A finite number > 1.
    AboveOne,
    /// A finite number ≥ 0.
    NonNegative,
    /// Any finite number.
    Finite,
    /// A number ≥ 0 and < 1.
    Fraction,
    /// A number > 0, `inf` for none.
    Limit,
    /// An integer ≥ 1.
    AtLeastOne,
    /// 2, 4, 6 or 8.
    EvenPower,
    /// Any value of the type (booleans, items, seeds).
    Any,
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Range::Positive => "> 0",
            Range::AboveOne => "> 1",
            Range::NonNegative => "≥ 0",
            Range::Fraction => "≥ 0, < 1",
            Range::Finite => "finite",
            Range::Limit => "> 0 or inf",
            Range::AtLeastOne => "integer ≥ 1",
            Range::EvenPower => "2, 4, 6 or 8",
            Range::Any => "",
        })
    }
}

/// One scenario key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Key {
    /// `section.name`.
    pub name: &'static str,
    /// The value type.
    pub ty: KeyType,
    /// The unit (`None`: none).
    pub unit: Option<&'static str>,
    /// The values `Scenario::validate` accepts.
    pub range: Range,
    /// What it is, one line (also the FMU variable's description).
    pub description: &'static str,
    /// May change during a run (FMU `tunable`, the node's parameters).
    pub tunable: bool,
    /// In an FMU, where INF is not allowed, 0 stands for `inf` (no limit).
    pub zero_is_unlimited: bool,
}

impl Key {
    /// The section, `law` of `law.a`.
    pub fn section(&self) -> &'static str {
        self.name.split_once('.').map_or(self.name, |(s, _)| s)
    }
}

/// The items of `law.order`.
pub static LAW_ORDER: Choices = Choices {
    name: "LawOrder",
    items: &[
        ("first", "first order, condition C1 (Dürr et al. 2013)"),
        ("third", "third order, condition C3 (exponentially convergent)"),
        (
            "bounded",
            "bounded normalised first order: v = A sin(omega t + phi), dphi = kappa dJ / G (sampled mode)",
        ),
    ],
};

/// The items of `objective.kind`.
pub static OBJECTIVE_KIND: Choices = Choices {
    name: "ObjectiveKind",
    items: &[
        ("quartic", "C1 (x-xd)^4 + C2 (y-yd)^4"),
        ("quadratic", "C1 (x-xd)^2 + C2 (y-yd)^2"),
        ("power", "C1 (x-xd)^m + C2 (y-yd)^m, m = objective.power"),
        ("light", "ambient - peak exp(-shape(r^2/(2 width^2)))"),
        (
            "lamp",
            "a lamp at lamp_height read by a photoresistor divider into an adc_bits ADC",
        ),
    ],
};

/// The items of `law.rest`.
pub static REST_MODE: Choices = Choices {
    name: "RestMode",
    items: &[
        ("off", "the law dithers forever (the paper's behaviour)"),
        (
            "auto",
            "come to rest once the gradient is lost in the noise, restart when the readings change",
        ),
    ],
};

/// The items of `objective.motion`.
pub static MOTION: Choices = Choices {
    name: "Motion",
    items: &[
        ("none", "the source stays where it is"),
        (
            "step",
            "the source jumps by (motion_dx, motion_dy) at motion_start",
        ),
        (
            "ramp",
            "the source moves at (motion_vx, motion_vy) from motion_start to motion_end",
        ),
    ],
};

/// The items of `objective.profile`.
pub static LIGHT_PROFILE: Choices = Choices {
    name: "LightProfile",
    items: &[
        ("flat-top", "quartic near the lamp: the third-order law converges"),
        ("gaussian", "quadratic near the lamp: use the first-order law"),
    ],
};

/// The items of `control.mode`.
pub static CONTROL_MODE: Choices = Choices {
    name: "ControlMode",
    items: &[
        ("continuous", "the law evaluated inside the integrator"),
        ("sampled", "the law evaluated at control.rate_hz, commands held"),
    ],
};

/// The items of `control.quantisation`.
pub static QUANTISATION: Choices = Choices {
    name: "Quantisation",
    items: &[
        (
            "truncate",
            "send the command truncated toward zero, as the robot executes it",
        ),
        (
            "error-feedback",
            "send the nearest multiple of the quantum, carrying the remainder to the next sample",
        ),
    ],
};

const fn key(
    name: &'static str,
    ty: KeyType,
    unit: Option<&'static str>,
    range: Range,
    description: &'static str,
) -> Key {
    Key {
        name,
        ty,
        unit,
        range,
        description,
        tunable: false,
        zero_is_unlimited: false,
    }
}

const fn real(name: &'static str, unit: &'static str, range: Range, description: &'static str) -> Key {
    let unit = if unit.is_empty() { None } else { Some(unit) };
    key(name, KeyType::Real, unit, range, description)
}

const fn tunable(k: Key) -> Key {
    Key { tunable: true, ..k }
}

const fn unlimited_at_zero(k: Key) -> Key {
    Key {
        zero_is_unlimited: true,
        ..k
    }
}

use KeyType::{Boolean, Choice, Integer};
use Range::{AboveOne, Any, AtLeastOne, EvenPower, Finite, Fraction, Limit, NonNegative, Positive};

/// Every scenario key, by section in the order of a scenario file.
pub static KEYS: &[Key] = &[
    key(
        "law.order",
        Choice(&LAW_ORDER),
        None,
        Any,
        "Velocity law: first or third order, or the bounded normalised law",
    ),
    tunable(real("law.a", "", Positive, "Dither gain a (g2 = a)")),
    tunable(real("law.c", "", Positive, "Feedback gain c (g1 = c J~)")),
    real(
        "law.epsilon",
        "s",
        Positive,
        "Dither period epsilon (dither frequency 2 pi kappa / epsilon)",
    ),
    real(
        "law.omega",
        "rad/s",
        Finite,
        "Constant turn rate Omega of the unicycle",
    ),
    key(
        "law.kappa",
        Integer,
        None,
        AtLeastOne,
        "Integer frequency multiplier kappa (>= 1)",
    ),
    real(
        "law.delay_compensation",
        "s",
        NonNegative,
        "Delay compensation: the feedback harmonic is evaluated at t - tau_c (0: none)",
    ),
    real(
        "law.speed_amplitude",
        "m/s",
        Positive,
        "bounded: speed amplitude A (|v| <= A)",
    ),
    real(
        "law.phase_gain",
        "",
        NonNegative,
        "bounded: phase gain kappa, rad per normalised change of J (0: 0.3 omega)",
    ),
    real(
        "law.gradient_time",
        "s",
        Positive,
        "bounded: time constant T_g of the running mean G of |dJ/dt|",
    ),
    real(
        "law.gradient_floor",
        "",
        NonNegative,
        "bounded: floor G_min of G, J/s (0: none)",
    ),
    real(
        "law.increment_clip",
        "",
        NonNegative,
        "bounded: each change of J clipped to +-(this G dt) before it enters G and phi (0: none)",
    ),
    key(
        "law.rest",
        Choice(&REST_MODE),
        None,
        Any,
        "Come to rest at the source and restart when it moves (sampled mode)",
    ),
    real(
        "law.rest_window",
        "s",
        Positive,
        "rest: averaging time of the gradient test and of the rest baseline",
    ),
    real(
        "law.rest_decay",
        "s",
        Positive,
        "rest: time constant of the speed's decay to rest",
    ),
    real(
        "law.rest_resolution",
        "",
        Fraction,
        "rest: settle once the gradient is this share of the steepest met (0: at the noise floor)",
    ),
    key(
        "filter.enabled",
        Boolean,
        None,
        Any,
        "High-pass filter J~ = J - e h, dh/dt = J - e h",
    ),
    real("filter.e", "rad/s", Positive, "High-pass filter constant e"),
    real("filter.h0", "", Finite, "Initial filter state h(0)"),
    key(
        "objective.kind",
        Choice(&OBJECTIVE_KIND),
        None,
        Any,
        "Objective field J(x, y)",
    ),
    real("objective.c1", "", Positive, "Coefficient C1 of the x term"),
    real("objective.c2", "", Positive, "Coefficient C2 of the y term"),
    real(
        "objective.xd",
        "m",
        Finite,
        "x of the minimiser (the lamp for light)",
    ),
    real(
        "objective.yd",
        "m",
        Finite,
        "y of the minimiser (the lamp for light)",
    ),
    key(
        "objective.power",
        Integer,
        None,
        EvenPower,
        "Even power m of kind = power (2, 4, 6 or 8)",
    ),
    real(
        "objective.offset",
        "",
        Finite,
        "Constant added to J (a sensor's constant reading)",
    ),
    real(
        "objective.ambient",
        "",
        Finite,
        "light: the reading far from the lamp",
    ),
    real(
        "objective.peak",
        "",
        Positive,
        "light: how far the reading falls at the lamp",
    ),
    real(
        "objective.width",
        "m",
        Positive,
        "light: radius scale sigma of the lit spot",
    ),
    key(
        "objective.profile",
        Choice(&LIGHT_PROFILE),
        None,
        Any,
        "light: local shape of the peak",
    ),
    real(
        "objective.lamp_height",
        "m",
        Positive,
        "lamp: height h of the lamp above the sensor",
    ),
    real(
        "objective.lambertian_order",
        "",
        NonNegative,
        "lamp: Lambertian order m of the lamp (0: isotropic)",
    ),
    real(
        "objective.photo_gamma",
        "",
        Positive,
        "lamp: photoresistor exponent gamma, R ~ E^-gamma",
    ),
    real(
        "objective.divider_ratio",
        "",
        Positive,
        "lamp: divider resistor over the photoresistor's resistance below the lamp",
    ),
    key(
        "objective.adc_bits",
        Integer,
        None,
        AtLeastOne,
        "lamp: ADC resolution in bits (1 to 24)",
    ),
    key(
        "objective.motion",
        Choice(&MOTION),
        None,
        Any,
        "How the minimiser moves during the run (sampled mode)",
    ),
    real(
        "objective.motion_start",
        "s",
        NonNegative,
        "motion: when it starts (the step's time)",
    ),
    real("objective.motion_end", "s", NonNegative, "ramp: when it stops"),
    real("objective.motion_dx", "m", Finite, "step: the jump along x"),
    real("objective.motion_dy", "m", Finite, "step: the jump along y"),
    real("objective.motion_vx", "m/s", Finite, "ramp: the velocity along x"),
    real("objective.motion_vy", "m/s", Finite, "ramp: the velocity along y"),
    real(
        "measurement.noise_variance",
        "",
        NonNegative,
        "Variance of the zero-mean Gaussian noise on J",
    ),
    real(
        "measurement.noise_sample_time",
        "s",
        NonNegative,
        "Each noise draw is held this long (0: a new draw every sample, sampled mode)",
    ),
    key("measurement.seed", Integer, None, Any, "Seed of the noise (>= 0)"),
    real(
        "measurement.delay",
        "s",
        NonNegative,
        "Transport delay on J (J(0) is seen before it)",
    ),
    real(
        "measurement.quantum",
        "",
        NonNegative,
        "J is rounded to a multiple of this (0: off)",
    ),
    real(
        "measurement.sample_rate_hz",
        "Hz",
        NonNegative,
        "The sensor's own rate (0: J seen continuously); each sample is held",
    ),
    real(
        "measurement.delay_jitter",
        "s",
        NonNegative,
        "With sample_rate_hz: each sample is delay + U(0, delay_jitter) old",
    ),
    real(
        "measurement.lag",
        "s",
        NonNegative,
        "The sensor's first-order lag, time constant (0: none; sampled mode)",
    ),
    real("robot.x0", "m", Finite, "Initial x"),
    real("robot.y0", "m", Finite, "Initial y"),
    real("robot.theta0", "rad", Finite, "Initial heading"),
    unlimited_at_zero(real("robot.v_max", "m/s", Limit, "Speed limit (0: none)")),
    unlimited_at_zero(real(
        "robot.omega_max",
        "rad/s",
        Limit,
        "Turn-rate limit (0: none)",
    )),
    real(
        "robot.v_quantum",
        "m/s",
        NonNegative,
        "Speed commands truncated to multiples of this (0: off)",
    ),
    real(
        "robot.omega_quantum",
        "rad/s",
        NonNegative,
        "Turn-rate commands truncated to multiples of this (0: off)",
    ),
    key(
        "control.mode",
        Choice(&CONTROL_MODE),
        None,
        Any,
        "How the law reaches the robot",
    ),
    real(
        "control.rate_hz",
        "Hz",
        Positive,
        "Control rate of the sampled mode",
    ),
    key(
        "control.quantisation",
        Choice(&QUANTISATION),
        None,
        Any,
        "How sampled commands meet the robot's quanta",
    ),
    real("sim.t_end", "s", Positive, "Simulated time"),
    real(
        "sim.step",
        "s",
        Positive,
        "Internal step (0: epsilon/100 continuous, a tenth of the control period sampled)",
    ),
    real(
        "sim.output_interval",
        "s",
        Positive,
        "Time between trajectory rows",
    ),
    real(
        "sim.divergence_distance",
        "m",
        Positive,
        "A run farther than this from the target stops as diverged",
    ),
    real(
        "sim.divergence_factor",
        "",
        AboveOne,
        "... or farther than this many times the initial distance (never less than 0.5 m)",
    ),
];

/// The key named `name`.
pub fn find(name: &str) -> Option<&'static Key> {
    KEYS.iter().find(|k| k.name == name)
}

/// The keys that may change during a run.
pub fn tunable_keys() -> Vec<&'static str> {
    KEYS.iter().filter(|k| k.tunable).map(|k| k.name).collect()
}

/// The value of key `name` in `s`, as a scenario file writes it.
pub fn value_in(s: &super::Scenario, name: &str) -> Option<toml::Value> {
    let (section, field) = name.split_once('.')?;
    let doc = toml::Table::try_from(s).ok()?;
    doc.get(section)?.get(field).cloned()
}

/// The Markdown table of every key (docs/simulation.md's, `esc keys`): the defaults are Table 1's.
pub fn markdown_table() -> String {
    let defaults = toml::Table::try_from(super::Scenario::default()).expect("a scenario always serialises");
    let mut out = String::from(
        "| key | type | unit | default | valid | tunable | description |\n|---|---|---|---|---|---|---|\n",
    );
    for k in KEYS {
        let (section, field) = k.name.split_once('.').expect("keys have a section");
        let default = defaults
            .get(section)
            .and_then(|t| t.get(field))
            .map_or_else(|| "auto".to_string(), |v| v.to_string());
        let ty = match k.ty {
            KeyType::Real => "real".to_string(),
            KeyType::Integer => "integer".to_string(),
            KeyType::Boolean => "boolean".to_string(),
            KeyType::Choice(c) => c
                .items
                .iter()
                .map(|(n, _)| format!("`{n}`"))
                .collect::<Vec<_>>()
                .join(", "),
        };
        out += &format!(
            "| `{}` | {ty} | {} | `{}` | {} | {} | {} |\n",
            k.name,
            k.unit.unwrap_or(""),
            default.trim_matches('"'),
            k.range,
            if k.tunable { "yes" } else { "" },
            k.description.replace('|', "\\|"),
        );
    }
    out
}

#[cfg(test)]
mod tests;
