//! Objective functions J(x, y) the robot minimises, each with an additive offset.
//!
//! * `quartic`: `C1 (x−xd)^4 + C2 (y−yd)^4` (the paper's eq. objective_function)
//! * `quadratic`: `C1 (x−xd)^2 + C2 (y−yd)^2`
//! * `power`: `C1 (x−xd)^m + C2 (y−yd)^m`, m even
//! * `light`: a photoresistor reading that falls as light rises,
//!   `ambient − peak · exp(−(r²/(2 width²))^k)` around the light at (xd, yd), with k = 2 for the
//!   `flat-top` profile (quartic near the peak: the third-order law converges) and k = 1 for
//!   the `gaussian` profile (quadratic near the peak: the third-order law circles at about
//!   √3·width, the first-order law converges).
//! * `lamp`: a lamp at height h above the floor read by a photoresistor divider into an
//!   n-bit ADC ([`Lamp`]): illuminance `E ∝ h^(m+1)/(h²+r²)^((m+3)/2)`, resistance `R ∝ E^(−γ)`,
//!   reading `(2ⁿ − 1)·R/(R + R_f)` (locally quadratic near the lamp).
//!
//! Any field may move ([`Motion`]): its minimiser jumps or drifts during the run.

/// A scalar field over the plane, centred on its minimiser, with the derivatives the averaged
/// models need. `J(x, y) = shape(x − xd, y − yd) + offset`.
pub trait Field {
    /// J − offset at a displacement (dx, dy) from the minimiser. The integrator keeps its state
    /// relative to the minimiser and calls this, one subtraction less per stage.
    fn shape(&self, dx: f64, dy: f64) -> f64;

    /// The minimiser (xd, yd).
    fn target(&self) -> (f64, f64);

    /// The constant added to J.
    fn offset(&self) -> f64;

    /// J at (x, y): the shape at the displacement from the minimiser plus the offset.
    #[inline(always)]
    fn value(&self, x: f64, y: f64) -> f64 {
        let (xd, yd) = self.target();
        self.shape(x - xd, y - yd) + self.offset()
    }

    /// ∇J, by central differences unless a field knows better.
    fn gradient(&self, x: f64, y: f64) -> (f64, f64) {
        let h = 1e-6;
        (
            (self.value(x + h, y) - self.value(x - h, y)) / (2.0 * h),
            (self.value(x, y + h) - self.value(x, y - h)) / (2.0 * h),
        )
    }

    /// The third directional derivative `D³J(x, y)[e, e, e]` along `e = (cos θ, sin θ)`.
    fn third_directional(&self, x: f64, y: f64, cos: f64, sin: f64) -> f64 {
        let h = 1e-2;
        let f = |s: f64| self.value(x + s * cos, y + s * sin);
        (f(2.0 * h) - 2.0 * f(h) + 2.0 * f(-h) - f(-2.0 * h)) / (2.0 * h * h * h)
    }
}

/// `c1 (x−xd)^m + c2 (y−yd)^m + offset` with m even (quadratic, quartic and higher powers).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvenPower<const M: i32> {
    /// Coefficient C1 of the x term.
    pub c1: f64,
    /// Coefficient C2 of the y term.
    pub c2: f64,
    /// Minimiser x, m.
    pub xd: f64,
    /// Minimiser y, m.
    pub yd: f64,
    /// Constant added to J.
    pub offset: f64,
}

/// The paper's objective.
pub type Quartic = EvenPower<4>;
/// `C1 (x−xd)² + C2 (y−yd)²`.
pub type Quadratic = EvenPower<2>;

/// `c1 dx^M + c2 dy^M`, the shape of [`EvenPower`] (one place, for one field or lanes of them).
#[inline(always)]
fn even_power<const M: i32>(c1: f64, c2: f64, dx: f64, dy: f64) -> f64 {
    match M {
        2 => c1 * dx * dx + c2 * dy * dy,
        4 => {
            let (dx2, dy2) = (dx * dx, dy * dy);
            // c·dx² first: it runs beside dx² so the chain is dx, dx², product, sum.
            (c1 * dx2) * dx2 + (c2 * dy2) * dy2
        }
        _ => c1 * dx.powi(M) + c2 * dy.powi(M),
    }
}

impl<const M: i32> Field for EvenPower<M> {
    #[inline(always)]
    fn shape(&self, dx: f64, dy: f64) -> f64 {
        even_power::<M>(self.c1, self.c2, dx, dy)
    }

    fn target(&self) -> (f64, f64) {
        (self.xd, self.yd)
    }

    fn offset(&self) -> f64 {
        self.offset
    }

    fn gradient(&self, x: f64, y: f64) -> (f64, f64) {
        let m = f64::from(M);
        (
            self.c1 * m * (x - self.xd).powi(M - 1),
            self.c2 * m * (y - self.yd).powi(M - 1),
        )
    }

