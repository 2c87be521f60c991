//! `cargo bench -p esc-core --bench lanes`: the sweep workload (`noise-low`,
//! `sim.t_end = 20`, seeds 1..=64) on one thread, each run alone and in lanes of
//! [`LANES`], alternated, best of 3; checks the summaries are identical and prints both rates.

use esc_core::simulate::{run_lanes, LANES};
use esc_core::{preset, run, Scenario, Summary};
use std::time::Instant;

fn timed<T>(f: impl FnOnce() -> T) -> (f64, T) {
    let start = Instant::now();
    let result = f();
    (start.elapsed().as_secs_f64(), result)
}

fn main() {
    let seeds = 64u64;
    let scenarios: Vec<Scenario> = (1..=seeds)
        .map(|seed| {
            preset("noise-low")
                .and_then(|s| s.with_assignments(&["sim.t_end=20", &format!("measurement.seed={seed}")]))
                .expect("the preset takes these keys")
        })
        .collect();
    // Alternated, best of 3 each: the machine's speed drifts between rounds.
    let (mut alone, mut laned) = (f64::INFINITY, f64::INFINITY);
    let (mut alone_summaries, mut laned_summaries) = (Vec::new(), Vec::new());
    for _ in 0..3 {
        let (wall, summaries) =
            timed(|| -> Vec<Summary> { scenarios.iter().map(|s| run(s, |_| {}).expect("valid")).collect() });
        (alone, alone_summaries) = (alone.min(wall), summaries);
        let (wall, summaries) = timed(|| -> Vec<Summary> {
            scenarios
                .chunks(LANES)
                .flat_map(|group| run_lanes(group, |_, _| {}).expect("one lane key"))
                .collect()
        });
        (laned, laned_summaries) = (laned.min(wall), summaries);
    }
    let identical = alone_summaries == laned_summaries;
    let rate = |wall: f64| seeds as f64 / wall;
    println!(
        "noise-low, t_end 20 s, {seeds} seeds, 1 thread: alone {:.2} runs/s ({alone:.2} s), \
         {LANES} lanes {:.2} runs/s ({laned:.2} s): {:.2}x; summaries {}",
        rate(alone),
        rate(laned),
        alone / laned,
        if identical { "identical" } else { "DIFFER" }
    );
    assert!(identical, "lanes changed the results");
}
