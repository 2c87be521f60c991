//! The loop's delay as the node measures it: the ages of the poses (node clock − header
//! stamp) and, with `delay_compensation = "measured"`, the compensation τc the third- and
//! first-order laws get from it, as `esc tune` designs it: the mean delay the law sees
//! (the pose's age when the step uses it) plus half a control period (the zero-order hold).

use esc_core::law::Order;

/// The ages of the latest poses (node clock − header stamp), s.
#[derive(Debug, Clone, Default)]
pub struct Ages {
    recent: std::collections::VecDeque<f64>,
    /// (median, p99), recomputed after every [`Ages::REFRESH`] new ages, not at every step.
    summary: Option<(f64, f64)>,
    since_summary: usize,
}

impl Ages {
    /// How many ages the statistics cover.
    pub const WINDOW: usize = 500;
    /// How many new ages between recomputations of [`Ages::summary`].
    pub const REFRESH: usize = 25;

    /// Records a pose age, s, dropping the oldest beyond [`Ages::WINDOW`].
    pub fn push(&mut self, age: f64) {
        if self.recent.len() == Self::WINDOW {
            self.recent.pop_front();
        }
        self.recent.push_back(age);
        self.since_summary += 1;
        if self.summary.is_none() || self.since_summary >= Self::REFRESH {
            let sorted = self.sorted();
            self.summary = nearest_rank(&sorted, 0.5).zip(nearest_rank(&sorted, 0.99));
            self.since_summary = 0;
        }
    }

    /// The median and the 99th percentile as of the last refresh (None before any age).
    pub fn summary(&self) -> Option<(f64, f64)> {
        self.summary
    }

    /// The `q`-quantile (nearest rank) of the recent ages, if any.
    pub fn quantile(&self, q: f64) -> Option<f64> {
        nearest_rank(&self.sorted(), q)
    }

    fn sorted(&self) -> Vec<f64> {
        let mut sorted: Vec<f64> = self.recent.iter().copied().collect();
        sorted.sort_by(f64::total_cmp);
        sorted
    }
}

/// The `q`-quantile of `sorted` by nearest rank.
fn nearest_rank(sorted: &[f64], q: f64) -> Option<f64> {
    let rank = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len().max(1));
    sorted.get(rank - 1).copied()
}

/// Where the law's delay compensation τc comes from (`delay_compensation` in a robot's table).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DelayCompensation {
    /// The scenario's `law.delay_compensation`, fixed.
    #[default]
    Scenario,
    /// Measured: the median pose age at use plus half a control period, followed as it drifts.
    Measured,
}

impl DelayCompensation {
    /// Why `Measured` cannot serve this robot, if it cannot: the bounded law has no feedback
    /// harmonic to shift (a delay only scales its drift by cos ωτ), and only a J computed from
    /// the pose is as old as the pose.
    pub fn unsupported(self, order: Order, j_from_pose: bool) -> Option<&'static str> {
        match self {
            DelayCompensation::Scenario => None,
            DelayCompensation::Measured if order == Order::Bounded => Some(
                "compensates the third- and first-order laws: the bounded law needs none \
                 (a delay scales its drift by cos ωτ; `esc check` states ωτ)",
            ),
            DelayCompensation::Measured if !j_from_pose => Some(
                "needs measurement = \"known\": a measurement topic carries no stamp, so its age \
                 is not the pose's",
            ),
            DelayCompensation::Measured => None,
        }
    }
}

/// τc from the measured pose age, re-estimated as the age drifts.
#[derive(Debug, Clone)]
pub struct MeasuredDelay {
    /// Half a control period, s: the zero-order hold's mean delay.
    hold: f64,
    /// The pose's age when a step used it, s.
    ages_at_use: Ages,
    /// The τc the law has, s.
    applied: f64,
    /// A change of τc not yet logged.
    unreported: Option<f64>,
}

impl MeasuredDelay {
    /// τc moves only when the estimate is this far from it, s: 1 ms is 3.6° of the feedback
    /// harmonic at Table 2's dither (3ω · 1 ms), small beside the 10–25 ms it compensates.
    pub const DEADBAND: f64 = 1e-3;

    /// For a loop at `rate_hz` whose law starts with `initial` τc.
    pub fn new(rate_hz: f64, initial: f64) -> Self {
        Self {
            hold: 0.5 / rate_hz,
            ages_at_use: Ages::default(),
            applied: initial,
            unreported: None,
        }
    }

    /// A step used a pose `age` seconds old; returns the new τc when it should change.
    pub fn used(&mut self, age: f64) -> Option<f64> {
        if !age.is_finite() {
            return None;
        }
        self.ages_at_use.push(age);
        let (median, _) = self.ages_at_use.summary()?;
        let estimate = median + self.hold;
        if (estimate - self.applied).abs() <= Self::DEADBAND {
            return None;
        }
        self.applied = estimate;
        self.unreported = Some(estimate);
        Some(estimate)
    }

    /// The τc the law has, s.
    pub fn applied(&self) -> f64 {
        self.applied
    }

    /// The median age at use, s (None before any).
    pub fn median_age_at_use(&self) -> Option<f64> {
        self.ages_at_use.summary().map(|s| s.0)
    }

    /// The last change of τc, once, for the log.
    pub fn take_change(&mut self) -> Option<f64> {
        self.unreported.take()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_estimate_is_the_median_age_at_use_plus_half_a_control_period() {
        let mut d = MeasuredDelay::new(50.0, 0.0);
        assert_eq!(d.used(0.02), Some(0.02 + 0.01));
        assert_eq!(d.take_change(), Some(0.03));
        assert_eq!(d.take_change(), None);
        for _ in 0..30 {
            assert_eq!(d.used(0.0205), None, "within the dead band");
        }
        assert_eq!(d.applied(), 0.03);
        assert_eq!(d.used(f64::NAN), None);
    }

    #[test]
    fn measured_compensation_is_refused_where_it_cannot_hold() {
        let m = DelayCompensation::Measured;
        assert!(m.unsupported(Order::Bounded, true).unwrap().contains("bounded"));
        assert!(m.unsupported(Order::Third, false).unwrap().contains("known"));
        assert_eq!(m.unsupported(Order::Third, true), None);
        assert_eq!(
            DelayCompensation::Scenario.unsupported(Order::Bounded, false),
            None
        );
    }

    #[test]
    fn it_follows_a_drifting_age() {
        let mut d = MeasuredDelay::new(100.0, 0.0);
        for _ in 0..Ages::WINDOW {
            d.used(0.010);
        }
        assert!((d.applied() - 0.015).abs() < 1e-15, "{}", d.applied());
        for _ in 0..Ages::WINDOW {
            d.used(0.025);
        }
        assert_eq!(d.median_age_at_use(), Some(0.025));
        assert!((d.applied() - 0.030).abs() < 1e-15, "{}", d.applied());
    }
}
