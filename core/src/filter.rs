//! The optional high-pass filter of the measurement (paper eq. full_unicycle_system_with_hpf).
//!
//! `J̃ = J − e h`, `ḣ = J − e h`: h low-passes J, so J̃ is J with its slow part removed (a
//! light sensor's ambient reading, say). Note that `ḣ = J̃`.

/// Filter constant and state; `e` is the paper's e (rad/s), `h` its filter state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HighPass {
    /// Filter constant e, rad/s.
    pub e: f64,
    /// Filter state h.
    pub h: f64,
}

impl HighPass {
    /// A filter of constant `e` (rad/s) starting at state `h0`.
    pub fn new(e: f64, h0: f64) -> Self {
        Self { e, h: h0 }
    }

    /// J̃ for a measurement `j` at filter state `h`.
    #[inline(always)]
    pub fn output(e: f64, h: f64, j: f64) -> f64 {
        j - e * h
    }

    /// Advances h over `dt` with the input held at `j` (exact zero-order-hold discretisation,
    /// the sampled-data controller's update).
    pub fn hold_step(&mut self, j: f64, dt: f64) {
        if self.e == 0.0 {
            self.h += j * dt;
            return;
        }
        let decay = (-self.e * dt).exp();
        self.h = self.h * decay + (1.0 - decay) / self.e * j;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hold_step_matches_the_exact_solution() {
        // ḣ = j − e h with j constant: h(t) = j/e + (h0 − j/e) e^(−e t).
        let (e, h0, j, dt) = (6.0, 0.3, 2.0, 0.017);
        let mut f = HighPass::new(e, h0);
        for _ in 0..10 {
            f.hold_step(j, dt);
        }
        let exact = j / e + (h0 - j / e) * (-e * 10.0 * dt).exp();
        assert!((f.h - exact).abs() < 1e-14);
    }

    #[test]
    fn constant_input_is_removed() {
        let mut f = HighPass::new(1.0, 0.0);
        for _ in 0..4000 {
            f.hold_step(500.0, 0.01);
        }
        assert!(HighPass::output(f.e, f.h, 500.0).abs() < 1e-6);
    }
}
