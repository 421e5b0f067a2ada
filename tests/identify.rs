//! `denavit identify` on synthetic measurements of the Puma 560 (tests/data/identification/, from
//! the Robotics Toolbox: see REFDATA.md): exact data give the file's base parameters, noisy data
//! estimates within their standard deviations that predict another trajectory's torques, rates
//! estimated from q (the located errors for bad files: `identify_errors.rs`).

#![allow(clippy::needless_range_loop)]

mod support;

use denavit::dynamics::base::{LinearModel, Parameterisation};
use denavit::dynamics::Options;
use denavit::identify::data::read_samples;
use denavit::identify::stacked_regressor;
use serde_json::Value;
use support::{denavit, example, numbers, root};

const DATA: &str = "tests/data/identification";

fn identify(extra: &[&str]) -> Value {
    let mut args = vec!["identify", "examples/puma560.toml"];
    args.extend(extra);
    let (ok, out, err) = denavit(&args);
    assert!(ok, "{err}");
    serde_json::from_str(&out).expect("one JSON object")
}

#[test]
fn exact_data_give_the_files_base_parameters() {
    let got = identify(&[&format!("{DATA}/puma560_excitation_clean.csv")]);
    let (pi, file) = (numbers(&got["Pi"]), numbers(&got["Pi_file"]));
    assert_eq!(pi.len(), 36, "the Puma 560's 36 base parameters");
    let e = support::rel_err(&pi, &file, 1.0);
    assert!(e < 1e-9, "Pi against the file's: {e:e}");
    assert!(numbers(&got["residual_rms"]).iter().all(|r| *r < 1e-9));
    assert!(got["condition_number"].as_f64().unwrap() > 1.0);
    assert_eq!(got["rates"], "read from the file");
}

