//! Polynomials in t with f64 coefficients (lowest degree first) and the two questions the planner
//! asks of them on an interval [0, τ]: is p > 0 everywhere, and where are its roots. Both are
//! answered through the Bernstein form: the polynomial lies within the hull of its Bernstein
//! coefficients, so a subdivision (de Casteljau) either proves the sign or isolates each root
//! (one sign change of the coefficients means exactly one root). An undecided case after the
//! depth limit answers "not positive", so a check never passes by accident.

/// Subdivision depth: intervals down to τ/2³⁰.
const DEPTH: u32 = 30;

pub fn eval(p: &[f64], t: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, c| acc * t + c)
}

pub fn derivative(p: &[f64]) -> Vec<f64> {
    p.iter()
        .enumerate()
        .skip(1)
        .map(|(k, c)| k as f64 * c)
        .collect()
}

pub fn mul(p: &[f64], q: &[f64]) -> Vec<f64> {
    if p.is_empty() || q.is_empty() {
        return Vec::new();
    }
    let mut out = vec![0.0; p.len() + q.len() - 1];
    for (i, a) in p.iter().enumerate() {
        for (j, b) in q.iter().enumerate() {
            out[i + j] += a * b;
        }
    }
    out
}

/// a·p + b·q.
pub fn combine(a: f64, p: &[f64], b: f64, q: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; p.len().max(q.len())];
    for (o, c) in out.iter_mut().zip(p) {
        *o += a * c;
    }
    for (o, c) in out.iter_mut().zip(q) {
        *o += b * c;
    }
    out
}

/// The Bernstein coefficients of p(τ u) on u ∈ [0, 1].
pub fn bernstein(p: &[f64], tau: f64) -> Vec<f64> {
    let n = p.len().saturating_sub(1);
    let mut scaled = p.to_vec();
    let mut s = 1.0;
    for c in &mut scaled {
        *c *= s;
        s *= tau;
    }
    // b_i = Σ_{k ≤ i} C(i, k) / C(n, k) c_k.
    (0..=n)
        .map(|i| {
            let mut sum = 0.0;
            let mut cik = 1.0; // C(i, k)
            let mut cnk = 1.0; // C(n, k)
            for (k, c) in scaled.iter().enumerate().take(i + 1) {
                sum += cik / cnk * c;
                cik *= (i - k) as f64 / (k + 1) as f64;
                cnk *= (n - k) as f64 / (k + 1) as f64;
            }
            sum
        })
        .collect()
}

/// Coefficients kept on the stack up to this many (degree 15; the planner's are at most 12).
const STACK: usize = 16;

/// Splits Bernstein coefficients at u = 1/2 into the two halves' (`left` and `right` as long
/// as `b`).
fn split_into(b: &[f64], left: &mut [f64], right: &mut [f64]) {
    let n = b.len();
    let mut work = [0.0; STACK];
    let mut heap;
    let work: &mut [f64] = if n <= STACK {
        &mut work[..n]
    } else {
        heap = b.to_vec();
        &mut heap
    };
    work.copy_from_slice(b);
    for level in 0..n {
        left[level] = work[0];
        right[n - 1 - level] = work[n - 1 - level];
        for i in 0..n - 1 - level {
            work[i] = 0.5 * (work[i] + work[i + 1]);
        }
    }
}

fn split(b: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let (mut l, mut r) = (vec![0.0; b.len()], vec![0.0; b.len()]);
    split_into(b, &mut l, &mut r);
    (l, r)
}

/// p(t) > 0 for every t in [0, τ], proven by subdivision.
pub fn positive_on(p: &[f64], tau: f64) -> bool {
    if p.is_empty() {
        return false;
    }
    positive(&bernstein(p, tau), DEPTH)
}

fn positive(b: &[f64], depth: u32) -> bool {
    if b.iter().all(|&c| c > 0.0) {
        return true;
    }
    // An end value (exact in the Bernstein form) that is not positive disproves it.
    if b[0] <= 0.0 || b[b.len() - 1] <= 0.0 || depth == 0 {
        return false;
    }
    let n = b.len();
    if n <= STACK {
        let (mut l, mut r) = ([0.0; STACK], [0.0; STACK]);
        split_into(b, &mut l[..n], &mut r[..n]);
        positive(&l[..n], depth - 1) && positive(&r[..n], depth - 1)
    } else {
        let (l, r) = split(b);
        positive(&l, depth - 1) && positive(&r, depth - 1)
    }
}

