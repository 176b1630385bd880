//! Accuracy of the bare-metal square root, sine and cosine (the `libm` crate's, what
//! `maarco-generated` uses without `std`) against the standard library's, in ulps (units in
//! the last place), over the full range: small and moderate arguments, large ones (where the
//! argument reduction decides), subnormals for the square root. The hand-written versions
//! they replaced were measured by this example at commit b6ed15c.
//!
//! Run: `cargo run --release -p maarco-tests --example math_accuracy` (figures in
//! BENCHMARKS.md, "Bare-metal math").

/// The distance in ulps between two doubles (0 when equal, infinite when one is NaN).
fn ulps(a: f64, b: f64) -> f64 {
    if a == b || (a.is_nan() && b.is_nan()) {
        return 0.0;
    }
    if a.is_nan() || b.is_nan() {
        return f64::INFINITY;
    }
    // Doubles as integers in the order of their values (-0 and +0 together).
    let ord = |x: f64| {
        let i = x.to_bits() as i64;
        if i < 0 { i64::MIN.wrapping_sub(i) } else { i }
    };
    (ord(a) as i128 - ord(b) as i128).unsigned_abs() as f64
}

/// A small deterministic generator (xorshift64*), uniform in [0, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Worst and mean ulps and the share above 1 ulp of `f` against `reference` over `xs`.
fn stats(xs: &[f64], f: impl Fn(f64) -> f64, reference: impl Fn(f64) -> f64) -> (f64, f64, f64) {
    let (mut worst, mut sum, mut above) = (0.0_f64, 0.0, 0usize);
    for &x in xs {
        let e = ulps(f(x), reference(x));
        worst = worst.max(e);
        sum += e.min(1e300);
        if e > 1.0 {
            above += 1;
        }
    }
    (worst, sum / xs.len() as f64, above as f64 / xs.len() as f64)
}

fn line(what: &str, name: &str, (worst, mean, above): (f64, f64, f64)) {
    println!(
        "{what:<34} {name:<9} worst {worst:>10.3e} ulp  mean {mean:>9.3e}  > 1 ulp {:>7.3} %",
        100.0 * above
    );
}

fn main() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let n = 1_000_000;
    let uniform = |rng: &mut Rng, a: f64, b: f64, n: usize| -> Vec<f64> {
        (0..n).map(|_| a + (b - a) * rng.next()).collect()
    };
    // |x| = 10^e, e uniform: every binade from 10^lo to 10^hi, both signs.
    let log_uniform = |rng: &mut Rng, lo: f64, hi: f64, n: usize| -> Vec<f64> {
        (0..n)
            .map(|k| {
                let x = 10f64.powf(lo + (hi - lo) * rng.next());
                if k % 2 == 0 { x } else { -x }
            })
            .collect()
    };
    let ranges: Vec<(&str, Vec<f64>)> = vec![
        ("[-pi/4, pi/4]", uniform(&mut rng, -0.785, 0.785, n)),
        ("[-10, 10] (angles)", uniform(&mut rng, -10.0, 10.0, n)),
        ("[-1e3, 1e3]", uniform(&mut rng, -1e3, 1e3, n)),
        ("|x| in [1e3, 1e9]", log_uniform(&mut rng, 3.0, 9.0, n)),
        ("|x| in [1e9, 1e300]", log_uniform(&mut rng, 9.0, 300.0, n)),
    ];
    for (what, xs) in &ranges {
        line(
            &format!("sin {what}"),
            "libm",
            stats(xs, |x| libm::sincos(x).0, f64::sin),
        );
        line(
            &format!("cos {what}"),
            "libm",
            stats(xs, |x| libm::sincos(x).1, f64::cos),
        );
    }
    let sq: Vec<f64> = (0..n)
        .map(|_| 10f64.powf(-320.0 + 628.0 * rng.next()))
        .collect();
    let near_one = uniform(&mut rng, 0.0, 4.0, n);
    for (what, xs) in [("sqrt [1e-320, 1e308]", &sq), ("sqrt [0, 4]", &near_one)] {
        line(what, "libm", stats(xs, libm::sqrt, f64::sqrt));
    }
}
