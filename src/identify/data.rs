//! Measured data for identification: a CSV file with a header row (`t`, then per joint q, q̇, q̈
//! and τ by their variable names, `q1`/`qd1`/`qdd1`/`tau1` or `theta2`/`theta2_d`/`theta2_dd`/
//! `tau_theta2`), read with errors that name the row and the column; missing q̇ and q̈ columns
//! estimated from q.
// A reader's error carries its location and the offending text, as the robot files' do.
#![allow(clippy::result_large_err)]

use super::error::{DataError, DataErrorKind};
use crate::model::Robot;

/// The samples, one row per time: t, and per joint q, q̇, q̈, τ.
#[derive(Clone, Debug)]
pub struct Samples {
    pub t: Vec<f64>,
    pub q: Vec<Vec<f64>>,
    pub qd: Vec<Vec<f64>>,
    pub qdd: Vec<Vec<f64>>,
    pub tau: Vec<Vec<f64>>,
    /// How q̇ and q̈ were obtained when the file lacks them (None: read from the file).
    pub estimated: Option<&'static str>,
}

/// How missing rates are estimated.
pub const ESTIMATE: &str = "central differences of q smoothed twice (zero phase) by a centred 5-point moving average; the first and last 10 samples left out";

/// Samples left out at each end when the rates are estimated.
const TRIM: usize = 10;

/// The header names of joint i's columns, [q, q̇, q̈, τ]: the numbered ones (`q1`, `qd1`, `qdd1`,
/// `tau1`) and the joint's variable names (`theta2`, `theta2_d`, `theta2_dd`, `tau_theta2`).
fn column_names(robot: &Robot, i: usize) -> [[String; 2]; 4] {
    let j = robot.free_joints().nth(i).expect("a joint of q");
    let k = i + 1;
    // An unnamed joint's variables are the numbered ones: its torque is `tau{k}` either way.
    let tau = if *j.q.name() == format!("q{k}") {
        format!("tau{k}")
    } else {
        format!("tau_{}", j.q.name())
    };
    [
        [format!("q{k}"), j.q.name().to_string()],
        [format!("qd{k}"), j.qd.name().to_string()],
        [format!("qdd{k}"), j.qdd.name().to_string()],
        [format!("tau{k}"), tau],
    ]
}

/// Reads the CSV text `src` of file `file` for `robot`.
pub fn read_samples(robot: &Robot, src: &str, file: &str) -> Result<Samples, DataError> {
    let at = At { file };
    let mut lines = src
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (header_line, text) = lines
        .next()
        .ok_or_else(|| at.error(None, None, DataErrorKind::Empty))?;
    let header = Header::read(robot, header_line + 1, text, &at)?;
    let rows = header.rows(lines, &at)?;
    let take = |k: usize| -> Vec<Vec<f64>> {
        rows.iter()
            .map(|r| {
                header
                    .cols
                    .iter()
                    .map(|c| c[k].map_or(f64::NAN, |x| r[x]))
                    .collect()
            })
            .collect()
    };
    let mut samples = Samples {
        t: rows.iter().map(|r| r[header.t]).collect(),
        q: take(0),
        qd: take(1),
        qdd: take(2),
        tau: take(3),
        estimated: None,
    };
    let (with_qd, with_qdd) = (header.has(1), header.has(2));
    if !(with_qd && with_qdd) {
        estimate_rates(&mut samples, with_qd, with_qdd, &at)?;
    }
    Ok(samples)
}

/// The file, for errors that say where.
struct At<'a> {
    file: &'a str,
}

impl At<'_> {
    fn error(
        &self,
        row: Option<usize>,
        column: Option<(usize, Option<String>)>,
        kind: DataErrorKind,
    ) -> DataError {
        DataError {
            file: self.file.to_string(),
            row,
            column,
            kind,
        }
    }
}

/// The header row: its number, the column names, the time's column and each joint's columns of
/// q, q̇, q̈ and τ (q and τ always there; q̇ and q̈ for every joint or none).
struct Header<'a> {
    row: usize,
    names: Vec<&'a str>,
    t: usize,
    cols: Vec<[Option<usize>; 4]>,
}

