//! Range checks of every scenario value.

use super::error::{invalid, ScenarioError};
use super::sections::{ControlMode, ObjectiveKind, Scenario};
use crate::law::{Order, RestMode};
use crate::objective::MotionKind;
use crate::unicycle::Quantisation;

fn require(key: &str, value: f64, ok: bool, reason: &str) -> Result<(), ScenarioError> {
    if ok {
        Ok(())
    } else {
        Err(invalid(key, value, reason))
    }
}

fn positive(key: &str, value: f64) -> Result<(), ScenarioError> {
    require(
        key,
        value,
        value.is_finite() && value > 0.0,
        "must be a finite number > 0",
    )
}

fn fraction(key: &str, value: f64) -> Result<(), ScenarioError> {
    require(
        key,
        value,
        (0.0..1.0).contains(&value),
        "must be a number ≥ 0 and < 1",
    )
}

fn non_negative(key: &str, value: f64) -> Result<(), ScenarioError> {
    require(
        key,
        value,
        value.is_finite() && value >= 0.0,
        "must be a finite number ≥ 0",
    )
}

fn finite(key: &str, value: f64) -> Result<(), ScenarioError> {
    require(key, value, value.is_finite(), "must be a finite number")
}

fn limit(key: &str, value: f64) -> Result<(), ScenarioError> {
    require(
        key,
        value,
        value > 0.0 && !value.is_nan(),
        "must be > 0 (inf for no limit)",
    )
}
/// The most integration steps a run may take.
const MAX_STEPS: f64 = 1e11;

impl Scenario {
    /// Without `sim.step`, refuses the ε or control rate whose implicit step would make the run
    /// take more than [`MAX_STEPS`] steps.
    fn implicit_step_in_range(&self) -> Result<(), ScenarioError> {
        if self.sim.t_end / self.step() <= MAX_STEPS {
            return Ok(());
        }
        let (key, value, step) = match self.control.mode {
            ControlMode::Continuous => ("law.epsilon", self.law.epsilon, "ε/100"),
            ControlMode::Sampled => (
                "control.rate_hz",
                self.control.rate_hz,
                "a tenth of the control period",
            ),
        };
        Err(invalid(
            key,
            value,
            &format!("the integration step {step} makes sim.t_end a run of more than 1e11 steps: raise {key} or set sim.step"),
        ))
    }

    /// Refuses `key = value` when it makes more than [`MAX_STEPS`] events (`rate` a second)
    /// in `sim.t_end`.
    fn events_in_range(&self, key: &str, value: f64, rate: f64) -> Result<(), ScenarioError> {
        require(
            key,
            value,
            self.sim.t_end * rate <= MAX_STEPS,
            "makes more than 1e11 events in sim.t_end",
        )
    }

    /// Refuses `key = value` (in force when `used`) outside the sampled mode, whose sample
    /// sequence it needs.
    fn sampled_only(
        &self,
        key: &str,
        value: impl std::fmt::Display,
        used: bool,
    ) -> Result<(), ScenarioError> {
        if used && self.control.mode != ControlMode::Sampled {
            return Err(invalid(
                key,
                value,
                "works sample by sample: set control.mode = \"sampled\"",
            ));
        }
        Ok(())
    }

