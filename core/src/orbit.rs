//! The centre of the dither orbit: the position averaged over the last dither period.
//!
//! Inside one period ε the robot swings far around where it is going (the J-term's amplitude
//! is ∝ J), so divergence, `final_distance` and `time_to_0.01` are judged on this average, the
//! position the averaged model (the Lie bracket system) describes. The window holds the last
//! `n = round(ε/h)` grid positions; their mean is exact for every harmonic of the dither when
//! `n·h = ε` and off by the dither amplitude times `|n·h − ε|/ε` otherwise.

/// A sliding mean of equally spaced positions over one dither period. Pushing a position is
/// two stores; the mean is summed when asked for (at output rows, and once a period for the
/// divergence check), so the integrator's step pays almost nothing for it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OrbitCentre {
    xs: Vec<f64>,
    ys: Vec<f64>,
    next: usize,
    full: bool,
    /// The length of the path through the grid positions, m: the distance travelled when the
    /// grid resolves the dither, as output rows a dither period or more apart do not.
    #[serde(default)]
    path: f64,
}

impl OrbitCentre {
    /// A window of one `dither_period` on a grid of `step` (at least one sample).
    pub fn new(dither_period: f64, step: f64) -> Self {
        let n = (dither_period / step).round().clamp(1.0, 1e7) as usize;
        Self {
            xs: vec![0.0; n],
            ys: vec![0.0; n],
            next: 0,
            full: false,
            path: 0.0,
        }
    }

    /// Adds the position at the next grid point; true when that completes a period of the
    /// window (the window then holds exactly the last period).
    #[inline(always)]
    pub fn push(&mut self, x: f64, y: f64) -> bool {
        let i = self.next;
        if self.full || i > 0 {
            let last = if i == 0 { self.xs.len() - 1 } else { i - 1 };
            self.path += chord(self.xs[last], self.ys[last], x, y);
        }
        self.xs[i] = x;
        self.ys[i] = y;
        let wrapped = i + 1 == self.xs.len();
        self.next = if wrapped { 0 } else { i + 1 };
        self.full |= wrapped;
        wrapped
    }

    /// The distance travelled through the grid positions so far, m.
    pub fn path(&self) -> f64 {
        self.path
    }

    /// Whether a whole period has been seen.
    pub fn is_full(&self) -> bool {
        self.full
    }

    /// The mean of the positions seen over the last period (or since the start, before one
    /// period has passed); `None` before the first.
    pub fn centre(&self) -> Option<(f64, f64)> {
        let n = if self.full { self.xs.len() } else { self.next };
        (n > 0).then(|| {
            let mean = |v: &[f64]| v[..n].iter().sum::<f64>() / n as f64;
            (mean(&self.xs), mean(&self.ys))
        })
    }
}

/// [`OrbitCentre`]s of `N` runs on one grid, position by position: a push is two stores of
/// `N` values, and each run's centre is summed in the same order as its own window would.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitLanes<const N: usize> {
    xs: Vec<[f64; N]>,
    ys: Vec<[f64; N]>,
    next: usize,
    full: bool,
    path: [f64; N],
}

impl<const N: usize> OrbitLanes<N> {
    /// A window of one `dither_period` on a grid of `step`, as [`OrbitCentre::new`].
    pub fn new(dither_period: f64, step: f64) -> Self {
        let n = OrbitCentre::new(dither_period, step).xs.len();
        Self {
            xs: vec![[0.0; N]; n],
            ys: vec![[0.0; N]; n],
            next: 0,
            full: false,
            path: [0.0; N],
        }
    }

    /// Adds every run's position at the next grid point; true when that completes a period.
    #[inline(always)]
    pub fn push(&mut self, x: &[f64; N], y: &[f64; N]) -> bool {
        let i = self.next;
        if self.full || i > 0 {
            let last = if i == 0 { self.xs.len() - 1 } else { i - 1 };
            let (xs, ys) = (&self.xs[last], &self.ys[last]);
            for l in 0..N {
                self.path[l] += chord(xs[l], ys[l], x[l], y[l]);
            }
        }
        self.xs[i] = *x;
        self.ys[i] = *y;
        let wrapped = i + 1 == self.xs.len();
        self.next = if wrapped { 0 } else { i + 1 };
        self.full |= wrapped;
        wrapped
    }

    /// Run `l`'s centre, as [`OrbitCentre::centre`] computes it.
    pub fn centre(&self, l: usize) -> Option<(f64, f64)> {
        let n = if self.full { self.xs.len() } else { self.next };
        (n > 0).then(|| {
            let mean = |v: &[[f64; N]]| v[..n].iter().map(|p| p[l]).sum::<f64>() / n as f64;
            (mean(&self.xs), mean(&self.ys))
        })
    }

    /// Run `l`'s distance travelled, as [`OrbitCentre::path`].
    pub fn path(&self, l: usize) -> f64 {
        self.path[l]
    }

    /// Run `l`'s window alone.
    pub fn lane(&self, l: usize) -> OrbitCentre {
        OrbitCentre {
            xs: self.xs.iter().map(|p| p[l]).collect(),
            ys: self.ys.iter().map(|p| p[l]).collect(),
            next: self.next,
            full: self.full,
            path: self.path[l],
        }
    }
}

impl From<&OrbitCentre> for OrbitLanes<1> {
    fn from(orbit: &OrbitCentre) -> Self {
        Self {
            xs: orbit.xs.iter().map(|&x| [x]).collect(),
            ys: orbit.ys.iter().map(|&y| [y]).collect(),
            next: orbit.next,
            full: orbit.full,
            path: [orbit.path],
        }
    }
}

/// The distance between two grid positions.
#[inline(always)]
fn chord(x0: f64, y0: f64, x1: f64, y1: f64) -> f64 {
    let (dx, dy) = (x1 - x0, y1 - y0);
    (dx * dx + dy * dy).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn the_mean_over_a_period_removes_every_harmonic_of_the_dither() {
        let (period, step) = (0.001, 1e-5);
        let mut orbit = OrbitCentre::new(period, step);
        let w = 2.0 * PI / period;
        for k in 0..1234 {
            let t = k as f64 * step;
            let swing = 0.11 * (w * t).sin() + 0.03 * (3.0 * w * t).cos();
            orbit.push(0.5 + 2.0 * t + swing, -1.0 + swing);
        }
        let (x, y) = orbit.centre().unwrap();
        // The drift 2t averages to its value half a window (minus half a step) back.
        let t_mid = (1233.0 - 49.5) * step;
        assert!((x - (0.5 + 2.0 * t_mid)).abs() < 1e-12, "{x}");
        assert!((y + 1.0).abs() < 1e-12, "{y}");
        assert!(orbit.is_full());
    }

    #[test]
    fn before_a_period_the_mean_is_of_what_was_seen() {
        let mut orbit = OrbitCentre::new(1.0, 0.25);
        assert_eq!(orbit.centre(), None);
        orbit.push(1.0, 2.0);
        orbit.push(3.0, 4.0);
        assert_eq!(orbit.centre(), Some((2.0, 3.0)));
        assert!(!orbit.is_full());
    }
}
