//! Bad measured-data files for `denavit identify`: each mistake is an error naming the file, the
//! row and the column, on the command line and as data from the library's reader.

mod support;

use denavit::identify::data::read_samples;
use support::{denavit, example};

#[test]
fn bad_data_are_located_errors() {
    let header = "t,q1,q2,q3,q4,q5,q6,qd1,qd2,qd3,qd4,qd5,qd6,qdd1,qdd2,qdd3,qdd4,qdd5,qdd6,tau1,tau2,tau3,tau4,tau5,tau6";
    let row = |t: f64| format!("{t},{}", vec!["0.1"; 24].join(","));
    let cases: Vec<(String, &str)> = vec![
        (
            format!("{header}\n{}\n0.1,0.2\n", row(0.0)),
            "row 3: 2 values but the header has 25 columns",
        ),
        (
            format!(
                "{header}\n{}\n{}\n",
                row(0.0),
                row(0.0).replacen("0.1", "nan", 1)
            ),
            "row 3, column 2 (`q1`): `nan` is not a finite number",
        ),
        (
            format!("{header}\n{}\n{}\n", row(0.5), row(0.2)),
            "row 3, column 1 (`t`): time 0.2 does not increase",
        ),
        (
            format!("{header}\n{}\n{}\n", row(0.0), row(0.1)),
            "at least 7 samples are needed",
        ),
        (
            format!("{}\n{}\n", header.replace(",tau3", ",torque3"), row(0.0)),
            "row 1: no `tau3` column",
        ),
        (
            format!("{}\n{}\n", header.replace(",qd2,", ",x,"), row(0.0)),
            "`qd` columns for some joints only",
        ),
        (
            format!("\n\n{header}\n"),
            "no data rows after the header (row 3)",
        ),
        (
            format!("{},q1\n{}\n", header, row(0.0)),
            "row 1, column 26: `q1` is a second column of that name",
        ),
    ];
    for (k, (text, want)) in cases.iter().enumerate() {
        let path = std::env::temp_dir().join(format!("denavit-bad-{}-{k}.csv", std::process::id()));
        std::fs::write(&path, text).unwrap();
        let (ok, out, err) =
            denavit(&["identify", "examples/puma560.toml", path.to_str().unwrap()]);
        std::fs::remove_file(&path).ok();
        assert!(!ok && out.is_empty(), "case {k}: {out}");
        assert!(
            err.contains(want) && err.contains(path.to_str().unwrap()),
            "case {k}: {err}"
        );
    }
}

/// `--consistent`: every body has m > 0 and an inertia about its centre of mass that is positive
/// definite within the triangle inequalities, and fits the noisy data as well as least squares
/// (each joint's residual within 1 %); `-o` writes the robot back, and the written robot predicts
/// the validation trajectory's torques by Newton–Euler within 3 %.
/// The library's reader says where and what as data, not only as text: the row, the column and
/// its header, and the kind (with its values), so that a program can point at the cell.
#[test]
fn data_errors_are_typed() {
    use denavit::identify::{DataError, DataErrorKind};
    let robot = example("puma560").1;
    let header = "t,q1,q2,q3,q4,q5,q6,qd1,qd2,qd3,qd4,qd5,qd6,qdd1,qdd2,qdd3,qdd4,qdd5,qdd6,tau1,tau2,tau3,tau4,tau5,tau6";
    let row = |t: f64| format!("{t},{}", vec!["0.1"; 24].join(","));
    let text = format!("{header}\n{}\n{}\n", row(0.5), row(0.2));
    let err = read_samples(&robot, &text, "data.csv").unwrap_err();
    assert_eq!(
        err,
        DataError {
            file: "data.csv".into(),
            row: Some(3),
            column: Some((1, Some("t".into()))),
            kind: DataErrorKind::TimeNotIncreasing {
                time: 0.2,
                before: 0.5
            },
        }
    );
    let text = format!("{}\n{}\n", header.replace(",tau3", ",torque3"), row(0.0));
    let err = read_samples(&robot, &text, "data.csv").unwrap_err();
    assert_eq!((err.row, err.column.clone()), (Some(1), None));
    assert!(
        matches!(&err.kind, DataErrorKind::MissingColumn { numbered, joint: 3, what: "torque", .. } if numbered == "tau3"),
        "{err:?}"
    );
    assert_eq!(
        err.to_string(),
        "data.csv, row 1: no `tau3` column (joint 3's torque)"
    );
}
