//! # esc-core: exponentially convergent extremum seeking for a unicycle
//!
//! The paper's closed loop, module by module in the paper's order.
//!
//! * [`law`]: the dithers of conditions C1 and C3 and the velocity laws they make,
//!   `v = 2 ω^(3/4) (3 c J̃ sin 3ωt + a cos ωt)` (third order) and the first-order baseline.
//!   Beyond the paper: the bounded law, and the rest supervisor (`law::rest`) that brings
//!   either to rest at the source and restarts it when the readings change.
//! * [`filter`]: the optional high-pass filter `J̃ = J − e h`, `ḣ = J − e h`.
//! * [`unicycle`]: the kinematics `ẋ = v cos θ`, `ẏ = v sin θ`, `θ̇ = Ω`, exact arcs under held
//!   commands, and the robot's speed limits and command quantisation.
//! * [`objective`]: the fields J the robot minimises: the paper's quartic, quadratic, even
//!   powers, and a light sensor's reading.
//! * [`measurement`]: what the controller sees of J: transport delay, seeded Gaussian noise
//!   held over a sample time, quantisation.
//! * [`integrate`]: fixed-step RK4 with an exactly split last step, and rotating phasors that
//!   replace sin/cos in the inner loop.
//! * [`controller`]: the sampled-data controller (measured J at t → v, Ω) that the sampled
//!   simulation, the FMUs and the zenoh node share.
//! * [`orbit`]: the centre of the dither orbit (the position averaged over one dither
//!   period), on which divergence, `final_distance` and `time_to_0.01` are judged.
//! * [`estimate`]: where the source is, a local quadratic fitted to the readings a
//!   settling robot takes, with the 95 % radius of its uncertainty.
//! * [`simulate`]: the closed loop in `continuous` or `sampled` mode, divergence detection,
//!   output rows and the run summary.
//! * [`snapshot`]: a run's state as a checked byte string, for FMU state save and restore.
//! * [`averaged`]: the averaged models (the paper's Lie bracket systems, LBS) of both laws,
//!   Theorem 1 and the averaged model's exact exponential rate.
//! * [`tuning`]: the design tools: every condition a scenario must meet (`esc check`), the
//!   delay rule `ε = 2τ/k` with compensation τc = τ, and the method that proposes a, c, ε, Ω and
//!   the filter for a robot and a wanted convergence time (`esc tune`).
//! * [`scenario`]: a whole experiment as sections and keys, with validation that names the
//!   key and the value, and the paper's scenarios as presets.

pub mod averaged;
pub mod controller;
pub mod estimate;
pub mod filter;
pub mod integrate;
pub mod law;
pub mod measurement;
pub mod objective;
pub mod orbit;
pub mod scenario;
pub mod simulate;
pub mod snapshot;
pub mod tuning;
pub mod unicycle;

pub use controller::{Controller, ControllerError};
pub use scenario::{presets::preset, Scenario, ScenarioError};
pub use simulate::{run, Sample, Simulation, Summary};
