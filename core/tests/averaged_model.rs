//! The full closed loop against independent computations: a plain RK4 of the paper's equation
//! with sin/cos at every stage, and the averaged (Lie bracket) systems.

use esc_core::averaged::AveragedModel;
use esc_core::integrate::rk4_integrate;
use esc_core::objective::Objective;
use esc_core::{preset, Scenario, Simulation};
use nalgebra::Vector2;

mod reference;

fn distance(s: &Scenario, x: f64, y: f64) -> f64 {
    (x - s.objective.xd).hypot(y - s.objective.yd)
}

/// Full system vs averaged system at every output time: the distance envelopes agree.
fn compare_with_averaged(s: &Scenario, relative: f64, absolute: f64) -> (f64, f64) {
    let Objective::Quartic(field) = s.objective() else {
        panic!("quartic scenario")
    };
    let model = AveragedModel {
        order: s.law.order,
        a: s.law.a,
        c: s.law.c,
        turn_rate: s.law.omega,
        theta0: s.robot.theta0,
        field,
        gradient_floor: 0.0,
    };
    let averaged = model.trajectory((s.robot.x0, s.robot.y0), s.sim.t_end, 0.1, 1e-3);
    let mut sim = Simulation::new(s).unwrap();
    let mut last = (0.0, 0.0);
    for &(t, xa, ya) in &averaged {
        sim.advance_to(t);
        let row = sim.sample();
        let (full, avg) = (distance(s, row.x, row.y), distance(s, xa, ya));
        assert!(
            (full - avg).abs() <= relative * avg + absolute,
            "t = {t}: full {full}, averaged {avg}"
        );
        last = (full, avg);
    }
    last
}

#[test]
fn third_order_tracks_its_lie_bracket_system() {
    let s = preset("table1")
        .unwrap()
        .with_assignments(&["sim.t_end=12"])
        .unwrap();
    let (full, avg) = compare_with_averaged(&s, 0.08, 1e-3);
    assert!(full < 2e-3 && avg < 2e-3);
}

#[test]
fn first_order_tracks_gradient_descent_with_bracket_weight_one() {
    let s = preset("table1-first-order").unwrap();
    let (full, avg) = compare_with_averaged(&s, 0.08, 2e-3);
    // Polynomial decay: still more than 0.1 m away after 100 s.
    assert!(full > 0.1 && avg > 0.1);
}

#[test]
fn engine_matches_a_plain_rk4_of_the_papers_equation() {
    let s = preset("table1").unwrap();
    let paper = reference::paper_third_order(&s);
    let mut sim = Simulation::new(&s).unwrap();
    let mut z = Vector2::new(s.robot.x0, s.robot.y0);
    let mut t = 0.0;
    for k in 1..=100 {
        let next = 0.01 * f64::from(k);
        z = rk4_integrate(&paper, t, z, next, s.step()).0;
        t = next;
        sim.advance_to(t);
        let row = sim.sample();
        assert!(
            (row.x - z[0]).abs() < 1e-9 && (row.y - z[1]).abs() < 1e-9,
            "t = {t}: {row:?} vs {z}"
        );
    }
}
