//! Printing a kinodynamic plan (`denavit mobile plan`): text, and JSON with DESIGN.md's keys
//! (`found`, `cost`, `segments` with `a`, `b`, `duration`, `samples` rows [t, x, y, θ, v, φ or
//! ω], `iterations`) and the problem it answers.

use crate::mobile::plan::{Plan, Vehicle};
use serde_json::json;
use std::fmt::Write;

/// Rows [t, x, y, θ, v, input] per segment in `samples`.
pub const SAMPLES_PER_SEGMENT: usize = 20;

/// −0 printed as 0.
fn clean(x: f64) -> f64 {
    x + 0.0
}

fn model_line(p: &Plan) -> String {
    let pr = &p.problem;
    let vehicle = match pr.vehicle {
        Vehicle::Bicycle { l } => format!("bicycle (l = {l})"),
        Vehicle::Unicycle => "unicycle".into(),
    };
    let input = pr.vehicle.input();
    format!(
        "kinodynamic RRT* for the {vehicle}, seed {}: {} iterations, {} nodes, {} edges steered\n\
         limits: v_min = {} < |v| <= v_max = {}, |{input}| <= {}; bounds x in [{}, {}], y in [{}, {}], {} obstacles\n\
         edge cost J = integral of (1 + r_{input} {input}^2 + r_a a^2) dt, r_{input} = {}, r_a = {}; each edge's duration minimises it\n",
        pr.seed,
        p.iterations,
        p.nodes,
        p.steered,
        pr.limits.v_min,
        pr.limits.v_max,
        pr.limits.turn_max,
        pr.world.bounds[0],
        pr.world.bounds[1],
        pr.world.bounds[2],
        pr.world.bounds[3],
        pr.world.obstacles.len(),
        pr.weights.r_turn,
        pr.weights.r_a,
    )
}

pub fn plan_text(p: &Plan) -> String {
    let mut out = model_line(p);
    let Some(cost) = p.cost else {
        let _ = writeln!(
            out,
            "no path found in {} iterations (try more --iterations or another --seed)",
            p.iterations
        );
        return out;
    };
    let _ = writeln!(
        out,
        "found: {} segments, duration {:.6}, cost J = {:.6}",
        p.segments.len(),
        p.duration(),
        cost
    );
    let _ = writeln!(
        out,
        "segment  duration     cost         from (x, y, theta, v) -> to"
    );
    for (k, e) in p.segments.iter().enumerate() {
        let s = |s: &[f64; 4]| format!("({:.4}, {:.4}, {:.4}, {:.4})", s[0], s[1], s[2], s[3]);
        let _ = writeln!(
            out,
            "{:>7}  {:<11.6}  {:<11.6}  {} -> {}",
            k + 1,
            e.duration,
            e.cost,
            s(&e.from),
            s(&e.to)
        );
    }
    out
}

pub fn plan_json(p: &Plan) -> String {
    let pr = &p.problem;
    let segments: Vec<_> = p
        .segments
        .iter()
        .map(|e| {
            json!({
                "a": e.a.map(clean),
                "b": e.b.map(clean),
                "duration": e.duration,
                "cost": e.cost,
                "from": e.from.map(clean),
                "to": e.to.map(clean),
            })
        })
        .collect();
    let samples: Vec<Vec<f64>> = p
        .samples(SAMPLES_PER_SEGMENT)
        .iter()
        .map(|r| r.iter().map(|v| clean(*v)).collect())
        .collect();
    let v = json!({
        "model": pr.vehicle.name(),
        "found": p.found,
        "cost": p.cost,
        "duration": if p.found { Some(p.duration()) } else { None },
        "segments": segments,
        "samples_columns": ["t", "x", "y", "theta", "v", pr.vehicle.input()],
        "samples": samples,
        "iterations": p.iterations,
        "nodes": p.nodes,
        "seed": pr.seed,
        "bounds": pr.world.bounds,
        "limits": {
            "v_max": pr.limits.v_max,
            "v_min": pr.limits.v_min,
            format!("{}_max", pr.vehicle.input()): pr.limits.turn_max,
        },
        "cost_weights": {
            format!("r_{}", pr.vehicle.input()): pr.weights.r_turn,
            "r_a": pr.weights.r_a,
        },
    });
    format!("{}\n", serde_json::to_string_pretty(&v).unwrap_or_default())
}