    /// Checks every value's range, section by section; the error names the first bad key and
    /// its value.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.validate_law()?;
        self.validate_filter()?;
        self.validate_objective()?;
        self.validate_measurement()?;
        self.validate_robot()?;
        self.validate_control()?;
        self.validate_sim()
    }

    /// `[law]`: the gains, the dither, the bounded law's keys and the rest supervisor.
    fn validate_law(&self) -> Result<(), ScenarioError> {
        let l = &self.law;
        positive("law.a", l.a)?;
        positive("law.c", l.c)?;
        positive("law.epsilon", l.epsilon)?;
        finite("law.omega", l.omega)?;
        non_negative("law.delay_compensation", l.delay_compensation)?;
        if l.kappa == 0 {
            return Err(invalid("law.kappa", 0, "must be an integer ≥ 1"));
        }
        positive("law.speed_amplitude", l.speed_amplitude)?;
        non_negative("law.phase_gain", l.phase_gain)?;
        positive("law.gradient_time", l.gradient_time)?;
        non_negative("law.gradient_floor", l.gradient_floor)?;
        non_negative("law.increment_clip", l.increment_clip)?;
        positive("law.rest_window", l.rest_window)?;
        positive("law.rest_decay", l.rest_decay)?;
        fraction("law.rest_resolution", l.rest_resolution)?;
        self.sampled_only("law.rest", "\"auto\"", l.rest != RestMode::Off)?;
        if l.order == Order::Bounded && self.control.mode != ControlMode::Sampled {
            return Err(invalid(
                "law.order",
                "\"bounded\"",
                "the bounded law integrates the measured changes of J sample by sample: set \
                 control.mode = \"sampled\" (control.rate_hz = 100/law.epsilon is as fine as \
                 the continuous mode's step)",
            ));
        }
        Ok(())
    }

    /// `[filter]`: the high-pass filter's gain (when it is on) and its initial state.
    fn validate_filter(&self) -> Result<(), ScenarioError> {
        let f = &self.filter;
        if f.enabled {
            positive("filter.e", f.e)?;
        }
        finite("filter.h0", f.h0)
    }

    /// `[objective]`: the field's target and shape, the light sensor, and the target's motion.
    fn validate_objective(&self) -> Result<(), ScenarioError> {
        let o = &self.objective;
        finite("objective.xd", o.xd)?;
        finite("objective.yd", o.yd)?;
        finite("objective.offset", o.offset)?;
        match o.kind {
            ObjectiveKind::Light => {
                finite("objective.ambient", o.ambient)?;
                positive("objective.peak", o.peak)?;
                positive("objective.width", o.width)?;
            }
            _ => {
                positive("objective.c1", o.c1)?;
                positive("objective.c2", o.c2)?;
            }
        }
        positive("objective.lamp_height", o.lamp_height)?;
        non_negative("objective.lambertian_order", o.lambertian_order)?;
        positive("objective.photo_gamma", o.photo_gamma)?;
        positive("objective.divider_ratio", o.divider_ratio)?;
        if !(1..=24).contains(&o.adc_bits) {
            return Err(invalid(
                "objective.adc_bits",
                o.adc_bits,
                "must be an integer from 1 to 24",
            ));
        }
        self.validate_motion()?;
        if o.kind == ObjectiveKind::Power && ![2, 4, 6, 8].contains(&o.power) {
            return Err(invalid(
                "objective.power",
                o.power,
                "must be an even power: 2, 4, 6 or 8",
            ));
        }
        Ok(())
    }

    /// The target's motion: its times, displacement and velocity.
    fn validate_motion(&self) -> Result<(), ScenarioError> {
        let o = &self.objective;
        non_negative("objective.motion_start", o.motion_start)?;
        non_negative("objective.motion_end", o.motion_end)?;
        for (key, value) in [
            ("objective.motion_dx", o.motion_dx),
            ("objective.motion_dy", o.motion_dy),
            ("objective.motion_vx", o.motion_vx),
            ("objective.motion_vy", o.motion_vy),
        ] {
            finite(key, value)?;
        }
        if o.motion == MotionKind::Ramp {
            require(
                "objective.motion_end",
                o.motion_end,
                o.motion_end >= o.motion_start,
                "must not be before objective.motion_start",
            )?;
        }
        self.sampled_only("objective.motion", "a motion", o.motion != MotionKind::None)
    }

    /// `[measurement]`: noise, lag, delay, quantum and the sampling of the sensor.
    fn validate_measurement(&self) -> Result<(), ScenarioError> {
        let m = &self.measurement;
        non_negative("measurement.noise_variance", m.noise_variance)?;
        non_negative("measurement.noise_sample_time", m.noise_sample_time)?;
        self.sampled_only(
            "measurement.noise_sample_time",
            "0",
            m.noise_sample_time == 0.0 && m.noise_variance > 0.0,
        )?;
        non_negative("measurement.lag", m.lag)?;
        self.sampled_only("measurement.lag", m.lag, m.lag > 0.0)?;
        non_negative("measurement.delay", m.delay)?;
        non_negative("measurement.quantum", m.quantum)?;
        non_negative("measurement.sample_rate_hz", m.sample_rate_hz)?;
        self.events_in_range("measurement.sample_rate_hz", m.sample_rate_hz, m.sample_rate_hz)?;
        if m.noise_sample_time > 0.0 {
            self.events_in_range(
                "measurement.noise_sample_time",
                m.noise_sample_time,
                1.0 / m.noise_sample_time,
            )?;
        }
        non_negative("measurement.delay_jitter", m.delay_jitter)?;
        require(
            "measurement.delay_jitter",
            m.delay_jitter,
            m.delay_jitter == 0.0 || m.sample_rate_hz > 0.0,
            "needs measurement.sample_rate_hz > 0 (each sample gets its own age)",
        )
    }

    /// `[robot]`: the start pose, the speed limits and the command quanta.
    fn validate_robot(&self) -> Result<(), ScenarioError> {
        let r = &self.robot;
        finite("robot.x0", r.x0)?;
        finite("robot.y0", r.y0)?;
        finite("robot.theta0", r.theta0)?;
        limit("robot.v_max", r.v_max)?;
        limit("robot.omega_max", r.omega_max)?;
        non_negative("robot.v_quantum", r.v_quantum)?;
        non_negative("robot.omega_quantum", r.omega_quantum)?;
        require(
            "robot.v_quantum",
            r.v_quantum,
            r.v_quantum < r.v_max,
            "must be below robot.v_max",
        )
    }

    /// `[control]`: the sampled controller's rate and the quantisation mode.
    fn validate_control(&self) -> Result<(), ScenarioError> {
        positive("control.rate_hz", self.control.rate_hz)?;
        self.events_in_range("control.rate_hz", self.control.rate_hz, self.control.rate_hz)?;
        if self.control.quantisation == Quantisation::ErrorFeedback
            && self.control.mode != ControlMode::Sampled
        {
            return Err(invalid(
                "control.quantisation",
                "\"error-feedback\"",
                "needs control.mode = \"sampled\" (it carries a remainder from sample to sample)",
            ));
        }
        Ok(())
    }

    /// `[sim]`: the end time, the step, the output interval and the divergence guard.
    fn validate_sim(&self) -> Result<(), ScenarioError> {
        let s = &self.sim;
        positive("sim.t_end", s.t_end)?;
        match s.step {
            Some(h) => {
                positive("sim.step", h)?;
                require(
                    "sim.step",
                    h,
                    s.t_end / h <= MAX_STEPS,
                    "more than 1e11 steps: raise sim.step",
                )?;
            }
            None => self.implicit_step_in_range()?,
        }
        positive("sim.output_interval", s.output_interval)?;
        require(
            "sim.output_interval",
            s.output_interval,
            s.t_end / s.output_interval <= 1e8,
            "more than 1e8 rows: raise sim.output_interval",
        )?;
        positive("sim.divergence_distance", s.divergence_distance)?;
        require(
            "sim.divergence_factor",
            s.divergence_factor,
            s.divergence_factor > 1.0,
            "must be > 1",
        )
    }
}
