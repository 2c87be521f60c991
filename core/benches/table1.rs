//! `cargo bench -p esc-core --bench table1`: wall time of the 100 s Table 1 run (10^7 RK4 steps
//! at ε/100), single thread, best and median of 7, next to a plain RK4 of the same equation
//! that calls sin/cos at every stage.

use esc_core::integrate::rk4_integrate;
use esc_core::{preset, Simulation};
use nalgebra::Vector2;
use std::hint::black_box;
use std::time::Instant;

#[path = "../tests/reference/mod.rs"]
mod reference;

fn time<F: FnMut()>(runs: usize, mut f: F) -> (f64, f64) {
    let mut times: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    (times[0], times[runs / 2])
}

fn main() {
    let s = preset("table1").unwrap();
    let mut steps = 0;
    let (best, median) = time(7, || {
        let mut sim = Simulation::new(&s).unwrap();
        for k in 1..=10_000u32 {
            sim.advance_to(f64::from(k) * 0.01);
        }
        steps = sim.steps();
        black_box(sim.sample());
    });
    println!(
        "table1 100 s, {steps} RK4 steps: best {best:.3} s, median {median:.3} s ({:.1} ns/step)",
        best / steps as f64 * 1e9
    );

    let paper = reference::paper_third_order(&s);
    let (plain, _) = time(3, || {
        let z0 = Vector2::new(s.robot.x0, s.robot.y0);
        black_box(rk4_integrate(&paper, 0.0, z0, 10.0, s.step()));
    });
    println!(
        "plain RK4 with sin/cos per stage, 10 s (10^6 steps): {plain:.3} s ({:.1} ns/step, {:.1}x slower)",
        plain / 1e6 * 1e9,
        plain / 1e6 / (best / steps as f64)
    );
}