/// The roots of p in [0, τ], in increasing order (a tangency counts as a root). A polynomial
/// that is zero everywhere has every t as a root: `None`.
pub fn roots_on(p: &[f64], tau: f64) -> Option<Vec<f64>> {
    if p.iter().all(|&c| c == 0.0) {
        return None;
    }
    let mut out = Vec::new();
    isolate(p, &bernstein(p, tau), 0.0, tau, DEPTH, &mut out);
    out.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * tau.max(1.0));
    Some(out)
}

fn isolate(p: &[f64], b: &[f64], lo: f64, hi: f64, depth: u32, out: &mut Vec<f64>) {
    if b.iter().all(|&c| c > 0.0) || b.iter().all(|&c| c < 0.0) {
        return;
    }
    let changes = b
        .iter()
        .filter(|c| **c != 0.0)
        .collect::<Vec<_>>()
        .windows(2)
        .filter(|w| (*w[0] < 0.0) != (*w[1] < 0.0))
        .count();
    let (f_lo, f_hi) = (b[0], b[b.len() - 1]);
    if changes == 1 && f_lo != 0.0 && f_hi != 0.0 {
        out.push(bisect(p, lo, hi));
        return;
    }
    if depth == 0 {
        // Too close to tell apart: one (possibly multiple) root here.
        out.push(0.5 * (lo + hi));
        return;
    }
    let mid = 0.5 * (lo + hi);
    let (l, r) = split(b);
    isolate(p, &l, lo, mid, depth - 1, out);
    isolate(p, &r, mid, hi, depth - 1, out);
}

/// The root of p in [lo, hi], where p changes sign once.
fn bisect(p: &[f64], mut lo: f64, mut hi: f64) -> f64 {
    let mut f_lo = eval(p, lo);
    if f_lo == 0.0 {
        return lo;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        let f = eval(p, mid);
        if f == 0.0 {
            return mid;
        }
        if (f < 0.0) == (f_lo < 0.0) {
            lo = mid;
            f_lo = f;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bernstein_form_reproduces_the_polynomial() {
        // p = 1 − 3t + t³ on [0, 2]: the Bernstein polynomial at u equals p(2u).
        let p = [1.0, -3.0, 0.0, 1.0];
        let b = bernstein(&p, 2.0);
        for u in [0.0f64, 0.25, 0.5, 0.9, 1.0] {
            let n = 3;
            let mut s = 0.0;
            let mut c = 1.0;
            for (i, bi) in b.iter().enumerate() {
                s += c * u.powi(i as i32) * (1.0 - u).powi((n - i) as i32) * bi;
                c *= (n - i) as f64 / (i + 1) as f64;
            }
            assert!((s - eval(&p, 2.0 * u)).abs() < 1e-12, "{u}");
        }
    }

    #[test]
    fn positivity_and_roots() {
        // (t − 1)² + 0.01 > 0, but (t − 1)² − 0.01 is not; its roots are 0.9 and 1.1.
        assert!(positive_on(&[1.01, -2.0, 1.0], 3.0));
        assert!(!positive_on(&[0.99, -2.0, 1.0], 3.0));
        let r = roots_on(&[0.99, -2.0, 1.0], 3.0).unwrap();
        assert_eq!(r.len(), 2);
        assert!(
            (r[0] - 0.9).abs() < 1e-12 && (r[1] - 1.1).abs() < 1e-12,
            "{r:?}"
        );
        // A tangency is not positive, and is a root.
        assert!(!positive_on(&[1.0, -2.0, 1.0], 3.0));
        let r = roots_on(&[1.0, -2.0, 1.0], 3.0).unwrap();
        assert!(r.len() == 1 && (r[0] - 1.0).abs() < 1e-6, "{r:?}");
        // Roots outside the interval are not reported; zero everywhere is `None`.
        assert_eq!(roots_on(&[-5.0, 1.0], 3.0), Some(vec![]));
        assert_eq!(roots_on(&[0.0, 0.0], 3.0), None);
        assert_eq!(mul(&[1.0, 1.0], &[-1.0, 1.0]), vec![-1.0, 0.0, 1.0]);
        assert_eq!(derivative(&[5.0, 3.0, 2.0]), vec![3.0, 4.0]);
    }
}
