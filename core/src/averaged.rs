//! The averaged models of both laws (the paper's Lie bracket systems, LBS) and Theorem 1.
//!
//! With `e(t) = (cos θ(t), sin θ(t))`, `θ = θ0 + Ω t`, `g1 = c J e`, `g2 = a e`:
//!
//! * third order (paper eq. LBS): `ż = [[[g1, g2], g2], g2] = −c a³ D³J(z)[e, e, e] · e`; on the
//!   quartic `C1 (x−xd)^4 + C2 (y−yd)^4` this is linear, with `c1 = 24 c a³ C1`,
//!   `c2 = 24 c a³ C2`;
//! * first order (Dürr et al. 2013): `ż = [g1, g2] = −c a · e eᵀ ∇J(z)`, gradient descent along
//!   the heading: polynomial decay on a quartic. (The dither `2 sqrt(π/ε)` is `sqrt(2ω)`, which
//!   makes the bracket's weight 1; with Dürr's `sqrt(ω)` it would be 1/2.)
//! * bounded (beyond the paper, [`crate::law::bounded`]): `v = A sin(ωt + φ)` with
//!   `dφ = κ dJ / G` averages to `ż = −(κ/ω)(A²/2) · e eᵀ∇J / G`, where the running mean of
//!   |dJ/dt| is `G ≈ max((4/π²) A |∇J|, G_min)`: a normalised gradient descent of constant
//!   speed `κAπ²/(16ω)` while the gradient is seen, a gradient descent of gain
//!   `κA²/(2ωG_min)` at the floor. Here `a` is A and `c` is κ/ω.

use crate::integrate::rk4_integrate;
use crate::law::Order;
use crate::objective::{EvenPower, Field};
use nalgebra::{Matrix2, Vector2};

/// The averaged model of a law on a field.
#[derive(Debug, Clone, Copy)]
pub struct AveragedModel<F: Field> {
    /// The law whose bracket is averaged.
    pub order: Order,
    /// Dither gain a (`g2 = a e`); A for the bounded law.
    pub a: f64,
    /// Feedback gain c (`g1 = c J e`); κ/ω for the bounded law.
    pub c: f64,
    /// Turn rate Ω, rad/s.
    pub turn_rate: f64,
    /// Initial heading θ0, rad.
    pub theta0: f64,
    /// The objective J.
    pub field: F,
    /// `bounded`: G_min (0: none).
    pub gradient_floor: f64,
}

impl<F: Field> AveragedModel<F> {
    /// `ż` at time t.
    pub fn derivative(&self, t: f64, z: &Vector2<f64>) -> Vector2<f64> {
        let (sin, cos) = (self.theta0 + self.turn_rate * t).sin_cos();
        let along = match self.order {
            Order::Third => -self.c * self.a.powi(3) * self.field.third_directional(z[0], z[1], cos, sin),
            Order::First => {
                let (gx, gy) = self.field.gradient(z[0], z[1]);
                -self.c * self.a * (cos * gx + sin * gy)
            }
            Order::Bounded => {
                let (gx, gy) = self.field.gradient(z[0], z[1]);
                let seen = 4.0 / (std::f64::consts::PI.powi(2)) * self.a * gx.hypot(gy);
                let normaliser = seen.max(self.gradient_floor).max(f64::MIN_POSITIVE);
                -self.c * 0.5 * self.a.powi(2) * (cos * gx + sin * gy) / normaliser
            }
        };
        Vector2::new(along * cos, along * sin)
    }

    /// `(t, x̄, ȳ)` every `interval` up to `t_end`, integrated by RK4 with step `step`.
    pub fn trajectory(&self, z0: (f64, f64), t_end: f64, interval: f64, step: f64) -> Vec<(f64, f64, f64)> {
        let mut z = Vector2::new(z0.0, z0.1);
        let mut out = vec![(0.0, z[0], z[1])];
        let mut t = 0.0;
        for t_next in crate::simulate::output_times(t_end, interval).skip(1) {
            z = rk4_integrate(|t, z| self.derivative(t, z), t, z, t_next, step).0;
            t = t_next;
            out.push((t, z[0], z[1]));
        }
        out
    }
}

/// The linear gains of the quartic's third-order LBS: `c1 = 24 c a³ C1`, `c2 = 24 c a³ C2`.
pub fn quartic_gains(a: f64, c: f64, quartic: &EvenPower<4>) -> (f64, f64) {
    let k = 24.0 * c * a.powi(3);
    (k * quartic.c1, k * quartic.c2)
}

/// Which sufficient condition of Theorem 1 holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Theorem1Case {
    /// `c1 ∈ (3c2/5, c2]`.
    I,
    /// `c2 ∈ (3c1/5, c1]`.
    II,
}

