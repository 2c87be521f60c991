//! What a scenario builds: the law, the objective, the limits, the step and the divergence bound.

use super::sections::{ControlMode, ObjectiveKind, Scenario};
use crate::law::{BoundedLaw, Order, VelocityLaw};
use crate::objective::{EvenPower, Lamp, Light, Motion, MotionKind, Objective};
use crate::unicycle::Limits;

impl Scenario {
    /// The distance from the target beyond which a run is stopped as diverged:
    /// `min(divergence_distance, max(divergence_factor × initial distance, 0.5 m))`.
    pub fn divergence_bound(&self) -> f64 {
        let initial = (self.robot.x0 - self.objective.xd).hypot(self.robot.y0 - self.objective.yd);
        self.sim
            .divergence_distance
            .min((self.sim.divergence_factor * initial).max(0.5))
    }

    /// The `[law]` velocity law with its delay compensation (a = A for `bounded`).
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

    /// The objective J of `[objective]`.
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
            (ObjectiveKind::Light | ObjectiveKind::Lamp, _) => Objective::Light(Light {
                lamp: (o.kind == ObjectiveKind::Lamp).then(|| {
                    Lamp::new(
                        o.lamp_height,
                        o.lambertian_order,
                        o.photo_gamma,
                        o.divider_ratio,
                        o.adc_bits,
                    )
                }),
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

    /// How the field's minimiser moves (`objective.motion*`).
    pub fn motion(&self) -> Motion {
        let o = &self.objective;
        Motion {
            kind: o.motion,
            start: o.motion_start,
            end: o.motion_end,
            along: match o.motion {
                MotionKind::Ramp => (o.motion_vx, o.motion_vy),
                _ => (o.motion_dx, o.motion_dy),
            },
        }
    }

    /// The robot's limits and quanta of `[robot]`.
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