    fn third_directional(&self, x: f64, y: f64, cos: f64, sin: f64) -> f64 {
        let m = f64::from(M);
        let k = m * (m - 1.0) * (m - 2.0);
        let third = |c: f64, d: f64| if M < 3 { 0.0 } else { c * k * d.powi(M - 3) };
        third(self.c1, x - self.xd) * cos.powi(3) + third(self.c2, y - self.yd) * sin.powi(3)
    }
}

/// Local shape of the light peak.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LightProfile {
    /// `exp(−(r²/2σ²)²)`: quartic near the peak.
    FlatTop,
    /// `exp(−r²/2σ²)`: quadratic near the peak.
    Gaussian,
}

/// A light sensor's reading around a lamp at (xd, yd).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    /// `Some` for `objective.kind = "lamp"`: the reading is the lamp's, not the exponential's.
    pub lamp: Option<Lamp>,
    /// Lamp x, m.
    pub xd: f64,
    /// Lamp y, m.
    pub yd: f64,
    /// The reading far from the lamp.
    pub ambient: f64,
    /// How far the reading falls at the lamp.
    pub peak: f64,
    /// Radius scale σ of the lit spot, m.
    pub width: f64,
    /// Local shape of the peak.
    pub profile: LightProfile,
    /// Constant added to J.
    pub offset: f64,
}

impl Field for Light {
    #[inline(always)]
    fn shape(&self, dx: f64, dy: f64) -> f64 {
        if let Some(lamp) = &self.lamp {
            return lamp.reading(dx * dx + dy * dy);
        }
        let q = (dx * dx + dy * dy) / (2.0 * self.width * self.width);
        let exponent = match self.profile {
            LightProfile::FlatTop => q * q,
            LightProfile::Gaussian => q,
        };
        self.ambient - self.peak * (-exponent).exp()
    }

    fn target(&self) -> (f64, f64) {
        (self.xd, self.yd)
    }

    fn offset(&self) -> f64 {
        self.offset
    }
}

/// A lamp at height h above the floor (Lambertian order m) over a photoresistor
/// (`R = R₀ (E/E₀)^(−γ)`, R₀ its resistance right under the lamp) in a divider with `R_f` into
/// an n-bit ADC: the reading `N·R/(R + R_f)`, `N = 2ⁿ − 1`, with
/// `E/E₀ = (h²/(h²+r²))^((m+3)/2)`. It falls as the light rises and is locally quadratic,
/// `≈ c₀ + N ρ γ (m+3)/(2 (1+ρ)²) · r²/h²` with `ρ = R_f/R₀` and `c₀ = N/(1+ρ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lamp {
    /// h², m².
    pub height_squared: f64,
    /// (m + 3)/2 · γ: the power of `h²/(h²+r²)` in `R₀/R`.
    pub exponent: f64,
    /// ρ = R_f/R₀.
    pub divider_ratio: f64,
    /// N = 2ⁿ − 1, the ADC's full scale in counts.
    pub full_scale: f64,
}

impl Lamp {
    /// The lamp of height `height` (m), Lambertian order `order`, photoresistor exponent
    /// `gamma`, divider ratio ρ and an ADC of `bits`.
    pub fn new(height: f64, order: f64, gamma: f64, divider_ratio: f64, bits: u32) -> Lamp {
        Lamp {
            height_squared: height * height,
            exponent: 0.5 * (order + 3.0) * gamma,
            divider_ratio,
            full_scale: 2f64.powi(bits as i32) - 1.0,
        }
    }

    /// The reading (counts, not yet rounded) at a squared distance `r2` from below the lamp.
    #[inline(always)]
    pub fn reading(&self, r2: f64) -> f64 {
        // R/R₀ = ((h²+r²)/h²)^exponent; the reading N·(R/R₀)/(R/R₀ + ρ).
        let resistance = ((self.height_squared + r2) / self.height_squared).powf(self.exponent);
        self.full_scale * resistance / (resistance + self.divider_ratio)
    }
}

/// How the field's minimiser moves (`objective.motion`): not at all, a jump by (dx, dy) at t₀,
/// or a drift at (vx, vy) from t₀ to t₁.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MotionKind {
    /// The source stays where it is.
    #[default]
    None,
    /// The source jumps by `(motion_dx, motion_dy)` at `motion_start`.
    Step,
    /// The source moves at `(motion_vx, motion_vy)` from `motion_start` to `motion_end`.
    Ramp,
}

/// The minimiser's displacement over time.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// Which motion.
    pub kind: MotionKind,
    /// t₀, s.
    pub start: f64,
    /// t₁ (ramp), s.
    pub end: f64,
    /// The jump (step) or the velocity (ramp), m or m/s.
    pub along: (f64, f64),
}

