//! Freshness of the inputs: a value with the time it arrived, and the rule that makes it stale.

/// The latest value of an input and when it arrived (node time, s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Latest<T> {
    /// The value.
    pub value: T,
    /// When it arrived, node time, s.
    pub arrived: f64,
}

/// An input is fresh while it is younger than `timeout`; one from the future (a clock that
/// restarted) is stale too.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Watchdog {
    /// The age beyond which an input is stale, s.
    pub timeout: f64,
}

impl Watchdog {
    /// Whether `input` arrived at most `timeout` before `now` and not after it (None: never fresh).
    pub fn is_fresh<T>(&self, input: &Option<Latest<T>>, now: f64) -> bool {
        input.as_ref().is_some_and(|l| {
            let age = now - l.arrived;
            (0.0..=self.timeout).contains(&age)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stale_after_timeout_and_from_the_future() {
        let w = Watchdog { timeout: 0.5 };
        let l = Some(Latest {
            value: 1.0,
            arrived: 10.0,
        });
        assert!(w.is_fresh(&l, 10.5));
        assert!(!w.is_fresh(&l, 10.51));
        assert!(!w.is_fresh(&l, 9.0));
        assert!(!w.is_fresh::<f64>(&None, 0.0));
    }
}
