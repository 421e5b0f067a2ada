//! Models too large to print: `derive` expands into the polynomial normal form, which grows
//! exponentially with the chain; past `--max-terms` it stops at once with an error that names
//! the way out (`eval`, `generate`, a larger limit) instead of taking minutes and gigabytes.

mod support;

use support::denavit;

#[test]
fn a_humanoid_is_refused_quickly_not_expanded_for_minutes() {
    // 30 joints on a floating base: the expansion would take over five minutes and 6.5 GB.
    let start = std::time::Instant::now();
    let (ok, out, err) = denavit(&[
        "derive",
        "tests/data/urdf/humanoid30.urdf",
        "--floating-base",
        "--only",
        "tau",
    ]);
    assert!(!ok && out.is_empty(), "{}", &out[..out.len().min(200)]);
    assert!(
        err.contains("the expanded model of humanoid30 is too large to print")
            && err.contains("passed 5000000 terms")
            && err.contains("denavit eval")
            && err.contains("--max-terms"),
        "{err}"
    );
    // Not a timing test: a guard that the refusal did not run the expansion to its end.
    assert!(start.elapsed().as_secs() < 120, "{:?}", start.elapsed());
}

#[test]
fn the_limit_is_the_users() {
    let tau = |limit: &str| {
        denavit(&[
            "derive",
            "examples/panda.toml",
            "--only",
            "tau",
            "--max-terms",
            limit,
        ])
    };
    let (ok, out, err) = tau("100000");
    assert!(
        !ok && out.is_empty() && err.contains("passed 100000 terms"),
        "{err}"
    );
    let (ok, out, err) = tau("5000000");
    assert!(ok && out.contains("tau"), "{err}");
    // The regressor has its own expansion under the same limit.
    let (ok, _, err) = denavit(&[
        "derive",
        "examples/panda.toml",
        "--only",
        "Y",
        "--max-terms",
        "1000",
    ]);
    assert!(
        !ok && err.contains("the expanded regressor of panda"),
        "{err}"
    );
}
