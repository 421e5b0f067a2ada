#!/bin/bash
# A/B of generated code at run time: two generated files of the same robot in one binary, their
# function timed alternately (64 rotating inputs, opaque calls, 25 loops of 100 000 calls per
# round; each result is kept whole by black_box, so no entry is optimised away).
#   benches/scripts/ab_runtime.sh A.rs B.rs FUNCTION     (FUNCTION: tau M g cqd C dtau fd Y;
#   C: coriolis_matrix, cqd: coriolis_vector)
# Where a large straight-line function lands in memory moves its time by up to 40 % on its own
# (the same B ran 282 or 424 ns 256 bytes apart, and one binary's second side ran slower than
# its first in every placement), so each side gets a binary of its own, the two identical but for
# the generated file, and both are built AB_SHIFTS times (default 8), the function moved by 0,
# 448, 896, … bytes of padding; the two binaries run in turn, AB_ROUNDS times each (default 2). A
# line per placement (the lowest ns per call of each side, b/a), then the median over the
# placements: the figure to quote.
# Make A from the old binary: git worktree add /tmp/old REV && (cd /tmp/old && cargo build
# --release --bin denavit) && /tmp/old/target/release/denavit generate ROBOT -o A.rs; B from the
# new one. Pinned to the last CPU, built for the native CPU (as ../shared/bench does).
set -eu
a=$(realpath "${1:?the first generated file}"); b=$(realpath "${2:?the second generated file}")
which=${3:?the function: tau M g cqd C dtau fd Y}
dir=${AB_DIR:-$(mktemp -d)}  # AB_DIR: keep the harness there
[ -n "${AB_DIR:-}" ] || trap 'rm -rf "$dir"' EXIT
name() { grep -m1 -o "pub struct [A-Za-z0-9_]*" "$1" | cut -d' ' -f3; }
sa=$(name "$a"); sb=$(name "$b")
mkdir -p "$dir/src"
cat > "$dir/Cargo.toml" <<'EOF'
[package]
name = "ab"
version = "0.1.0"
edition = "2021"
[dependencies]
nalgebra = { version = "0.33", default-features = false, features = ["std"] }
[profile.release]
codegen-units = 1
[workspace]
EOF
cat > "$dir/src/main.rs" <<EOF
#![allow(dead_code, clippy::all)]
use nalgebra::SVector;
use std::hint::black_box;
use std::time::Instant;
mod side { include!("SIDE_FILE"); }
const NQ: usize = side::SIDE_NAME::NQ;
const NV: usize = side::SIDE_NAME::NV;
type X = (SVector<f64, NQ>, SVector<f64, NV>, SVector<f64, NV>);
fn inputs() -> Vec<X> {
    let mut s = 12345u64;
    let mut r = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    (0..64)
        .map(|_| (SVector::from_fn(|_, _| r()), SVector::from_fn(|_, _| r()), SVector::from_fn(|_, _| r())))
        .collect()
}
/// (minimum, median) ns per call over 25 loops.
fn time(xs: &[X], f: &dyn Fn(&X) -> f64) -> (f64, f64) {
    let mut t: Vec<f64> = (0..25)
        .map(|_| {
            let start = Instant::now();
            let mut acc = 0.0;
            for i in 0..100_000 {
                acc += f(black_box(&xs[i % 64]));
            }
            black_box(acc);
            start.elapsed().as_nanos() as f64 / 100_000.0
        })
        .collect();
    t.sort_by(|x, y| x.partial_cmp(y).unwrap());
    (t[0], t[12])
}
macro_rules! call {
    (\$r:expr, \$x:expr) => {{
        let (q, qd, qdd) = \$x;
        let r = \$r;
        match "$which" {
            "tau" => black_box(r.inverse_dynamics(q, qd, qdd))[1],
            "M" => black_box(r.mass_matrix(q))[(1, 1)],
            "g" => black_box(r.gravity(q))[1],
            "cqd" => black_box(r.coriolis_vector(q, qd))[1],
            "C" => black_box(r.coriolis_matrix(q, qd))[(1, 1)],
            "dtau" => { let (x, y) = black_box(r.inverse_dynamics_derivatives(q, qd, qdd)); x[(1, 1)] + y[(1, 1)] }
            "fd" => black_box(r.forward_dynamics(q, qd, qdd))[1],
            "Y" => black_box(r.regressor(q, qd, qdd))[(1, 1)],
            w => panic!("no function {w}"),
        }
    }};
}
// The side's function is called through a function of its own that is never inlined into the
// timing loop: inlined, it is laid out and register-allocated inside the loop's closure.
// The function in a section of its own, after a 4 KiB boundary and a padding that each build
// changes: the same address in both sides' binaries.
core::arch::global_asm!(
    ".pushsection .text.ab_side,\"ax\",@progbits",
    ".p2align 12",
    ".skip PAD_BYTES, 0x90",
    ".popsection"
);
#[inline(never)]
#[link_section = ".text.ab_side"]
fn side_fn(r: &side::SIDE_NAME, x: &X) -> f64 { call!(r, x) }
fn main() {
    let xs = inputs();
    let r = side::SIDE_NAME::default();
    let t = time(&xs, &|x| side_fn(&r, x));
    println!("{:.1} {:.1}", t.0, t.1);
}
EOF
mv "$dir/src/main.rs" "$dir/main.rs.in"
shifts=${AB_SHIFTS:-8}; rounds=${AB_ROUNDS:-2}
for ((k = 0; k < shifts; k++)); do
  pad=$((k * 448))
  for side in a b; do
    if [ $side = a ]; then file=$a; struct=$sa; else file=$b; struct=$sb; fi
    sed "s|SIDE_FILE|$file|; s/SIDE_NAME/$struct/g; s/PAD_BYTES/$pad/" "$dir/main.rs.in" > "$dir/src/main.rs"
    (cd "$dir" && RUSTFLAGS="-C target-cpu=native" cargo build --release -q)
    cp "$dir/target/release/ab" "$dir/side_$side"
  done
  # The two binaries in turn; the lowest time of each side over the rounds, and their ratio.
  for ((r = 0; r < rounds; r++)); do
    for side in a b; do echo "$side $(taskset -c "$(($(nproc) - 1))" "$dir/side_$side")"; done
  done | awk -v pad="$pad" '$1 == "a" && (ma == "" || $2 < ma) { ma = $2 } $1 == "b" && (mb == "" || $2 < mb) { mb = $2 }
      END { printf "padding %5d: a %.1f ns, b %.1f ns, b/a %.3f\n", pad, ma, mb, mb / ma }'
done | tee "$dir/placements.txt"
awk '{ print $NF }' "$dir/placements.txt" | sort -n |
  awk '{ r[NR] = $1 } END { printf "over %d placements: b/a median %.3f (from %.3f to %.3f)\n", NR, r[int((NR + 1) / 2)], r[1], r[NR] }'
