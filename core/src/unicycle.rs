//! Unicycle kinematics (paper eq. main_unicycle) and the robot's command limits.
//!
//! `ẋ = v cos θ`, `ẏ = v sin θ`, `θ̇ = Ω`. With v and Ω held over an interval the motion is an
//! arc, integrated exactly here (the sampled-data loop); the continuous loop lives in
//! [`crate::integrate`].

use serde::{Deserialize, Serialize};

/// Position (m) and heading (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// Position x, m.
    pub x: f64,
    /// Position y, m.
    pub y: f64,
    /// Heading θ, rad.
    pub theta: f64,
}

/// A velocity command: forward speed v (m/s) and turn rate Ω (rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Command {
    /// Forward speed v, m/s.
    pub v: f64,
    /// Turn rate Ω, rad/s.
    pub omega: f64,
}

impl Command {
    /// Zero speed and turn rate.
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

    /// Distance from the pose's position to (x, y), m.
    pub fn distance_to(&self, x: f64, y: f64) -> f64 {
        (self.x - x).hypot(self.y - y)
    }
}

/// How a controller puts its commands on the robot's quantisation grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Quantisation {
    /// Send what the robot would execute: the command truncated toward zero. Parts of the law
    /// smaller than a quantum (the J-term near the target) are lost.
    #[default]
    Truncate,
    /// Send the nearest multiple of the quantum to the command plus the part of earlier commands
    /// not yet sent (first-order error feedback, as in a sigma-delta modulator): the executed
    /// speed's running integral stays within a quantum-period of the wanted one, so parts of
    /// the law below a quantum still move the robot on average.
    ErrorFeedback,
}

/// Speed limits and command quantisation of a robot. A limit of +∞ and a quantum of 0 disable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Speed limit, m/s.
    pub v_max: f64,
    /// Turn-rate limit, rad/s.
    pub omega_max: f64,
    /// Commands are truncated toward zero to a multiple of this (TurtleBot3: 0.01 m/s).
    pub v_quantum: f64,
    /// Turn-rate commands are truncated toward zero to a multiple of this, rad/s.
    pub omega_quantum: f64,
}

impl Limits {
    /// No limits and no quantisation.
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

    /// `value` saturated to ±`max`, then truncated toward zero to a multiple of `quantum` (0: none).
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

    /// [`Quantisation::ErrorFeedback`] of `command` with the part `carried` of earlier ones
    /// not yet sent: the command to send (exact multiples of the quanta, which truncation
    /// keeps) and what is carried on.
    pub fn apply_with_feedback(&self, command: Command, carried: Command) -> (Command, Command) {
        let (v, carried_v) = Self::feedback(command.v, self.v_max, self.v_quantum, carried.v);
        let (omega, carried_omega) =
            Self::feedback(command.omega, self.omega_max, self.omega_quantum, carried.omega);
        (
            Command { v, omega },
            Command {
                v: carried_v,
                omega: carried_omega,
            },
        )
    }

    fn feedback(value: f64, max: f64, quantum: f64, carried: f64) -> (f64, f64) {
        let saturated = value.clamp(-max, max);
        if quantum <= 0.0 {
            return (saturated, 0.0);
        }
        let top = ((max / quantum) * (1.0 + 1e-12)).floor();
        let wanted = saturated + carried;
        let sent = (wanted / quantum).round().clamp(-top, top) * quantum;
        // At the limit the excess is not owed: carrying it would wind up.
        (sent, (wanted - sent).clamp(-quantum, quantum))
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
    fn error_feedback_sends_on_the_grid_and_keeps_the_mean() {
        let burger = Limits {
            v_max: 0.22,
            omega_max: 2.84,
            v_quantum: 0.01,
            omega_quantum: 0.01,
        };
        // 0.0037 m/s is below the quantum: truncation sends nothing, error feedback sends
        // 0.01 on 37 of every 100 steps.
        let wanted = Command {
            v: 0.0037,
            omega: 1.405,
        };
        assert_eq!(burger.apply(wanted).v, 0.0);
        let (mut carried, mut sum_v, mut sum_omega) = (Command::STOP, 0.0, 0.0);
        for _ in 0..1000 {
            let (sent, next) = burger.apply_with_feedback(wanted, carried);
            assert_eq!(burger.apply(sent), sent, "{sent:?} is not on the grid");
            assert!(next.v.abs() <= 0.005 + 1e-15 && next.omega.abs() <= 0.005 + 1e-15);
            (carried, sum_v, sum_omega) = (next, sum_v + sent.v, sum_omega + sent.omega);
        }
        assert!((sum_v / 1000.0 - 0.0037).abs() < 1e-5, "{}", sum_v / 1000.0);
        assert!(
            (sum_omega / 1000.0 - 1.405).abs() < 1e-5,
            "{}",
            sum_omega / 1000.0
        );
        // Saturated: the limit is sent and nothing winds up.
        let (sent, next) = burger.apply_with_feedback(Command { v: 5.0, omega: -9.0 }, carried);
        assert_eq!((sent.v, sent.omega), (0.22, -2.84));
        assert!(next.v.abs() <= 0.01 && next.omega.abs() <= 0.01);
        // Without quanta it is saturation alone.
        let (sent, next) = Limits::NONE.apply_with_feedback(wanted, Command::STOP);
        assert_eq!((sent, next), (wanted, Command::STOP));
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
