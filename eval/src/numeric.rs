//! The numerical building blocks of the metrics, written to give the same
//! floating-point results as the NumPy/SciPy functions the Python harness
//! calls (same operations in the same order):
//!
//! - [`interp`]: `numpy.interp` (exact sample hit returns the sample, held
//!   outside the table, `slope * (x - x_j) + y_j` inside);
//! - [`sum`]: `numpy.sum` of a contiguous float64 array (pairwise
//!   summation with blocks of 128 and eight accumulators);
//! - [`butter_lowpass2`]: `scipy.signal.butter(2, wn)` (analog prototype,
//!   frequency pre-warping, bilinear transform, polynomial expansion);
//! - [`lfilter_zi`], [`lfilter`], [`filtfilt`]: `scipy.signal.lfilter_zi`,
//!   the direct form II transposed of `scipy.signal.lfilter` and
//!   `scipy.signal.filtfilt` with its defaults (odd extension of
//!   `3 * max(len(a), len(b))` samples, initial conditions `zi * x[0]`);
//!
//! and [`median`], `numpy.median`.

/// `numpy.interp(x, xp, fp)` for increasing `xp` (values held outside).
pub fn interp(x: f64, xp: &[f64], fp: &[f64]) -> f64 {
    interp_at(x, xp, fp, xp.partition_point(|&v| v <= x))
}

/// [`interp`] given `upto = xp.partition_point(|&v| v <= x)` (the number
/// of samples at or before `x`; [`Walk`] finds it for increasing `x`).
pub fn interp_at(x: f64, xp: &[f64], fp: &[f64], upto: usize) -> f64 {
    debug_assert_eq!(xp.len(), fp.len());
    let n = xp.len();
    if n == 0 {
        return f64::NAN;
    }
    if x.is_nan() {
        return x;
    }
    if x < xp[0] {
        return fp[0];
    }
    if x > xp[n - 1] {
        return fp[n - 1];
    }
    // j: the last index with xp[j] <= x
    let j = upto.saturating_sub(1);
    if j == n - 1 || xp[j] == x {
        return fp[j];
    }
    let slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j]);
    let r = slope * (x - xp[j]) + fp[j];
    if r.is_nan() {
        let r2 = slope * (x - xp[j + 1]) + fp[j + 1];
        if r2.is_nan() && fp[j] == fp[j + 1] {
            return fp[j];
        }
        return r2;
    }
    r
}

/// `partition_point` over an increasing table for queries that do not
/// decrease: each found by walking on from the previous one (the same
/// indices as the binary search, in linear time over a whole record).
pub struct Walk<'a> {
    xs: &'a [f64],
    k: usize,
}

impl<'a> Walk<'a> {
    pub fn new(xs: &'a [f64]) -> Walk<'a> {
        Walk { xs, k: 0 }
    }

    /// `xs.partition_point(|&v| v <= x)`.
    pub fn upto(&mut self, x: f64) -> usize {
        while self.k < self.xs.len() && self.xs[self.k] <= x {
            self.k += 1;
        }
        self.k
    }

    /// `xs.partition_point(|&v| v < x)`.
    pub fn before(&mut self, x: f64) -> usize {
        while self.k < self.xs.len() && self.xs[self.k] < x {
            self.k += 1;
        }
        self.k
    }
}

/// NumPy's pairwise summation (`numpy.add.reduce` of a contiguous array).
fn pairwise(a: &[f64]) -> f64 {
    let n = a.len();
    if n < 8 {
        let mut res = 0.0;
        for &x in a {
            res += x;
        }
        res
    } else if n <= 128 {
        let mut r = [0.0f64; 8];
        r.copy_from_slice(&a[..8]);
        let mut i = 8;
        while i < n - (n % 8) {
            for k in 0..8 {
                r[k] += a[i + k];
            }
            i += 8;
        }
        let mut res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        while i < n {
            res += a[i];
            i += 1;
        }
        res
    } else {
        let mut n2 = n / 2;
        n2 -= n2 % 8;
        pairwise(&a[..n2]) + pairwise(&a[n2..])
    }
}

/// `numpy.sum` of a float64 array.
pub fn sum(a: &[f64]) -> f64 {
    0.0 + pairwise(a)
}

/// `numpy.percentile(v, p)` with its default linear interpolation, of
/// unsorted values without NaN (at least one).
pub fn percentile(v: &[f64], p: f64) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let rank = p / 100.0 * (s.len() - 1) as f64;
    let (lo, hi) = (rank.floor() as usize, rank.ceil() as usize);
    s[lo] + (s[hi] - s[lo]) * (rank - lo as f64)
}

/// `numpy.median` (NaN when empty or when some value is NaN).
pub fn median(v: &[f64]) -> f64 {
    if v.is_empty() || v.iter().any(|x| x.is_nan()) {
        return f64::NAN;
    }
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.partial_cmp(b).expect("no NaN"));
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        // numpy.mean of the two middle values
        (0.0 + s[n / 2 - 1] + s[n / 2]) / 2.0
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct C64 {
    re: f64,
    im: f64,
}