impl Motion {
    /// How far the minimiser has moved from where the scenario puts it, at time `t`.
    pub fn displacement(&self, t: f64) -> (f64, f64) {
        match self.kind {
            MotionKind::None => (0.0, 0.0),
            MotionKind::Step if t >= self.start => self.along,
            MotionKind::Step => (0.0, 0.0),
            MotionKind::Ramp => {
                let moving = (t.min(self.end) - self.start).max(0.0);
                (self.along.0 * moving, self.along.1 * moving)
            }
        }
    }

    /// Whether the minimiser ever moves.
    pub fn moves(&self) -> bool {
        self.kind != MotionKind::None
    }
}

/// Any of the objectives, built from a scenario's `[objective]` section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Objective {
    /// `C1 (x−xd)² + C2 (y−yd)²`.
    Quadratic(Quadratic),
    /// The paper's `C1 (x−xd)⁴ + C2 (y−yd)⁴`.
    Quartic(Quartic),
    /// `C1 (x−xd)⁶ + C2 (y−yd)⁶`.
    Sextic(EvenPower<6>),
    /// `C1 (x−xd)⁸ + C2 (y−yd)⁸`.
    Octic(EvenPower<8>),
    /// A light sensor's reading around a lamp.
    Light(Light),
}

/// Calls `$body` with `$f` bound to the concrete field inside an [`Objective`], so that hot
/// loops are compiled once per field type instead of matching on every evaluation.
#[macro_export]
macro_rules! with_field {
    ($objective:expr, $f:ident => $body:expr) => {
        match $objective {
            $crate::objective::Objective::Quadratic($f) => $body,
            $crate::objective::Objective::Quartic($f) => $body,
            $crate::objective::Objective::Sextic($f) => $body,
            $crate::objective::Objective::Octic($f) => $body,
            $crate::objective::Objective::Light($f) => $body,
        }
    };
}

/// A concrete field type of [`Objective`], recovered from it, and `N` of them side by side:
/// lanes of runs in lock step share one field type, each with its own coefficients, laid out
/// so that the lanes' arithmetic vectorises.
pub trait Variant: Field + Copy + Send + 'static {
    /// `N` fields of this type, coefficient by coefficient.
    type Lanes<const N: usize>: Clone + Send + 'static;
    /// The field inside `objective`, if it is of this type.
    fn of(objective: &Objective) -> Option<Self>;
    /// The fields side by side.
    fn side_by_side<const N: usize>(fields: &[Self; N]) -> Self::Lanes<N>;
    /// Each field's [`Field::shape`] at its displacement, as `shape` computes it.
    fn shapes<const N: usize>(lanes: &Self::Lanes<N>, dx: &[f64; N], dy: &[f64; N]) -> [f64; N];
}

/// The coefficients of `N` [`EvenPower`] fields side by side.
#[derive(Debug, Clone, Copy)]
pub struct EvenPowerLanes<const N: usize> {
    c1: [f64; N],
    c2: [f64; N],
}

macro_rules! even_power_variant {
    ($m:literal, $name:ident) => {
        impl Variant for EvenPower<$m> {
            type Lanes<const N: usize> = EvenPowerLanes<N>;
            fn of(objective: &Objective) -> Option<Self> {
                match objective {
                    Objective::$name(f) => Some(*f),
                    _ => None,
                }
            }
            fn side_by_side<const N: usize>(fields: &[Self; N]) -> EvenPowerLanes<N> {
                EvenPowerLanes {
                    c1: fields.map(|f| f.c1),
                    c2: fields.map(|f| f.c2),
                }
            }
            #[inline(always)]
            fn shapes<const N: usize>(lanes: &EvenPowerLanes<N>, dx: &[f64; N], dy: &[f64; N]) -> [f64; N] {
                let mut shape = [0.0; N];
                for l in 0..N {
                    shape[l] = even_power::<$m>(lanes.c1[l], lanes.c2[l], dx[l], dy[l]);
                }
                shape
            }
        }
    };
}
even_power_variant!(2, Quadratic);
even_power_variant!(4, Quartic);
even_power_variant!(6, Sextic);
even_power_variant!(8, Octic);

impl Variant for Light {
    type Lanes<const N: usize> = [Light; N];
    fn of(objective: &Objective) -> Option<Self> {
        match objective {
            Objective::Light(f) => Some(*f),
            _ => None,
        }
    }
    fn side_by_side<const N: usize>(fields: &[Self; N]) -> [Light; N] {
        *fields
    }
    #[inline(always)]
    fn shapes<const N: usize>(lanes: &[Light; N], dx: &[f64; N], dy: &[f64; N]) -> [f64; N] {
        let mut shape = [0.0; N];
        for l in 0..N {
            shape[l] = lanes[l].shape(dx[l], dy[l]);
        }
        shape
    }
}

