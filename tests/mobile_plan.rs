//! The seed's Exercise 4.2 through the library and the program: kinodynamic RRT* around a circle
//! and a wall, checked independently of the planner's own proofs (dense samples against the
//! obstacles and the limits, the bicycle integrated from the recovered inputs), determinism,
//! the errors, the generated plan, and the pictures.

mod support;

use denavit::mobile::plan::file::{load_obstacles, ObstacleFile};
use denavit::mobile::plan::{plan, End, Obstacle, Plan, PlanError, Problem, Vehicle};
use support::{denavit, json, root};

#[allow(dead_code, clippy::all)]
mod generated {
    include!("generated/bicycle_plan.rs");
}

/// `denavit mobile plan --start START --goal GOAL --obstacles FILE` and more arguments.
fn plan_cli(start: &str, goal: &str, file: &str, more: &[&str]) -> (bool, String, String) {
    let mut args = vec![
        "mobile",
        "plan",
        "--start",
        start,
        "--goal",
        goal,
        "--obstacles",
        file,
    ];
    args.extend_from_slice(more);
    denavit(&args)
}

const WALL: &str = "examples/mobile/circle_and_wall.toml";

const START: [f64; 4] = [0.0, 0.0, 0.0, 1.0];
const GOAL: [f64; 4] = [10.0, 0.0, 0.0, 1.0];

fn problem(vehicle: Vehicle, file: &str, iterations: usize, seed: u64) -> Problem {
    let f = load_obstacles(&root().join(file), vehicle.name()).unwrap();
    Problem::new(vehicle, START, GOAL, f, iterations, seed)
}

fn circle_and_wall(iterations: usize) -> Plan {
    let p = problem(
        Vehicle::Bicycle { l: 1.0 },
        "examples/mobile/circle_and_wall.toml",
        iterations,
        1,
    );
    plan(&p).unwrap()
}

/// Every point of every edge, densely: inside the bounds, outside the obstacles, within the
/// limits (checked by sampling, independently of the Bernstein proofs).
fn assert_edges_valid(p: &Plan, edges: &[denavit::mobile::plan::Edge]) {
    let pr = &p.problem;
    let b = pr.world.bounds;
    for (k, e) in edges.iter().enumerate() {
        for i in 0..=400 {
            let t = e.duration * i as f64 / 400.0;
            let q = e.at(pr.vehicle, t);
            assert!(
                q.x > b[0] && q.x < b[1] && q.y > b[2] && q.y < b[3],
                "edge {k} leaves the bounds at t = {t}: {q:?}"
            );
            for o in &pr.world.obstacles {
                assert!(!o.contains(q.x, q.y), "edge {k} enters {o:?} at t = {t}");
            }
            assert!(q.v > 0.0, "edge {k} stops or reverses at t = {t}: {q:?}");
            assert!(
                q.v.abs() <= pr.limits.v_max * (1.0 + 1e-9),
                "edge {k}: {q:?}"
            );
            assert!(
                q.turn.abs() <= pr.limits.turn_max * (1.0 + 1e-9),
                "edge {k}: {q:?}"
            );
        }
    }
}

#[test]
fn a_plan_around_a_circle_and_a_wall() {
    let p = circle_and_wall(3000);
    assert!(p.found, "no path in 3000 iterations");
    assert_eq!(p.problem.world.obstacles.len(), 2);
    assert_edges_valid(&p, &p.segments);
    // The path's ends are the start and the goal, and the segments join exactly.
    let rows = p.samples(50);
    let (first, last) = (rows[0], rows[rows.len() - 1]);
    for (got, want) in first[1..5]
        .iter()
        .zip(&START)
        .chain(last[1..5].iter().zip(&GOAL))
    {
        assert!((got - want).abs() <= 1e-9, "{got} vs {want}");
    }
    for w in p.segments.windows(2) {
        assert_eq!(w[0].to, w[1].from);
    }
    // The cost is the sum of the edges' J, each at least its duration.
    let total: f64 = p.segments.iter().map(|e| e.cost).sum();
    assert!((total - p.cost.unwrap()).abs() <= 1e-9 * total);
    assert!(p.segments.iter().all(|e| e.cost >= e.duration));
    // The wall is in the way of y = 0: the path goes over it (the gap is above).
    let highest = rows.iter().map(|r| r[2]).fold(f64::NEG_INFINITY, f64::max);
    assert!(highest > 1.2, "{highest}");
}

