//! Denavit–Hartenberg chains (standard convention, thesis ch. 6.1) and the ch. 6 leg
//! table.

use nalgebra::Matrix4;
use serde::{Deserialize, Serialize};

use crate::pose::Pose;
use crate::{Segments, math};

/// One DH row: A_i = Rz(θ_i + offset) Tz(d_i) Tx(a_i) Rx(α_i) (thesis ch. 6.1).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DhRow {
    /// Constant added to the joint variable θ_i, rad.
    pub theta_offset: f64,
    /// Offset d_i along z_{i−1}, m.
    pub d: f64,
    /// Length a_i along x_i, m.
    pub a: f64,
    /// Twist α_i about x_i, rad.
    pub alpha: f64,
}

impl DhRow {
    /// The homogeneous transform A_i(θ) of the thesis:
    /// [[Cθ, −SθCα, SθSα, aCθ], [Sθ, CθCα, −CθSα, aSθ], [0, Sα, Cα, d], [0, 0, 0, 1]].
    #[must_use]
    pub fn transform(&self, theta: f64) -> Pose {
        let (st, ct) = math::sin_cos(theta + self.theta_offset);
        let (sa, ca) = math::sin_cos(self.alpha);
        Pose::from_homogeneous(&Matrix4::new(
            ct,
            -st * ca,
            st * sa,
            self.a * ct,
            st,
            ct * ca,
            -ct * sa,
            self.a * st,
            0.0,
            sa,
            ca,
            self.d,
            0.0,
            0.0,
            0.0,
            1.0,
        ))
    }
}

/// A serial chain of `N` revolute DH joints.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DhChain<const N: usize> {
    /// The rows, base to tip.
    #[serde(with = "serde_rows")]
    pub rows: [DhRow; N],
}

impl<const N: usize> DhChain<N> {
    /// T_N^0 = A_1 A_2 … A_N (thesis ch. 6.1).
    #[must_use]
    pub fn forward(&self, theta: &[f64; N]) -> Pose {
        let mut t = Pose::IDENTITY;
        for (row, q) in self.rows.iter().zip(theta) {
            t = t.compose(&row.transform(*q));
        }
        t
    }

    /// Every intermediate frame T_i^0, i = 1…N.
    #[must_use]
    pub fn frames(&self, theta: &[f64; N]) -> [Pose; N] {
        let mut out = [Pose::IDENTITY; N];
        let mut t = Pose::IDENTITY;
        for ((row, q), f) in self.rows.iter().zip(theta).zip(out.iter_mut()) {
            t = t.compose(&row.transform(*q));
            *f = t;
        }
        out
    }
}

/// The 7-joint leg of the thesis's ch. 6 DH table, as printed:
/// d = (0, −l2, 0, 0, 0, 0, l8), a = (l1, 0, l3, l4, l5, l6, −l7),
/// α = (0, π/2, π/2, 0, 0, −π/2, −π/2). The table's own frame conventions (zero posture
/// along x₀) differ from poise's upright model, which uses the same lengths with the
/// meaning documented on [`Segments`]; this chain is kept to reproduce the thesis.
#[must_use]
pub fn thesis_leg(l: &Segments) -> DhChain<7> {
    use core::f64::consts::FRAC_PI_2;
    let row = |d, a, alpha| DhRow {
        theta_offset: 0.0,
        d,
        a,
        alpha,
    };
    DhChain {
        rows: [
            row(0.0, l.l1, 0.0),
            row(-l.l2, 0.0, FRAC_PI_2),
            row(0.0, l.l3, FRAC_PI_2),
            row(0.0, l.l4, 0.0),
            row(0.0, l.l5, 0.0),
            row(0.0, l.l6, -FRAC_PI_2),
            row(l.l8, -l.l7, -FRAC_PI_2),
        ],
    }
}

mod serde_rows {
    use super::DhRow;
    use serde::{Deserializer, Serialize, Serializer};

    pub(super) fn serialize<S: Serializer, const N: usize>(
        rows: &[DhRow; N],
        s: S,
    ) -> Result<S::Ok, S::Error> {
        rows.as_slice().serialize(s)
    }

    pub(super) fn deserialize<'de, D: Deserializer<'de>, const N: usize>(
        d: D,
    ) -> Result<[DhRow; N], D::Error> {
        struct V<const N: usize>;
        impl<'de, const N: usize> serde::de::Visitor<'de> for V<N> {
            type Value = [DhRow; N];
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                write!(f, "{N} DH rows")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<Self::Value, A::Error> {
                let zero = DhRow {
                    theta_offset: 0.0,
                    d: 0.0,
                    a: 0.0,
                    alpha: 0.0,
                };
                let mut out = [zero; N];
                for (i, slot) in out.iter_mut().enumerate() {
                    *slot = seq
                        .next_element()?
                        .ok_or_else(|| serde::de::Error::invalid_length(i, &self))?;
                }
                Ok(out)
            }
        }
        d.deserialize_tuple(N, V::<N>)
    }
}
