//! Fixed-size matrix exponential, no_std: scaling and squaring with the diagonal (6, 6)
//! Padé approximant (Moler & Van Loan 2003, method 3).

use nalgebra::{Const, DimMin, SMatrix};

use crate::error::ZmpError;
use crate::math;

/// Padé (6, 6) coefficients c_k = c_{k−1} (q − k + 1) / (k (2q − k + 1)), q = 6.
const PADE6: [f64; 7] = [
    1.0,
    0.5,
    5.0 / 44.0,
    1.0 / 66.0,
    1.0 / 792.0,
    1.0 / 15840.0,
    1.0 / 665280.0,
];

/// e^A for a fixed-size square matrix. The matrix is scaled by 2^−s so that its 1-norm
/// is ≤ 1/2 (Padé error < 1e-16 there), then squared s times.
///
/// Errors: `NonFinite` for NaN/∞ entries or a result that overflows, `Singular` if the
/// Padé denominator cannot be inverted (does not happen for finite input).
pub fn expm<const D: usize>(a: &SMatrix<f64, D, D>) -> Result<SMatrix<f64, D, D>, ZmpError>
where
    Const<D>: DimMin<Const<D>, Output = Const<D>>,
{
    if !a.iter().all(|v| v.is_finite()) {
        return Err(ZmpError::NonFinite {
            what: "matrix exponent",
        });
    }
    let norm1 = a
        .column_iter()
        .map(|c| c.iter().map(|v| math::abs(*v)).sum::<f64>())
        .fold(0.0, f64::max);
    let s = if norm1 > 0.5 {
        (math::log2(norm1 / 0.5) as i32 + 1).clamp(0, 1000)
    } else {
        0
    };
    let scaled = a * math::ldexp(1.0, -s);
    let eye = SMatrix::<f64, D, D>::identity();
    let mut power = eye;
    let mut num = eye;
    let mut den = eye;
    for (k, c) in PADE6.iter().enumerate().skip(1) {
        power *= scaled;
        num += power * *c;
        den += power * if k % 2 == 0 { *c } else { -*c };
    }
    let mut x = den.lu().solve(&num).ok_or(ZmpError::Singular {
        what: "Pade denominator",
    })?;
    for _ in 0..s {
        x = x * x;
    }
    if x.iter().all(|v| v.is_finite()) {
        Ok(x)
    } else {
        Err(ZmpError::NonFinite {
            what: "matrix exponential (overflow)",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix2;

    #[test]
    fn rotation_generator_by_hand() {
        // e^{[[0, −θ], [θ, 0]]} = [[cos θ, −sin θ], [sin θ, cos θ]], θ = 2.5.
        let th = 2.5f64;
        let e = expm(&Matrix2::new(0.0, -th, th, 0.0)).unwrap();
        let want = Matrix2::new(th.cos(), -th.sin(), th.sin(), th.cos());
        assert!((e - want).norm() < 1e-13, "{e}");
    }

    #[test]
    fn jordan_block_and_large_norm() {
        // e^{[[λ, 1], [0, λ]] t} = e^{λt} [[1, t], [0, 1]].
        let (l, t) = (-3.0f64, 4.0f64);
        let e = expm(&(Matrix2::new(l, 1.0, 0.0, l) * t)).unwrap();
        let w = (l * t).exp();
        let want = Matrix2::new(w, w * t, 0.0, w);
        assert!(
            (e - want).norm() < 1e-14 * want.norm().max(1e-300) + 1e-18,
            "{e}"
        );
        assert!(expm(&Matrix2::new(f64::NAN, 0.0, 0.0, 0.0)).is_err());
        assert!(
            expm(&Matrix2::new(1e6, 0.0, 0.0, 0.0)).is_err(),
            "overflow is an error"
        );
    }
}