impl<'a> Header<'a> {
    fn read(robot: &Robot, row: usize, text: &'a str, at: &At) -> Result<Header<'a>, DataError> {
        let names: Vec<&str> = text.split(',').map(str::trim).collect();
        for (c, name) in names.iter().enumerate() {
            if names[..c].contains(name) {
                let kind = DataErrorKind::DuplicateColumn(name.to_string());
                return Err(at.error(Some(row), Some((c + 1, None)), kind));
            }
        }
        let find = |want: &str| names.iter().position(|n| *n == want);
        let t = find("t")
            .ok_or_else(|| at.error(Some(row), None, DataErrorKind::NoTime(text.to_string())))?;
        let mut cols: Vec<[Option<usize>; 4]> = Vec::with_capacity(robot.dof());
        for i in 0..robot.dof() {
            let names = column_names(robot, i);
            let c = [0, 1, 2, 3].map(|k| find(&names[k][0]).or_else(|| find(&names[k][1])));
            for k in [0, 3] {
                if c[k].is_none() {
                    let [numbered, named] = &names[k];
                    let kind = DataErrorKind::MissingColumn {
                        numbered: numbered.clone(),
                        named: (numbered != named).then(|| named.clone()),
                        joint: i + 1,
                        what: ["position", "", "", "torque"][k],
                    };
                    return Err(at.error(Some(row), None, kind));
                }
            }
            cols.push(c);
        }
        let header = Header {
            row,
            names,
            t,
            cols,
        };
        for (k, what) in [(1, "qd"), (2, "qdd")] {
            let count = header.cols.iter().filter(|c| c[k].is_some()).count();
            if count != 0 && count != robot.dof() {
                return Err(at.error(Some(row), None, DataErrorKind::SomeRatesOnly(what)));
            }
        }
        Ok(header)
    }

    /// Whether the file has column kind `k` (1: q̇, 2: q̈) for the joints.
    fn has(&self, k: usize) -> bool {
        self.cols.iter().any(|c| c[k].is_some())
    }

    /// The data rows: as many finite numbers as there are columns, the time increasing.
    fn rows<'l>(
        &self,
        lines: impl Iterator<Item = (usize, &'l str)>,
        at: &At,
    ) -> Result<Vec<Vec<f64>>, DataError> {
        let mut rows: Vec<Vec<f64>> = Vec::new();
        for (line_no, line) in lines {
            let row = line_no + 1;
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            if cells.len() != self.names.len() {
                let kind = DataErrorKind::WrongWidth {
                    found: cells.len(),
                    expected: self.names.len(),
                };
                return Err(at.error(Some(row), None, kind));
            }
            let values = cells
                .iter()
                .enumerate()
                .map(|(c, s)| match s.parse::<f64>() {
                    Ok(x) if x.is_finite() => Ok(x),
                    _ => Err(at.error(
                        Some(row),
                        Some((c + 1, Some(self.names[c].to_string()))),
                        DataErrorKind::NotANumber(s.to_string()),
                    )),
                })
                .collect::<Result<Vec<f64>, DataError>>()?;
            if let Some(prev) = rows.last() {
                let t = self.t;
                if values[t] <= prev[t] {
                    let kind = DataErrorKind::TimeNotIncreasing {
                        time: values[t],
                        before: prev[t],
                    };
                    return Err(at.error(Some(row), Some((t + 1, Some("t".into()))), kind));
                }
            }
            rows.push(values);
        }
        if rows.is_empty() {
            return Err(at.error(None, None, DataErrorKind::NoRows(self.row)));
        }
        Ok(rows)
    }
}

/// The rates the file lacks, estimated from q ([`ESTIMATE`]); then the samples within reach
/// of the ends (the smoothing's shrunk windows, the one-sided differences, twice) left out.
fn estimate_rates(
    samples: &mut Samples,
    with_qd: bool,
    with_qdd: bool,
    at: &At,
) -> Result<(), DataError> {
    let m = samples.t.len();
    if m < 2 * TRIM + 2 {
        let kind = DataErrorKind::TooFewToEstimate {
            samples: m,
            needed: 2 * TRIM + 2,
        };
        return Err(at.error(None, None, kind));
    }
    if !with_qd {
        samples.qd = differentiate(&samples.t, &smoothed(&samples.q));
    }
    if !with_qdd {
        samples.qdd = differentiate(&samples.t, &smoothed(&samples.qd));
    }
    samples.estimated = Some(ESTIMATE);
    let keep = TRIM..m - TRIM;
    samples.t = samples.t[keep.clone()].to_vec();
    for v in [
        &mut samples.q,
        &mut samples.qd,
        &mut samples.qdd,
        &mut samples.tau,
    ] {
        *v = v[keep.clone()].to_vec();
    }
    Ok(())
}

/// Each column smoothed by a centred 5-point moving average, twice (a symmetric window: zero
/// phase), the window shrinking symmetrically at the ends.
fn smoothed(x: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let pass = |x: &[Vec<f64>]| -> Vec<Vec<f64>> {
        let m = x.len();
        (0..m)
            .map(|k| {
                // Symmetric about k, so that a sloped signal is not shifted near the ends.
                let half = 2.min(k).min(m - 1 - k);
                let (lo, hi) = (k - half, k + half);
                let w = (hi - lo + 1) as f64;
                (0..x[k].len())
                    .map(|j| (lo..=hi).map(|i| x[i][j]).sum::<f64>() / w)
                    .collect()
            })
            .collect()
    };
    pass(&pass(x))
}

/// dx/dt by central differences (one-sided at the ends), for uneven steps too.
fn differentiate(t: &[f64], x: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let m = t.len();
    (0..m)
        .map(|k| {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(m - 1));
            (0..x[k].len())
                .map(|j| (x[b][j] - x[a][j]) / (t[b] - t[a]))
                .collect()
        })
        .collect()
}
