//! Unicycle kinematics (paper eq. main_unicycle) and the robot's command limits.
//!
//! `ẋ = v cos θ`, `ẏ = v sin θ`, `θ̇ = Ω`. With v and Ω held over an interval the motion is an
//! arc, integrated exactly here (the sampled-data loop); the continuous loop lives in
//! [`crate::integrate`].

use serde::{Deserialize, Serialize};

/// Position (m) and heading (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
}

/// A velocity command: forward speed v (m/s) and turn rate Ω (rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Command {
    pub v: f64,
    pub omega: f64,
}

impl Command {
    pub const STOP: Command = Command { v: 0.0, omega: 0.0 };
}

/// `sin(u)/u`, accurate near 0.
fn sinc(u: f64) -> f64 {
    if u.abs() < 1e-4 {
        1.0 - u * u / 6.0
    } else {
        u.sin() / u
    }
}

impl Pose {
    /// The pose after `dt` seconds of the command held constant (exact arc).
    pub fn advanced(&self, command: Command, dt: f64) -> Pose {
        let half_turn = 0.5 * command.omega * dt;
        let chord = command.v * dt * sinc(half_turn);
        let (s, c) = (self.theta + half_turn).sin_cos();
        Pose {
            x: self.x + chord * c,
            y: self.y + chord * s,
            theta: self.theta + command.omega * dt,
        }
    }

    pub fn distance_to(&self, x: f64, y: f64) -> f64 {
        (self.x - x).hypot(self.y - y)
    }
}

/// Speed limits and command quantisation of a robot. A limit of +∞ and a quantum of 0 disable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    pub v_max: f64,
    pub omega_max: f64,
    /// Commands are truncated toward zero to a multiple of this (TurtleBot3: 0.01 m/s).
    pub v_quantum: f64,
    pub omega_quantum: f64,
}

impl Limits {
    pub const NONE: Limits = Limits {
        v_max: f64::INFINITY,
        omega_max: f64::INFINITY,
        v_quantum: 0.0,
        omega_quantum: 0.0,
    };

    /// The command the robot executes: saturated, then truncated to the quantum.
    #[inline(always)]
    pub fn apply(&self, command: Command) -> Command {
        Command {
            v: Self::limit(command.v, self.v_max, self.v_quantum),
            omega: Self::limit(command.omega, self.omega_max, self.omega_quantum),
        }
    }

    #[inline(always)]
    pub fn limit(value: f64, max: f64, quantum: f64) -> f64 {
        let saturated = value.clamp(-max, max);
        if quantum > 0.0 {
            // The relative nudge keeps exact multiples (0.22 / 0.01 = 21.999…) on their step.
            ((saturated / quantum) * (1.0 + 1e-12)).trunc() * quantum
        } else {
            saturated
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arc_matches_fine_euler_integration() {
        let start = Pose {
            x: 1.0,
            y: -2.0,
            theta: 0.3,
        };
        let cmd = Command { v: 0.2, omega: 1.4 };
        let exact = start.advanced(cmd, 2.0);
        let mut p = start;
        let n = 200_000;
        let dt = 2.0 / f64::from(n);
        for _ in 0..n {
            p = Pose {
                x: p.x + cmd.v * dt * (p.theta + 0.5 * cmd.omega * dt).cos(),
                y: p.y + cmd.v * dt * (p.theta + 0.5 * cmd.omega * dt).sin(),
                theta: p.theta + cmd.omega * dt,
            };
        }
        assert!((exact.x - p.x).abs() < 1e-9 && (exact.y - p.y).abs() < 1e-9);
        let straight = start.advanced(Command { v: 1.0, omega: 0.0 }, 1.0);
        assert!((straight.x - (1.0 + 0.3f64.cos())).abs() < 1e-15);
    }

    #[test]
    fn turtlebot_truncation_and_saturation() {
        let burger = Limits {
            v_max: 0.22,
            omega_max: 2.84,
            v_quantum: 0.01,
            omega_quantum: 0.01,
        };
        let c = burger.apply(Command {
            v: 0.2199,
            omega: -3.5,
        });
        assert!((c.v - 0.21).abs() < 1e-12);
        assert!((c.omega + 2.84).abs() < 1e-12);
        assert_eq!(
            burger
                .apply(Command {
                    v: -0.0099,
                    omega: 0.0
                })
                .v,
            0.0
        );
        assert_eq!(Limits::NONE.apply(Command { v: 705.7, omega: 1.4 }).v, 705.7);
    }
}