/// Theorem 1 evaluated for gains c1, c2 and turn rate Ω.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Theorem1 {
    /// LBS gain c1.
    pub c1: f64,
    /// LBS gain c2.
    pub c2: f64,
    /// The case whose gain ratio holds, if any.
    pub case: Option<Theorem1Case>,
    /// Ω must exceed this (when a case holds).
    pub omega_bound: Option<f64>,
    /// The turn rate Ω judged, rad/s.
    pub omega: f64,
    /// The theorem's conditions hold: the LBS is exponentially stable.
    pub holds: bool,
}

fn omega_bound(lo: f64, hi: f64) -> f64 {
    2.0 * lo * (3.0 * hi - lo) * (2.0 * hi - lo) / (16.0 * lo * lo - (3.0 * hi - lo).powi(2))
}

/// Checks Theorem 1's conditions i) and ii).
pub fn theorem1(c1: f64, c2: f64, omega: f64) -> Theorem1 {
    let in_ratio = |lo: f64, hi: f64| lo > 0.6 * hi && lo <= hi;
    let (case, omega_bound) = if in_ratio(c1, c2) {
        (Some(Theorem1Case::I), Some(omega_bound(c1, c2)))
    } else if in_ratio(c2, c1) {
        (Some(Theorem1Case::II), Some(omega_bound(c2, c1)))
    } else {
        (None, None)
    };
    let holds = omega_bound.is_some_and(|b| omega > b);
    Theorem1 {
        c1,
        c2,
        case,
        omega_bound,
        omega,
        holds,
    }
}

/// The exact exponential rate of the quartic's third-order LBS (a linear system with period
/// π/Ω): `−ln ρ(M) / T` for its monodromy matrix M. Positive means exponential convergence.
pub fn floquet_rate(c1: f64, c2: f64, omega: f64) -> f64 {
    let period = std::f64::consts::PI / omega.abs();
    let a_of = |t: f64| {
        let (s, c) = (omega * t).sin_cos();
        let k = c1 * c.powi(3);
        let l = c2 * s.powi(3);
        Matrix2::new(-c * k, -c * l, -s * k, -s * l)
    };
    let mut m = Matrix2::identity();
    for col in 0..2 {
        let y0 = m.column(col).into_owned();
        let (y, _) = rk4_integrate(|t, y| a_of(t) * y, 0.0, y0, period, period / 2000.0);
        m.set_column(col, &y);
    }
    let tr = m.trace();
    let det = m.determinant();
    let disc = tr * tr - 4.0 * det;
    let rho = if disc >= 0.0 {
        (0.5 * (tr.abs() + disc.sqrt())).abs()
    } else {
        det.sqrt()
    };
    -rho.ln() / period
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::objective::PAPER;

    fn table1_model() -> AveragedModel<crate::objective::Quartic> {
        AveragedModel {
            order: Order::Third,
            a: 0.5,
            c: 0.5,
            turn_rate: 1.4,
            theta0: 0.0,
            field: PAPER,
            gradient_floor: 0.0,
        }
    }

    #[test]
    fn table1_satisfies_theorem1_with_bound_one_half() {
        let (c1, c2) = quartic_gains(0.5, 0.5, &PAPER);
        assert_eq!((c1, c2), (1.5, 1.5));
        let t = theorem1(c1, c2, 1.4);
        assert_eq!(t.case, Some(Theorem1Case::I));
        assert!((t.omega_bound.unwrap() - 0.5).abs() < 1e-12 && t.holds);
        assert!(!theorem1(c1, c2, 0.4).holds);
        assert_eq!(theorem1(1.0, 0.5, 3.0).case, None);
        assert_eq!(theorem1(1.0, 0.8, 3.0).case, Some(Theorem1Case::II));
    }

    #[test]
    fn quartic_lbs_is_the_papers_linear_form() {
        let m = table1_model();
        let (t, z) = (0.7, Vector2::new(1.6, -1.4));
        let (s, c) = (1.4f64 * t).sin_cos();
        let inner = 1.5 * 0.6 * c.powi(3) + 1.5 * 0.6 * s.powi(3);
        let d = m.derivative(t, &z);
        assert!((d[0] + c * inner).abs() < 1e-12 && (d[1] + s * inner).abs() < 1e-12);
    }

    #[test]
    fn floquet_rate_is_positive_where_theorem1_holds() {
        let rate = floquet_rate(1.5, 1.5, 1.4);
        assert!(rate > 0.0, "{rate}");
        // The averaged trajectory decays at that rate: distance ratio over 10 periods.
        let m = table1_model();
        let traj = m.trajectory(
            (1.6, -1.4),
            10.0 * std::f64::consts::PI / 1.4,
            10.0 * std::f64::consts::PI / 1.4,
            1e-3,
        );
        let d = |p: &(f64, f64, f64)| (p.1 - 1.0).hypot(p.2 + 2.0);
        let measured = -(d(&traj[1]) / d(&traj[0])).ln() / traj[1].0;
        assert!((measured - rate).abs() < 0.05 * rate, "{measured} vs {rate}");
    }
}