impl Field for Objective {
    fn shape(&self, dx: f64, dy: f64) -> f64 {
        with_field!(self, f => f.shape(dx, dy))
    }
    fn value(&self, x: f64, y: f64) -> f64 {
        with_field!(self, f => f.value(x, y))
    }
    fn target(&self) -> (f64, f64) {
        with_field!(self, f => f.target())
    }
    fn offset(&self) -> f64 {
        with_field!(self, f => f.offset())
    }
    fn gradient(&self, x: f64, y: f64) -> (f64, f64) {
        with_field!(self, f => f.gradient(x, y))
    }
    fn third_directional(&self, x: f64, y: f64, cos: f64, sin: f64) -> f64 {
        with_field!(self, f => f.third_directional(x, y, cos, sin))
    }
}

/// The paper's objective `(x − 1)^4 + (y + 2)^4`, for tests.
#[cfg(test)]
pub(crate) const PAPER: Quartic = EvenPower {
    c1: 1.0,
    c2: 1.0,
    xd: 1.0,
    yd: -2.0,
    offset: 0.0,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quartic_is_the_papers() {
        assert!((PAPER.value(1.6, -1.4) - 0.2592).abs() < 1e-12);
        assert_eq!(PAPER.value(1.0, -2.0), 0.0);
    }

    #[test]
    fn analytic_derivatives_agree_with_finite_differences() {
        struct Numeric(Quartic);
        impl Field for Numeric {
            fn shape(&self, dx: f64, dy: f64) -> f64 {
                self.0.shape(dx, dy)
            }
            fn target(&self) -> (f64, f64) {
                self.0.target()
            }
            fn offset(&self) -> f64 {
                self.0.offset
            }
        }
        let (x, y, th) = (1.7, -1.1, 0.4f64);
        let n = Numeric(PAPER);
        let (g, gn) = (PAPER.gradient(x, y), n.gradient(x, y));
        assert!((g.0 - gn.0).abs() < 1e-6 && (g.1 - gn.1).abs() < 1e-6);
        let (a, b) = (
            PAPER.third_directional(x, y, th.cos(), th.sin()),
            n.third_directional(x, y, th.cos(), th.sin()),
        );
        assert!((a - b).abs() < 1e-3 * a.abs(), "{a} {b}");
    }

    #[test]
    fn light_reading_falls_toward_the_lamp() {
        let l = Light {
            lamp: None,
            xd: 0.8,
            yd: -2.2,
            ambient: 3000.0,
            peak: 2000.0,
            width: 1.0,
            profile: LightProfile::FlatTop,
            offset: 0.0,
        };
        assert!((l.value(0.8, -2.2) - 1000.0).abs() < 1e-9);
        assert!(l.value(1.0, -2.2) < l.value(1.5, -2.2));
    }

    #[test]
    fn the_lamp_reads_1000_below_and_3000_at_0_85_m_and_its_curvature_is_the_formula() {
        let lamp = Lamp::new(0.3294, 0.0, 0.7, 3.095, 12);
        assert!((lamp.reading(0.0) - 1000.0).abs() < 1e-9);
        assert!((lamp.reading(0.85 * 0.85) - 3000.0).abs() < 1.0);
        // c ≈ c₀ + N ρ γ (m+3)/(2 (1+ρ)²) · r²/h².
        let coefficient = 4095.0 * 3.095 * 0.7 * 3.0 / (2.0 * 4.095f64.powi(2));
        let r2 = 1e-6;
        let measured = (lamp.reading(r2) - lamp.reading(0.0)) / r2 * 0.3294f64.powi(2);
        assert!(
            (measured / coefficient - 1.0).abs() < 1e-4,
            "{measured} {coefficient}"
        );
    }

    #[test]
    fn motion_jumps_or_drifts_between_its_times() {
        let step = Motion {
            kind: MotionKind::Step,
            start: 5.0,
            end: 0.0,
            along: (0.5, -0.1),
        };
        assert_eq!(step.displacement(4.99), (0.0, 0.0));
        assert_eq!(step.displacement(5.0), (0.5, -0.1));
        let ramp = Motion {
            kind: MotionKind::Ramp,
            start: 10.0,
            end: 70.0,
            along: (0.03, 0.0),
        };
        assert_eq!(ramp.displacement(0.0), (0.0, 0.0));
        assert!((ramp.displacement(40.0).0 - 0.9).abs() < 1e-12);
        assert!((ramp.displacement(1000.0).0 - 1.8).abs() < 1e-12);
        assert!(!Motion::default().moves());
    }
}
