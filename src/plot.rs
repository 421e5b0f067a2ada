//! Pictures as SVG (`--plot FILE.svg`), drawn with plotters' SVG backend:
//!
//! - `plan_svg`: a kinodynamic plan: the bounds, the obstacles, the planner's tree, the path and
//!   the robot's heading along it, the start and the goal;
//! - `flat_svg`: a flat trajectory: the path and the heading;
//! - `bode_svg`: a force controller's loop L_f(jω): magnitude and phase, the crossover and the
//!   phase margin marked.
//!
//! Each returns the whole document, so that nothing is written when drawing fails.

use crate::force::design::Design;
use crate::mobile::flat::FlatPlan;
use crate::mobile::plan::{Obstacle, Plan};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// Why a picture was not drawn.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The drawing backend failed (its message).
    #[error("cannot draw the picture: {0}")]
    Draw(String),
    /// The loop's frequency response could not be evaluated.
    #[error(transparent)]
    Response(#[from] crate::force::ForceError),
}

fn err(e: impl std::fmt::Display) -> PlotError {
    PlotError::Draw(e.to_string())
}

const PATH: RGBColor = RGBColor(31, 119, 180);
const TREE: RGBColor = RGBColor(190, 190, 190);
const OBSTACLE: RGBColor = RGBColor(120, 120, 120);
const HEADING: RGBColor = RGBColor(214, 39, 40);
const START: RGBColor = RGBColor(44, 160, 44);
const GOAL: RGBColor = RGBColor(255, 127, 14);