/// From noisy torques (σ_j 1 % of each joint's range), ordinary and weighted: every estimate
/// within 4 of its standard deviations of the true value, and the validation trajectory's
/// torques predicted within 3 % (relative to their root mean square).
#[test]
fn noisy_data_predict_another_trajectory() {
    let (_, robot) = example("puma560");
    let linear = LinearModel::derive(&robot, Options::default(), Parameterisation::File).unwrap();
    let path = root().join(DATA).join("puma560_validation.csv");
    let src = std::fs::read_to_string(&path).unwrap();
    let validation = read_samples(&robot, &src, "validation").unwrap();
    let y = stacked_regressor(&robot, &linear, &[], Options::default(), &validation).unwrap();
    let tau: Vec<f64> = validation.tau.iter().flatten().copied().collect();
    for weighted in [false, true] {
        let mut args = vec![format!("{DATA}/puma560_excitation_noisy.csv")];
        if weighted {
            args.push("--weighted".into());
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let got = identify(&args);
        let (pi, std, file) = (
            numbers(&got["Pi"]),
            numbers(&got["Pi_std"]),
            numbers(&got["Pi_file"]),
        );
        for k in 0..pi.len() {
            let z = (pi[k] - file[k]) / std[k];
            assert!(
                z.abs() < 4.0,
                "weighted {weighted}: Pi[{k}] is {z:.1} standard deviations off"
            );
        }
        let predicted = &y * nalgebra::DVector::from_column_slice(&pi);
        let err: f64 = tau
            .iter()
            .zip(predicted.iter())
            .map(|(a, b)| (a - b).powi(2))
            .sum();
        let scale: f64 = tau.iter().map(|a| a * a).sum();
        let rel = (err / scale).sqrt();
        assert!(
            rel < 0.03,
            "weighted {weighted}: validation torques off by {:.2} %",
            100.0 * rel
        );
        assert_eq!(got["weights"].is_array(), weighted);
    }
}

/// Without qd and qdd columns the rates come from q (and the output says how): the torques are
/// still fitted to a percent of the largest joint torque.
#[test]
fn rates_estimated_from_q() {
    let src =
        std::fs::read_to_string(root().join(DATA).join("puma560_excitation_clean.csv")).unwrap();
    let rows: Vec<Vec<&str>> = src.lines().map(|l| l.split(',').collect()).collect();
    let keep: Vec<usize> = (0..rows[0].len())
        .filter(|&i| !rows[0][i].starts_with("qd"))
        .collect();
    let text: String = rows
        .iter()
        .map(|r| keep.iter().map(|&i| r[i]).collect::<Vec<_>>().join(",") + "\n")
        .collect();
    let path = std::env::temp_dir().join(format!("denavit-noqd-{}.csv", std::process::id()));
    std::fs::write(&path, text).unwrap();
    let got = identify(&[path.to_str().unwrap()]);
    std::fs::remove_file(&path).ok();
    assert!(
        got["rates"]
            .as_str()
            .unwrap()
            .contains("central differences"),
        "{}",
        got["rates"]
    );
    let rms = numbers(&got["residual_rms"]);
    let tau_rms: Vec<f64> = (0..6)
        .map(|j| {
            let col = rows[0]
                .iter()
                .position(|n| *n == format!("tau{}", j + 1))
                .unwrap();
            let v: Vec<f64> = rows[1..]
                .iter()
                .map(|r| r[col].parse::<f64>().unwrap())
                .collect();
            (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
        })
        .collect();
    // The wrist's torques are a thousandth of the shoulder's: the differentiation error is
    // measured against the largest joint torque.
    let top = tau_rms.iter().cloned().fold(0.0, f64::max);
    for j in 0..6 {
        assert!(
            rms[j] < 0.01 * top,
            "joint {}: residual {} of {top}",
            j + 1,
            rms[j]
        );
    }
}

#[test]
fn consistent_parameters_are_physical_and_written_back() {
    let out = std::env::temp_dir().join(format!("denavit-identified-{}.toml", std::process::id()));
    let _ = std::fs::remove_file(&out);
    let got = identify(&[
        &format!("{DATA}/puma560_excitation_noisy.csv"),
        "--consistent",
        "-o",
        out.to_str().unwrap(),
    ]);
    let bodies = got["standard"].as_array().expect("one body per joint");
    assert_eq!(bodies.len(), 6);
    for (k, b) in bodies.iter().enumerate() {
        assert!(b["mass"].as_f64().unwrap() > 0.0, "body {k}: mass");
        let i = numbers(&b["inertia"]);
        let m = nalgebra::Matrix3::from_row_slice(&i);
        assert!((m - m.transpose()).amax() < 1e-12 * m.amax());
        let mut ev: Vec<f64> = m.symmetric_eigenvalues().iter().copied().collect();
        ev.sort_by(f64::total_cmp);
        assert!(
            ev[0] > 0.0,
            "body {k}: inertia not positive definite: {ev:?}"
        );
        assert!(
            ev[0] + ev[1] >= ev[2],
            "body {k}: triangle inequality: {ev:?}"
        );
    }
    let (ols, fit) = (
        numbers(&got["residual_rms"]),
        numbers(&got["consistent_residual_rms"]),
    );
    for j in 0..6 {
        assert!(
            fit[j] <= 1.01 * ols[j] + 1e-4,
            "joint {}: {} against {}",
            j + 1,
            fit[j],
            ols[j]
        );
    }
    // The written robot, by the engine's Newton–Euler on the validation trajectory.
    let src = std::fs::read_to_string(&out).expect("written");
    let robot = denavit::model::parse_robot(&src, "identified").expect("the written robot reads");
    let chain = robot.instance_f64(&[]).expect("numeric");
    let validation =
        std::fs::read_to_string(root().join(DATA).join("puma560_validation.csv")).unwrap();
    let samples = read_samples(&robot, &validation, "validation").unwrap();
    let (mut err, mut scale) = (0.0, 0.0);
    for s in 0..samples.t.len() {
        let tau = denavit::dynamics::inverse_dynamics(
            &chain,
            &samples.q[s],
            &samples.qd[s],
            &samples.qdd[s],
            denavit::dynamics::Terms::ALL,
        );
        for j in 0..6 {
            err += (tau[j] - samples.tau[s][j]).powi(2);
            scale += samples.tau[s][j].powi(2);
        }
    }
    let rel = (err / scale).sqrt();
    assert!(
        rel < 0.03,
        "the written robot's validation torques are off by {:.2} %",
        100.0 * rel
    );
    let _ = std::fs::remove_file(&out);
    // A URDF is not written back, and a failed run writes nothing.
    let urdf_out = std::env::temp_dir().join(format!(
        "denavit-identified-{}.urdf.toml",
        std::process::id()
    ));
    let (ok, _, err) = denavit(&[
        "identify",
        "examples/urdf/ur5.urdf",
        &format!("{DATA}/puma560_excitation_clean.csv"),
        "-o",
        urdf_out.to_str().unwrap(),
    ]);
    assert!(!ok && !urdf_out.exists(), "{err}");
    assert!(err.contains("-o writes TOML robot files"), "{err}");
}

/// The consistent set of noise-free data reproduces the base parameters: its torques agree to
/// 10⁻⁷ N m and its Π with the file's to 10⁻⁵ of the largest (the wrist's base parameters are
/// weakly excited: the condition number is about 460).
#[test]
fn consistent_set_of_exact_data_reproduces_pi() {
    let got = identify(&[
        &format!("{DATA}/puma560_excitation_clean.csv"),
        "--consistent",
    ]);
    let (pi, file) = (numbers(&got["Pi_consistent"]), numbers(&got["Pi_file"]));
    let top = file.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = pi
        .iter()
        .zip(&file)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(
        worst < 1e-5 * top,
        "Pi of the consistent set off by {worst:e} of {top}"
    );
    let rms = numbers(&got["consistent_residual_rms"]);
    assert!(rms.iter().all(|r| *r < 1e-7), "{rms:?}");
}

/// `denavit excite`: a better condition number than the random start's, every sample of the CSV
/// within the limits file's bounds, the same bytes for the same seed, torques that identify gives
/// back the file's Π from; a bad limits file is an error naming the key.
#[test]
fn excite_improves_the_condition_number_within_the_limits() {
    let dir = std::env::temp_dir();
    let pid = std::process::id();
    let limits = dir.join(format!("denavit-limits-{pid}.toml"));
    std::fs::write(
        &limits,
        "q_min = [-1.0, -0.5, -1.2, -2.0, -1.0, -2.0]\nq_max = [1.0, 1.5, 0.8, 2.0, 1.0, 2.0]\nqd_max = [1.0, 1.0, 1.0, 2.0, 2.0, 2.0]\nqdd_max = [2.0, 2.0, 2.0, 4.0, 4.0, 4.0]\n",
    )
    .unwrap();
    let run = |out: &std::path::Path| -> Value {
        let (ok, stdout, err) = denavit(&[
            "excite",
            "examples/puma560.toml",
            "--period",
            "5",
            "--harmonics",
            "3",
            "--budget",
            "150",
            "--seed",
            "3",
            "--limits",
            limits.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(ok, "{err}");
        serde_json::from_str(&stdout).unwrap()
    };
    let (a, b) = (
        dir.join(format!("denavit-excite-{pid}-a.csv")),
        dir.join(format!("denavit-excite-{pid}-b.csv")),
    );
    let got = run(&a);
    let (c, random) = (
        got["condition_number"].as_f64().unwrap(),
        got["random_condition_number"].as_f64().unwrap(),
    );
    assert!(
        c < random,
        "excite: {c} against the random start's {random}"
    );
    run(&b);
    let text = std::fs::read_to_string(&a).unwrap();
    assert_eq!(
        text,
        std::fs::read_to_string(&b).unwrap(),
        "the same seed, the same trajectory"
    );
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 1000, "5 s at 200 samples per second");
    let (q_min, q_max) = (
        [-1.0, -0.5, -1.2, -2.0, -1.0, -2.0],
        [1.0, 1.5, 0.8, 2.0, 1.0, 2.0],
    );
    let (qd_max, qdd_max) = (
        [1.0, 1.0, 1.0, 2.0, 2.0, 2.0],
        [2.0, 2.0, 2.0, 4.0, 4.0, 4.0],
    );
    for r in &rows {
        for j in 0..6 {
            assert!(
                r[1 + j] >= q_min[j] && r[1 + j] <= q_max[j],
                "q{} = {}",
                j + 1,
                r[1 + j]
            );
            assert!(r[7 + j].abs() <= qd_max[j], "qd{} = {}", j + 1, r[7 + j]);
            assert!(
                r[13 + j].abs() <= qdd_max[j],
                "qdd{} = {}",
                j + 1,
                r[13 + j]
            );
        }
    }
    let id = identify(&[a.to_str().unwrap()]);
    let e = support::rel_err(&numbers(&id["Pi"]), &numbers(&id["Pi_file"]), 1.0);
    assert!(e < 1e-9, "identified from the excitation's torques: {e:e}");
    std::fs::write(&limits, "q_min = [-1.0, 1.0]\n").unwrap();
    let (ok, _, err) = denavit(&[
        "excite",
        "examples/puma560.toml",
        "--period",
        "5",
        "--harmonics",
        "3",
        "--limits",
        limits.to_str().unwrap(),
        "-o",
        a.to_str().unwrap(),
    ]);
    assert!(
        !ok && err.contains("`q_min`: expected an array of 6 numbers"),
        "{err}"
    );
    for p in [&limits, &a, &b] {
        let _ = std::fs::remove_file(p);
    }
}

/// The Puma 560 with its drives (rotor inertias, gears, viscous and asymmetric Coulomb friction)
/// simulated by the Robotics Toolbox (`tests/data/identification/rtb_drives.py`), 1 % torque
/// noise: weighted least squares predicts another trajectory's torques within 3 %, every
/// estimate within 4 standard deviations, and the consistent set has friction ≥ 0 and rotors.
#[test]
fn drives_identified_from_the_robotics_toolbox() {
    let robot = support::data_robot("puma560_drives");
    let got = {
        let (ok, out, err) = denavit(&[
            "identify",
            "tests/data/puma560_drives.toml",
            &format!("{DATA}/puma560_drives_excitation_noisy.csv"),
            "--weighted",
            "--consistent",
        ]);
        assert!(ok, "{err}");
        serde_json::from_str::<Value>(&out).unwrap()
    };
    let (pi, std, file) = (
        numbers(&got["Pi"]),
        numbers(&got["Pi_std"]),
        numbers(&got["Pi_file"]),
    );
    assert!(
        pi.len() > 36,
        "friction and rotor columns: {} base parameters",
        pi.len()
    );
    for k in 0..pi.len() {
        let z = (pi[k] - file[k]) / std[k];
        assert!(
            z.abs() < 4.0,
            "Pi[{k}] ({}) is {z:.1} standard deviations off",
            got["Pi_names"][k]
        );
    }
    let linear = LinearModel::derive(&robot, Options::default(), Parameterisation::File).unwrap();
    let src =
        std::fs::read_to_string(root().join(DATA).join("puma560_drives_validation.csv")).unwrap();
    let validation = read_samples(&robot, &src, "validation").unwrap();
    let y = stacked_regressor(&robot, &linear, &[], Options::default(), &validation).unwrap();
    let predicted = &y * nalgebra::DVector::from_column_slice(&pi);
    let tau: Vec<f64> = validation.tau.iter().flatten().copied().collect();
    let err: f64 = tau
        .iter()
        .zip(predicted.iter())
        .map(|(a, b)| (a - b).powi(2))
        .sum();
    let rel = (err / tau.iter().map(|a| a * a).sum::<f64>()).sqrt();
    assert!(rel < 0.03, "validation torques off by {:.2} %", 100.0 * rel);
    for (k, b) in got["standard"].as_array().unwrap().iter().enumerate() {
        let f = &b["friction"];
        assert!(f["viscous"].as_f64().unwrap() >= 0.0, "body {k}: {f}");
        let c = numbers(&f["coulomb"]);
        assert!(c[0] - c[1] >= 0.0, "body {k}: Fc+ − Fc− = 2 Fc ≥ 0: {f}");
        assert!(b["rotor"]["inertia"].as_f64().unwrap() >= 0.0, "body {k}");
    }
}

/// A robot file with symbolic inertial data (the seed's PR arm): the geometry's symbols are
/// given, the inertial ones are what is identified (Π in the file's symbols, m1 + m2, m2·l2,
/// m2·l2² + I2); excite writes torques only when every symbol has a value.
#[test]
fn symbolic_inertial_data_are_identified() {
    let dir = std::env::temp_dir();
    let csv = dir.join(format!("denavit-pr-{}.csv", std::process::id()));
    let geometry = ["--set", "a1=0.3", "--set", "g=9.81"];
    let inertial = [
        "--set", "m1=1.5", "--set", "m2=2", "--set", "l2=0.5", "--set", "I2=0.1",
    ];
    let mut args = vec![
        "excite",
        "examples/pr_arm.toml",
        "--period",
        "4",
        "--harmonics",
        "2",
        "--budget",
        "50",
        "-o",
        csv.to_str().unwrap(),
    ];
    args.extend(geometry);
    let (ok, out, err) = denavit(&args);
    assert!(ok, "{err}");
    assert!(out.contains("\"torques\":false"), "{out}");
    assert_eq!(
        std::fs::read_to_string(&csv).unwrap().lines().next(),
        Some("t,q1,q2,qd1,qd2,qdd1,qdd2")
    );
    args.extend(inertial);
    let (ok, _, err) = denavit(&args);
    assert!(ok, "{err}");
    let mut id = vec!["identify", "examples/pr_arm.toml", csv.to_str().unwrap()];
    id.extend(geometry);
    let (ok, out, err) = denavit(&id);
    assert!(ok, "{err}");
    let got: Value = serde_json::from_str(&out).unwrap();
    assert!(
        got.get("Pi_file").is_none(),
        "no values for the inertial symbols: {out}"
    );
    id.extend(inertial);
    let (ok, out, err) = denavit(&id);
    assert!(ok, "{err}");
    let want: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(want["Pi_names"], got["Pi_names"]);
    let e = support::rel_err(&numbers(&got["Pi"]), &numbers(&want["Pi_file"]), 1.0);
    assert!(e < 1e-9, "Pi {} against {}", got["Pi"], want["Pi_file"]);
    let _ = std::fs::remove_file(&csv);
}

/// Edge cases: weighted least squares on exact data (zero residuals) still gives Π exactly; a
/// value that is not finite is refused before any work; an excitation with many harmonics
/// keeps every written sample within the limits, and the search never ends worse than the best
/// random start.
#[test]
fn weighted_exact_data_infinite_values_and_many_harmonics() {
    let got = identify(&[
        &format!("{DATA}/puma560_excitation_clean.csv"),
        "--weighted",
    ]);
    let e = support::rel_err(&numbers(&got["Pi"]), &numbers(&got["Pi_file"]), 1.0);
    assert!(e < 1e-9, "weighted on exact data: {e:e}");
    let (ok, _, err) = denavit(&[
        "identify",
        "examples/pr_arm.toml",
        &format!("{DATA}/puma560_excitation_clean.csv"),
        "--set",
        "a1=0.3",
        "--set",
        "g=9.81",
        "--set",
        "m2=1e400",
        "--consistent",
    ]);
    assert!(
        !ok && err.contains("`1e400` is not a finite number"),
        "{err}"
    );
    let out = std::env::temp_dir().join(format!("denavit-h50-{}.csv", std::process::id()));
    let (ok, stdout, err) = denavit(&[
        "excite",
        "examples/puma560.toml",
        "--period",
        "10",
        "--harmonics",
        "50",
        "--budget",
        "30",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let json: Value = serde_json::from_str(&stdout).unwrap();
    let (c, best) = (
        json["condition_number"].as_f64().unwrap(),
        json["best_random_condition_number"].as_f64().unwrap(),
    );
    assert!(c <= best && best <= json["random_condition_number"].as_f64().unwrap());
    let text = std::fs::read_to_string(&out).unwrap();
    for line in text.lines().skip(1) {
        let r: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        for j in 0..6 {
            assert!(
                r[1 + j].abs() <= 1.5 && r[7 + j].abs() <= 1.5 && r[13 + j].abs() <= 3.0,
                "{line}"
            );
        }
    }
    let _ = std::fs::remove_file(&out);
}