impl C64 {
    const fn new(re: f64, im: f64) -> C64 {
        C64 { re, im }
    }
    fn add(self, o: C64) -> C64 {
        C64::new(self.re + o.re, self.im + o.im)
    }
    fn sub(self, o: C64) -> C64 {
        C64::new(self.re - o.re, self.im - o.im)
    }
    fn mul(self, o: C64) -> C64 {
        C64::new(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)
    }
    /// NumPy's complex division (Smith's method).
    fn div(self, o: C64) -> C64 {
        let (ar, ai, br, bi) = (self.re, self.im, o.re, o.im);
        if br.abs() >= bi.abs() {
            if br == 0.0 && bi == 0.0 {
                return C64::new(ar / br.abs(), ai / br.abs());
            }
            let rat = bi / br;
            let scl = 1.0 / (br + bi * rat);
            C64::new((ar + ai * rat) * scl, (ai - ar * rat) * scl)
        } else {
            let rat = br / bi;
            let scl = 1.0 / (bi + br * rat);
            C64::new((ar * rat + ai) * scl, (ai * rat - ar) * scl)
        }
    }
    fn exp(self) -> C64 {
        let e = self.re.exp();
        C64::new(e * self.im.cos(), e * self.im.sin())
    }
}

/// `scipy.signal.butter(2, wn)` for 0 < wn < 1 (wn relative to Nyquist):
/// returns (b, a).
pub fn butter_lowpass2(wn: f64) -> ([f64; 3], [f64; 3]) {
    const N: f64 = 2.0;
    let pi = std::f64::consts::PI;
    // buttap: p = -exp(1j * pi * m / (2 N)), m = -1, 1
    let j_pi = C64::new(0.0, pi);
    let poles: [C64; 2] = [-1.0f64, 1.0].map(|m| {
        let arg = j_pi.mul(C64::new(m, 0.0)).div(C64::new(2.0 * N, 0.0));
        let e = arg.exp();
        C64::new(-e.re, -e.im)
    });
    // iirfilter: fs = 2, pre-warp
    let fs = 2.0;
    let warped = 2.0 * fs * (pi * wn / fs).tan();
    // lp2lp_zpk
    let wo = C64::new(warped, 0.0);
    let p_lp = poles.map(|p| wo.mul(p));
    let k_lp = 1.0 * warped.powi(2);
    // bilinear_zpk
    let fs2 = C64::new(2.0 * fs, 0.0);
    let p_z = p_lp.map(|p| fs2.add(p).div(fs2.sub(p)));
    let prod = C64::new(1.0, 0.0).mul(fs2.sub(p_lp[0])).mul(fs2.sub(p_lp[1]));
    let k_z = k_lp * C64::new(1.0, 0.0).div(prod).re;
    // zpk2tf: b = k * poly([-1, -1]) = k [1, 2, 1]; a = poly(p_z), real part
    let b = [k_z * 1.0, k_z * 2.0, k_z * 1.0];
    let m0 = C64::new(-p_z[0].re, -p_z[0].im);
    let m1 = C64::new(-p_z[1].re, -p_z[1].im);
    let a1 = m0.add(m1);
    let a2 = m0.mul(m1);
    (b, [1.0, a1.re, a2.re])
}

/// `scipy.signal.lfilter_zi(b, a)` for second-order b, a with a[0] = 1:
/// solves (I - A) zi = B by LU with partial pivoting as LAPACK does.
pub fn lfilter_zi(b: &[f64; 3], a: &[f64; 3]) -> [f64; 2] {
    assert!(a[0] == 1.0, "a[0] must be 1");
    // I - companion(a).T = [[1 + a1, -1], [a2, 1]]
    let mut m = [[1.0 + a[1], -1.0], [a[2], 1.0]];
    let mut rhs = [b[1] - a[1] * b[0], b[2] - a[2] * b[0]];
    if m[1][0].abs() > m[0][0].abs() {
        m.swap(0, 1);
        rhs.swap(0, 1);
    }
    let l = m[1][0] * (1.0 / m[0][0]);
    let u22 = m[1][1] - l * m[0][1];
    let y1 = rhs[0];
    let y2 = rhs[1] - l * y1;
    let z2 = y2 / u22;
    let z1 = (y1 - m[0][1] * z2) / m[0][0];
    [z1, z2]
}

/// Direct form II transposed filter of second order (scipy.signal.lfilter
/// with a[0] = 1) over `x` into `y`, from the state `z`; returns the final
/// state.
pub fn lfilter(
    b: &[f64; 3],
    a: &[f64; 3],
    x: impl Iterator<Item = f64>,
    mut z: [f64; 2],
    y: &mut Vec<f64>,
) -> [f64; 2] {
    for xn in x {
        let yn = z[0] + b[0] * xn;
        z[0] = z[1] + xn * b[1] - yn * a[1];
        z[1] = xn * b[2] - yn * a[2];
        y.push(yn);
    }
    z
}