type Plane<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A picture of the plane [x0, x1] × [y0, y1] at equal scales on both axes (about 800 pixels on
/// the larger side).
fn plane_size(b: [f64; 4]) -> (u32, u32) {
    let (w, h) = (b[1] - b[0], b[3] - b[2]);
    let scale = 760.0 / w.max(h);
    let px = |v: f64| (v * scale).clamp(200.0, 1200.0) as u32;
    (px(w) + 70, px(h) + 80)
}

/// Arrows of the heading θ at the points (x, y, θ), of length `len`.
fn headings(chart: &mut Plane, points: &[(f64, f64, f64)], len: f64) -> Result<(), PlotError> {
    chart
        .draw_series(points.iter().map(|&(x, y, th)| {
            let (s, c) = th.sin_cos();
            let tip = (x + len * c, y + len * s);
            let w = 0.35 * len;
            Polygon::new(
                vec![tip, (x - w * s, y + w * c), (x + w * s, y - w * c)],
                HEADING.mix(0.85).filled(),
            )
        }))
        .map_err(err)?;
    Ok(())
}

fn plane<'a, 'b>(
    root: &'a DrawingArea<SVGBackend<'b>, plotters::coord::Shift>,
    caption: &str,
    b: [f64; 4],
) -> Result<Plane<'a, 'b>, PlotError> {
    let mut chart = ChartBuilder::on(root)
        .caption(caption, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(b[0]..b[1], b[2]..b[3])
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("x")
        .y_desc("y")
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    Ok(chart)
}

/// The plan: obstacles (grey), the tree (light grey), the path (blue) with heading arrows (red),
/// the start (green) and the goal (orange).
pub fn plan_svg(p: &Plan) -> Result<String, PlotError> {
    let b = p.problem.world.bounds;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, plane_size(b)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let caption = match p.cost {
            Some(c) => format!(
                "{} plan: {} segments, cost J = {c:.3}, {} nodes",
                p.problem.vehicle.name(),
                p.segments.len(),
                p.nodes
            ),
            None => format!(
                "{}: no path found, {} nodes",
                p.problem.vehicle.name(),
                p.nodes
            ),
        };
        let mut chart = plane(&root, &caption, b)?;
        for o in &p.problem.world.obstacles {
            let points: Vec<(f64, f64)> = match o {
                Obstacle::Circle { center, radius } => (0..96)
                    .map(|k| {
                        let a = std::f64::consts::TAU * k as f64 / 96.0;
                        (center[0] + radius * a.cos(), center[1] + radius * a.sin())
                    })
                    .collect(),
                Obstacle::Polygon { points } => points.iter().map(|q| (q[0], q[1])).collect(),
            };
            chart
                .draw_series(std::iter::once(Polygon::new(
                    points,
                    OBSTACLE.mix(0.6).filled(),
                )))
                .map_err(err)?;
        }
        let vehicle = p.problem.vehicle;
        let curve = |e: &crate::mobile::plan::Edge, n: usize| {
            (0..=n)
                .map(|k| {
                    let q = e.at(vehicle, e.duration * k as f64 / n as f64);
                    (q.x, q.y)
                })
                .collect::<Vec<_>>()
        };
        for e in &p.tree {
            chart
                .draw_series(LineSeries::new(curve(e, 12), TREE.stroke_width(1)))
                .map_err(err)?;
        }
        for e in &p.segments {
            chart
                .draw_series(LineSeries::new(curve(e, 40), PATH.stroke_width(3)))
                .map_err(err)?;
        }
        let len = 0.025 * (b[1] - b[0]).max(b[3] - b[2]);
        let arrows: Vec<(f64, f64, f64)> =
            p.samples(4).iter().map(|r| (r[1], r[2], r[3])).collect();
        headings(&mut chart, &arrows, len)?;
        let s = p.problem.start;
        let g = p.problem.goal;
        chart
            .draw_series([
                Circle::new((s[0], s[1]), 6, START.filled()),
                Circle::new((g[0], g[1]), 6, GOAL.filled()),
            ])
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// The flat trajectory: the path (blue) with heading arrows (red), the start and the end.
pub fn flat_svg(p: &FlatPlan) -> Result<String, PlotError> {
    let n = 200;
    let samples: Vec<_> = (0..=n)
        .map(|k| p.sample(p.tf * k as f64 / n as f64))
        .collect();
    let (mut lo, mut hi) = (
        (f64::INFINITY, f64::INFINITY),
        (f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for s in &samples {
        lo = (lo.0.min(s.x), lo.1.min(s.y));
        hi = (hi.0.max(s.x), hi.1.max(s.y));
    }
    let pad = 0.15 * (hi.0 - lo.0).max(hi.1 - lo.1).max(1e-3);
    let b = [lo.0 - pad, hi.0 + pad, lo.1 - pad, hi.1 + pad];
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, plane_size(b)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let caption = format!("{} flat trajectory, t_f = {}", p.model.model, p.tf);
        let mut chart = plane(&root, &caption, b)?;
        chart
            .draw_series(LineSeries::new(
                samples.iter().map(|s| (s.x, s.y)),
                PATH.stroke_width(3),
            ))
            .map_err(err)?;
        let arrows: Vec<_> = samples
            .iter()
            .step_by(10)
            .filter(|s| s.theta.is_finite())
            .map(|s| (s.x, s.y, s.theta))
            .collect();
        headings(&mut chart, &arrows, 0.03 * (b[1] - b[0]).max(b[3] - b[2]))?;
        let (s, e) = (samples[0], samples[n]);
        chart
            .draw_series([
                Circle::new((s.x, s.y), 6, START.filled()),
                Circle::new((e.x, e.y), 6, GOAL.filled()),
            ])
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// The Bode plot of the designed loop over four decades around the crossover: |L_f| in dB
/// above, ∠L_f in degrees below; the crossover ω_c (|L_f| = 0 dB) and the phase margin marked.
pub fn bode_svg(d: &Design) -> Result<String, PlotError> {
    let wc = d.crossover;
    let (lo, hi) = (wc * 1e-2, wc * 1e2);
    let n = 400;
    let mut rows = Vec::with_capacity(n + 1);
    for k in 0..=n {
        let w = lo * (hi / lo).powf(k as f64 / n as f64);
        let (m, ph) = d.designed_loop.frequency_response(w)?;
        rows.push((w, 20.0 * m.log10(), ph.to_degrees()));
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (820, 640)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let scheme = match d.scheme {
            crate::force::design::Scheme::Explicit => "explicit",
            crate::force::design::Scheme::Implicit { .. } => "implicit",
        };
        let root = root
            .titled(
                &format!(
                    "{scheme} force control, bandwidth {} rad/s: crossover {wc:.3} rad/s, phase margin {:.1}°",
                    d.bandwidth, d.phase_margin
                ),
                ("sans-serif", 18),
            )
            .map_err(err)?;
        let (top, bottom) = root.split_vertically(300);
        magnitude_chart(&top, &rows, (lo, hi), wc)?;
        phase_chart(&bottom, &rows, (lo, hi), wc, d.phase_margin)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// Rows (ω, |L| in dB, ∠L in degrees) of a Bode plot.
type BodeRow = (f64, f64, f64);
type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// The range of one column of the rows, holding `extra`, padded by 8 %.
fn bode_range(rows: &[BodeRow], f: fn(&BodeRow) -> f64, extra: f64) -> std::ops::Range<f64> {
    let (a, b) = rows
        .iter()
        .map(f)
        .fold((extra, extra), |(a, b), v| (a.min(v), b.max(v)));
    let pad = 0.08 * (b - a).max(1.0);
    (a - pad)..(b + pad)
}

/// |L_f| in dB over [lo, hi], the 0 dB line and the crossover ω_c.
fn magnitude_chart(
    area: &Area,
    rows: &[BodeRow],
    (lo, hi): (f64, f64),
    wc: f64,
) -> Result<(), PlotError> {
    let mut mag = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(50)
        .build_cartesian_2d((lo..hi).log_scale(), bode_range(rows, |r| r.1, 0.0))
        .map_err(err)?;
    mag.configure_mesh()
        .y_desc("|L_f| (dB)")
        .draw()
        .map_err(err)?;
    mag.draw_series(LineSeries::new(
        rows.iter().map(|r| (r.0, r.1)),
        PATH.stroke_width(2),
    ))
    .map_err(err)?
    .label("|L_f(jω)|");
    mag.draw_series(LineSeries::new([(lo, 0.0), (hi, 0.0)], BLACK.mix(0.5)))
        .map_err(err)?;
    mag.draw_series([Circle::new((wc, 0.0), 5, HEADING.filled())])
        .map_err(err)?;
    mag.draw_series([Text::new(
        format!("ω_c = {wc:.3} rad/s"),
        (wc * 1.15, 0.0),
        ("sans-serif", 14),
    )])
    .map_err(err)?;
    Ok(())
}

/// ∠L_f in degrees over [lo, hi], the −180° line and the phase margin at the crossover ω_c.
fn phase_chart(
    area: &Area,
    rows: &[BodeRow],
    (lo, hi): (f64, f64),
    wc: f64,
    margin: f64,
) -> Result<(), PlotError> {
    let mut phase = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(50)
        .build_cartesian_2d((lo..hi).log_scale(), bode_range(rows, |r| r.2, -180.0))
        .map_err(err)?;
    phase
        .configure_mesh()
        .x_desc("ω (rad/s)")
        .y_desc("∠L_f (deg)")
        .draw()
        .map_err(err)?;
    phase
        .draw_series(LineSeries::new(
            rows.iter().map(|r| (r.0, r.2)),
            PATH.stroke_width(2),
        ))
        .map_err(err)?;
    phase
        .draw_series(LineSeries::new(
            [(lo, -180.0), (hi, -180.0)],
            BLACK.mix(0.5),
        ))
        .map_err(err)?;
    let at = margin - 180.0;
    phase
        .draw_series(LineSeries::new(
            [(wc, -180.0), (wc, at)],
            HEADING.stroke_width(3),
        ))
        .map_err(err)?;
    phase
        .draw_series([Text::new(
            format!("phase margin {margin:.1}°"),
            (wc * 1.15, 0.5 * (at - 180.0)),
            ("sans-serif", 14),
        )])
        .map_err(err)?;
    Ok(())
}
