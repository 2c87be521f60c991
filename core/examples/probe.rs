use esc_core::{preset, run};
use std::time::Instant;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let s = preset(&args[1]).unwrap().with_assignments(&args[2..]).unwrap();
    let t = Instant::now();
    let mut first = None;
    let mut n = 0;
    let sum = run(&s, |r| {
        if first.is_none() {
            first = Some(*r);
        }
        n += 1;
    })
    .unwrap();
    println!(
        "{:.3}s rows={n} first={:?}\n{:?}",
        t.elapsed().as_secs_f64(),
        first.unwrap(),
        sum
    );
}
