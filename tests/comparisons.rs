//! The numeric comparison every check is built on fails on a broken output: a NaN or an infinity
//! on either side is an infinite error, never a small one.

mod support;
use support::rel_err;

#[test]
fn a_non_finite_entry_is_an_infinite_error() {
    let good = [1.0, -2.0, 3.0];
    assert!(rel_err(&good, &good, 1e-3) == 0.0);
    assert!(rel_err(&[1.0, -2.0, 3.0 + 1e-9], &good, 1e-3) < 1e-9);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let broken = [1.0, bad, 3.0];
        assert_eq!(rel_err(&broken, &good, 1e-3), f64::INFINITY);
        assert_eq!(rel_err(&good, &broken, 1e-3), f64::INFINITY);
        let a_check_passes = rel_err(&broken, &good, 1e-3) < 1e-6;
        assert!(!a_check_passes);
    }
}
