#!/bin/bash
# This machine's clock and its floating-point latencies, for `roofline.py --ghz` and its latency
# table: a chain of 10⁹ dependent integer additions (1 cycle each on every x86 core) gives the
# clock; chains of dependent floating-point additions, multiply-adds and multiplications then
# give their latencies in cycles. Pinned to the last CPU, as the A/B harness.
#   benches/scripts/clock.sh
set -eu
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/clock.rs" <<'RS'
use std::hint::black_box;
use std::time::Instant;
const N: u64 = 1_000_000_000;
/// Seconds per operation of a chain of N dependent `$op`s on `$x` (eight per loop iteration).
macro_rules! chain {
    ($op:literal, $class:ident, $x:expr, $y:expr) => {{
        let (mut x, y) = (black_box($x), black_box($y));
        let start = Instant::now();
        for _ in 0..N / 8 {
            unsafe {
                std::arch::asm!($op, $op, $op, $op, $op, $op, $op, $op,
                    inout($class) x, in($class) y);
            }
        }
        black_box(x);
        start.elapsed().as_secs_f64() / N as f64
    }};
}
fn main() {
    let cycle = chain!("add {0}, {1}", reg, 1u64, 3u64);
    println!("clock {:.2} GHz (a chain of dependent integer additions)", 1e-9 / cycle);
    let add = chain!("addsd {0}, {1}", xmm_reg, 1.0f64, 1e-9f64);
    let fma = chain!("vfmadd213sd {0}, {1}, {1}", xmm_reg, 1.0f64, 1e-9f64);
    let mul = chain!("mulsd {0}, {1}", xmm_reg, 1.0f64, 1.0000000001f64);
    println!("latency in cycles: addition {:.2}, multiply-add {:.2}, multiplication {:.2}",
        add / cycle, fma / cycle, mul / cycle);
}
RS
rustc -O -C target-cpu=native -o "$dir/clock" "$dir/clock.rs"
taskset -c "$(($(nproc) - 1))" "$dir/clock"