/// `scipy.signal.filtfilt(b, a, x)` with the default odd padding of
/// `3 * max(len(a), len(b)) = 9` samples; needs `x.len() > 9`.
pub fn filtfilt(b: &[f64; 3], a: &[f64; 3], x: &[f64]) -> Vec<f64> {
    let edge = 9;
    let n = x.len();
    assert!(n > edge, "filtfilt needs more than {edge} samples");
    let mut ext = Vec::with_capacity(n + 2 * edge);
    let (x0, xn) = (x[0], x[n - 1]);
    for i in (1..=edge).rev() {
        ext.push(2.0 * x0 - x[i]);
    }
    ext.extend_from_slice(x);
    for i in 0..edge {
        ext.push(2.0 * xn - x[n - 2 - i]);
    }
    let zi = lfilter_zi(b, a);
    let e0 = ext[0];
    let mut fwd = Vec::with_capacity(ext.len());
    lfilter(b, a, ext.iter().copied(), [zi[0] * e0, zi[1] * e0], &mut fwd);
    let y0 = *fwd.last().expect("non-empty");
    let mut bwd = Vec::with_capacity(ext.len());
    lfilter(b, a, fwd.iter().rev().copied(), [zi[0] * y0, zi[1] * y0], &mut bwd);
    bwd.reverse();
    bwd[edge..edge + n].to_vec()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn butterworth_coefficients_match_scipy() {
        // scipy.signal.butter(2, 0.2) and lfilter_zi (SciPy 1.17)
        let (b, a) = butter_lowpass2(10.0 / (0.5 / 0.01));
        let rb = [0.0674552738890719, 0.1349105477781438, 0.0674552738890719];
        let ra = [1.0, -1.1429805025399011, 0.41280159809618877];
        for i in 0..3 {
            assert!((b[i] - rb[i]).abs() <= 2e-16 * rb[i].abs(), "b[{i}] {} vs {}", b[i], rb[i]);
            assert!((a[i] - ra[i]).abs() <= 2e-16 * ra[i].abs(), "a[{i}] {} vs {}", a[i], ra[i]);
        }
        let zi = lfilter_zi(&b, &a);
        let rz = [0.9325447261109279, -0.34534632420711675];
        for i in 0..2 {
            assert!((zi[i] - rz[i]).abs() <= 4e-16 * rz[i].abs(), "zi[{i}] {} vs {}", zi[i], rz[i]);
        }
    }

    #[test]
    fn filtfilt_matches_scipy() {
        let (b, a) = butter_lowpass2(0.2);
        let x: Vec<f64> = (0..40).map(|k| (k as f64 * 0.37).sin() + k as f64 * 0.1).collect();
        let y = filtfilt(&b, &a, &x);
        let r = [
            (0, 0.0007627340372797498),
            (1, 0.4252409504223827),
            (7, 1.172086402957645),
            (20, 2.809568271249089),
            (38, 4.671701867712801),
            (39, 4.867059776966539),
        ];
        for (i, v) in r {
            assert!((y[i] - v).abs() <= 1e-14, "y[{i}] {} vs {v}", y[i]);
        }
    }

    #[test]
    fn interp_like_numpy() {
        let xp = [0.0, 1.0, 2.0];
        let fp = [0.0, 10.0, 30.0];
        assert_eq!(interp(-1.0, &xp, &fp), 0.0);
        assert_eq!(interp(1.0, &xp, &fp), 10.0);
        assert_eq!(interp(1.5, &xp, &fp), 20.0);
        assert_eq!(interp(2.0, &xp, &fp), 30.0);
        assert_eq!(interp(3.0, &xp, &fp), 30.0);
    }

    #[test]
    fn walking_searches_find_the_bisections_indices() {
        let xs: Vec<f64> = (0..50).map(|k| (k / 2) as f64 * 0.5).collect(); // repeated values too
        let (mut a, mut b) = (Walk::new(&xs), Walk::new(&xs));
        for q in (-20..300).map(|k| k as f64 * 0.05) {
            assert_eq!(a.upto(q), xs.partition_point(|&v| v <= q), "upto {q}");
            assert_eq!(b.before(q), xs.partition_point(|&v| v < q), "before {q}");
            assert_eq!(interp_at(q, &xs, &xs, xs.partition_point(|&v| v <= q)), interp(q, &xs, &xs));
        }
    }

    #[test]
    fn pairwise_sum_and_median() {
        let v: Vec<f64> = (0..1000).map(|k| 0.1 * k as f64).collect();
        assert!((sum(&v) - 49950.0).abs() < 1e-9);
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        assert!(median(&[]).is_nan());
    }
}
