//! The algebraic (Kasa) circle fit of a cluster of scan hits, in plain `f64` arithmetic.

/// The Kasa fit of `pts`: the circle `x^2 + y^2 + D x + E y + F = 0` minimising the algebraic
/// residual, as `(centre, radius)`; `None` for fewer than 3 points, (nearly) collinear points
/// or a non-positive `r^2`.
///
/// The points are centred on their mean first; the 3 x 3 normal equations are solved by
/// Gaussian elimination with partial pivoting (fixed order: the same numbers on every machine,
/// unlike a LAPACK least-squares solver whose kernel depends on the CPU).
pub(crate) fn fit_circle(pts: &[[f64; 2]]) -> Option<([f64; 2], f64)> {
    let n = pts.len();
    if n < 3 {
        return None;
    }
    let m = mean(pts);
    // Normal equations of [u v 1] [D E F]^T = -(u^2 + v^2).
    let mut a = [[0.0f64; 4]; 3];
    for p in pts {
        let (u, v) = (p[0] - m[0], p[1] - m[1]);
        let row = [u, v, 1.0];
        let b = -(u * u + v * v);
        for i in 0..3 {
            for j in 0..3 {
                a[i][j] += row[i] * row[j];
            }
            a[i][3] += row[i] * b;
        }
    }
    let scale = a[0][0] + a[1][1] + a[2][2];
    let sol = solve3(a, 1e-12 * scale)?;
    let (d, e, f) = (sol[0], sol[1], sol[2]);
    let r2 = 0.25 * (d * d + e * e) - f;
    if !(r2.is_finite() && r2 > 0.0) {
        return None;
    }
    Some(([m[0] - 0.5 * d, m[1] - 0.5 * e], r2.sqrt()))
}

/// The mean of `pts` (summed in order).
pub(crate) fn mean(pts: &[[f64; 2]]) -> [f64; 2] {
    let mut s = [0.0, 0.0];
    for p in pts {
        s[0] += p[0];
        s[1] += p[1];
    }
    let k = pts.len().max(1) as f64;
    [s[0] / k, s[1] / k]
}

/// Solve the augmented 3 x 4 system; `None` when a pivot is below `tiny`.
fn solve3(mut a: [[f64; 4]; 3], tiny: f64) -> Option<[f64; 3]> {
    for c in 0..3 {
        let mut piv = c;
        for r in c + 1..3 {
            if a[r][c].abs() > a[piv][c].abs() {
                piv = r;
            }
        }
        if a[piv][c].is_nan() || a[piv][c].abs() <= tiny {
            return None;
        }
        a.swap(c, piv);
        for r in c + 1..3 {
            let f = a[r][c] / a[c][c];
            let pivot_row = a[c];
            for (x, p) in a[r].iter_mut().zip(pivot_row.iter()).skip(c) {
                *x -= f * p;
            }
        }
    }
    let mut x = [0.0; 3];
    for c in (0..3).rev() {
        let mut s = a[c][3];
        for k in c + 1..3 {
            s -= a[c][k] * x[k];
        }
        x[c] = s / a[c][c];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fits_an_arc_of_a_known_circle() {
        // A quarter arc of the circle centred (2, -1), radius 0.5.
        let pts: Vec<[f64; 2]> = (0..10)
            .map(|k| {
                let a = 0.1 + 0.15 * k as f64;
                [2.0 + 0.5 * a.cos(), -1.0 + 0.5 * a.sin()]
            })
            .collect();
        let (c, r) = fit_circle(&pts).unwrap();
        assert!((c[0] - 2.0).abs() < 1e-9 && (c[1] + 1.0).abs() < 1e-9);
        assert!((r - 0.5).abs() < 1e-9);
    }

    #[test]
    fn collinear_points_have_no_circle() {
        let pts: Vec<[f64; 2]> = (0..6).map(|k| [k as f64, 2.0 * k as f64]).collect();
        assert!(fit_circle(&pts).is_none());
        assert!(fit_circle(&pts[..2]).is_none());
    }
}