#[test]
fn every_tree_edge_is_feasible_and_collision_free() {
    let p = circle_and_wall(1500);
    assert!(p.tree.len() > 30, "{} edges", p.tree.len());
    assert_edges_valid(&p, &p.tree);
}

/// RK4 on ẋ = v cos θ, ẏ = v sin θ, θ̇ = v tan φ / ℓ from the start with the plan's (v, φ),
/// segment by segment (φ jumps where two segments meet).
#[test]
fn the_bicycle_driven_by_the_recovered_inputs_reaches_the_goal() {
    let p = circle_and_wall(3000);
    let (vehicle, l) = (p.problem.vehicle, 1.0);
    let mut s = [START[0], START[1], START[2]];
    for e in &p.segments {
        let f = |s: [f64; 3], t: f64| {
            let q = e.at(vehicle, t);
            [q.v * s[2].cos(), q.v * s[2].sin(), q.v * q.turn.tan() / l]
        };
        let n = 4000;
        let h = e.duration / n as f64;
        let add =
            |s: [f64; 3], d: [f64; 3], c: f64| [s[0] + c * d[0], s[1] + c * d[1], s[2] + c * d[2]];
        for k in 0..n {
            let t = k as f64 * h;
            let k1 = f(s, t);
            let k2 = f(add(s, k1, h / 2.0), t + h / 2.0);
            let k3 = f(add(s, k2, h / 2.0), t + h / 2.0);
            let k4 = f(add(s, k3, h), t + h);
            for i in 0..3 {
                s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
    }
    for (got, want) in s.iter().zip(&GOAL) {
        assert!((got - want).abs() < 1e-9, "{s:?} vs {GOAL:?}");
    }
}

#[test]
fn the_unicycle_plans_with_its_turning_rate() {
    let f = ObstacleFile {
        obstacles: vec![Obstacle::Circle {
            center: [5.0, 0.0],
            radius: 1.5,
        }],
        turn_max: Some(1.0),
        v_max: Some(2.0),
        ..ObstacleFile::default()
    };
    let pr = Problem::new(Vehicle::Unicycle, START, GOAL, f, 2000, 3);
    let p = plan(&pr).unwrap();
    assert!(p.found);
    assert_edges_valid(&p, &p.segments);
}

#[test]
fn the_library_tells_the_errors_apart_by_kind() {
    let bike = Vehicle::Bicycle { l: 1.0 };
    let mut p = problem(bike, WALL, 100, 1);
    p.goal = [3.0, 0.5, 0.0, 1.0];
    assert!(matches!(
        plan(&p),
        Err(PlanError::InObstacle {
            end: End::Goal,
            obstacle: 1,
            ..
        })
    ));
    p.goal = GOAL;
    p.start[3] = 0.0;
    assert_eq!(plan(&p).unwrap_err(), PlanError::Stop { end: End::Start });
    p.start[3] = 1.0;
    p.limits.turn_max = 2.0;
    assert!(matches!(plan(&p), Err(PlanError::BadValue { value, .. }) if value == 2.0));
}

#[test]
fn the_same_seed_gives_the_same_plan_byte_for_byte() {
    let args = |seed: &str| {
        vec![
            "mobile",
            "plan",
            "--start",
            "0,0,0,1",
            "--goal",
            "10,0,0,1",
            "--obstacles",
            WALL,
            "--iterations",
            "3000",
            "--seed",
            seed,
            "--format",
            "json",
        ]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>()
    };
    let run = |seed: &str| {
        let a = args(seed);
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        let (ok, out, err) = denavit(&a);
        assert!(ok, "{err}");
        out
    };
    let (one, two, other) = (run("4"), run("4"), run("5"));
    assert_eq!(one, two);
    assert_ne!(one, other);
    // The JSON keys of DESIGN.md.
    let v: serde_json::Value = serde_json::from_str(&one).unwrap();
    assert_eq!(v["found"], true);
    assert_eq!(v["iterations"], 3000);
    let segments = v["segments"].as_array().unwrap();
    assert!(!segments.is_empty());
    for s in segments {
        assert_eq!(s["a"].as_array().unwrap().len(), 4);
        assert_eq!(s["b"].as_array().unwrap().len(), 4);
        assert!(s["duration"].as_f64().unwrap() > 0.0);
    }
    let samples = v["samples"].as_array().unwrap();
    assert!(samples.iter().all(|r| r.as_array().unwrap().len() == 6));
    let last = samples.last().unwrap();
    let total: f64 = segments
        .iter()
        .map(|s| s["duration"].as_f64().unwrap())
        .sum();
    assert!((last[0].as_f64().unwrap() - total).abs() < 1e-9);
    assert!((last[1].as_f64().unwrap() - 10.0).abs() < 1e-9);
    let cost: f64 = segments.iter().map(|s| s["cost"].as_f64().unwrap()).sum();
    assert!((v["cost"].as_f64().unwrap() - cost).abs() < 1e-9 * cost);
}

#[test]
fn impossible_problems_are_clear_errors_and_no_path_is_reported() {
    let bad = |start: &str, goal: &str, needle: &str| {
        let (ok, out, err) = plan_cli(start, goal, WALL, &[]);
        assert!(!ok && out.is_empty(), "{out}");
        assert!(err.contains(needle), "{err}");
    };
    bad(
        "0,0,0,1",
        "3,0.5,0,1",
        "the goal (3, 0.5, 0, 1) is inside obstacle 1",
    );
    bad(
        "-5,0,0,1",
        "10,0,0,1",
        "the start (-5, 0, 0, 1) is outside the bounds",
    );
    bad("0,0,0,1", "10,0,0,-1", "opposite signs");
    bad("0,0,0,0", "10,0,0,1", "the start's speed is 0");
    bad("0,0,0,5", "10,0,0,1", "outside the limits");
    // A wall across the whole workspace: the plan is not found, and says so.
    let dir = std::env::temp_dir().join(format!("denavit-plan-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("blocked.toml");
    std::fs::write(
        &f,
        "bounds = [-1, 11, -3, 3]\n[[obstacle]]\npoints = [[5, -4], [5.5, -4], [5.5, 4], [5, 4]]\n",
    )
    .unwrap();
    let out = dir.join("plan.rs");
    let blocked = f.to_str().unwrap();
    let emit = ["--iterations", "300", "--emit-rust", out.to_str().unwrap()];
    let (ok, text, err) = plan_cli("0,0,0,1", "10,0,0,1", blocked, &emit);
    assert!(ok, "{err}");
    assert!(text.contains("no path found in 300 iterations"), "{text}");
    assert!(err.contains("no path found") && !out.exists(), "{err}");
    let v = json(&[
        "mobile",
        "plan",
        "--start",
        "0,0,0,1",
        "--goal",
        "10,0,0,1",
        "--obstacles",
        f.to_str().unwrap(),
        "--iterations",
        "300",
    ]);
    assert_eq!(
        (v["found"].as_bool(), v["cost"].is_null()),
        (Some(false), true)
    );
    assert_eq!(v["segments"], serde_json::json!([]));
    // A file error names the place.
    std::fs::write(&f, "[[obstacle]]\ncenter = [1, 2]\nradius = 0\n").unwrap();
    let (ok, _, err) = plan_cli("0,0,0,1", "10,0,0,1", blocked, &[]);
    assert!(
        !ok && err.contains("blocked.toml:3:10: `obstacle[1].radius`"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_generated_plan_is_up_to_date_and_samples_as_the_library() {
    let p = circle_and_wall(5000);
    let source = denavit::mobile::plan::code::plan_source(&p).unwrap();
    let path = root().join("tests/generated/bicycle_plan.rs");
    let old = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        old == source,
        "tests/generated/bicycle_plan.rs is out of date: run `cargo run -- mobile plan --start 0,0,0,1 --goal 10,0,0,1 --obstacles examples/mobile/circle_and_wall.toml --emit-rust tests/generated/bicycle_plan.rs`"
    );
    let g = generated::BicyclePlan;
    assert!((g.duration() - p.duration()).abs() < 1e-12);
    for k in 0..=500 {
        let t = p.duration() * k as f64 / 500.0;
        let want = p.sample(t).unwrap();
        let got = g.sample(t);
        let want = [want.x, want.y, want.theta, want.v, want.turn];
        for i in 0..5 {
            assert!(
                (got[i] - want[i]).abs() < 1e-12,
                "t = {t}, {i}: {got:?} vs {want:?}"
            );
        }
    }
}

fn svg_elements(path: &std::path::Path) -> std::collections::BTreeMap<String, usize> {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("the SVG parses as XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let mut count = std::collections::BTreeMap::new();
    for n in doc.descendants().filter(|n| n.is_element()) {
        *count.entry(n.tag_name().name().to_string()).or_insert(0) += 1;
    }
    let texts: String = doc
        .descendants()
        .filter(|n| n.is_text())
        .filter_map(|n| n.text())
        .collect();
    count.insert(format!("text:{texts}"), 1);
    count
}

fn caption(count: &std::collections::BTreeMap<String, usize>) -> &str {
    count
        .keys()
        .find_map(|k| k.strip_prefix("text:"))
        .unwrap_or("")
}

#[test]
fn the_pictures_parse_and_hold_what_they_show() {
    let dir = std::env::temp_dir().join(format!("denavit-plots-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let plan_svg = dir.join("plan.svg");
    let (ok, out, err) = plan_cli(
        "0,0,0,1",
        "10,0,0,1",
        WALL,
        &["--plot", plan_svg.to_str().unwrap()],
    );
    assert!(ok, "{err}");
    let nodes: usize = out
        .split(" nodes")
        .next()
        .and_then(|s| s.rsplit(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap();
    let c = svg_elements(&plan_svg);
    // One polyline per tree edge (nodes − 1) and per path segment; the two obstacles and the
    // heading arrows are polygons; the start and the goal are circles.
    assert!(c["polyline"] >= nodes - 1 + 2, "{c:?}");
    assert!(c["polygon"] > 2 + 10, "{c:?}");
    assert_eq!(c["circle"], 2, "{c:?}");
    assert!(caption(&c).contains("bicycle plan:"), "{c:?}");
    let flat_svg = dir.join("flat.svg");
    let (ok, _, err) = denavit(&[
        "mobile",
        "flat",
        "--qi",
        "0,0,0,1",
        "--qf",
        "4,3,pi/2,1",
        "--tf",
        "5",
        "--plot",
        flat_svg.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let c = svg_elements(&flat_svg);
    assert!(
        c["polyline"] >= 1 && c["polygon"] >= 10 && c["circle"] == 2,
        "{c:?}"
    );
    assert!(caption(&c).contains("bicycle flat trajectory"), "{c:?}");
    let bode_svg = dir.join("bode.svg");
    let (ok, _, err) = denavit(&[
        "force",
        "design",
        "--implicit",
        "--bandwidth",
        "30",
        "--plot",
        bode_svg.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let c = svg_elements(&bode_svg);
    let text = caption(&c);
    // The crossover (30.15 rad/s) and the phase margin (84.3°) are marked and written.
    assert!(text.contains("ω_c = 30.148 rad/s"), "{text}");
    assert!(text.contains("phase margin 84.3°"), "{text}");
    assert!(c["polyline"] >= 5 && c["circle"] == 1, "{c:?}");
    std::fs::remove_dir_all(&dir).ok();
}
