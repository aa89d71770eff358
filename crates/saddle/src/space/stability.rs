//! What [`SaddleSpace::evaluate`] and [`SaddleSpace::margins`] share: the frame, the
//! CoM and XCoM in SS and both margins (eq. 1, A.2–A.5, 9), per sample.
//!
//! Shaped for a stream of postures on an out-of-order CPU: everything is computed in
//! one straight block first (bad inputs only make NaN or ∞ on the way, never a panic),
//! then a single quick test vouches for the sample. Only a sample it cannot vouch for
//! (a bad one, or rarely a good one) pays for the documented checks, run in order on a
//! cold path — so the results and errors are exactly those of checking first.

use nalgebra::Vector2;

use super::{SaddleInput, SaddleSpace};
use crate::error::{Quantity, SaddleError, finite3, positive};
use crate::frame::SaddleFrame;
use crate::math;
use crate::potential::Side;
use crate::settings::XcomLength;
use crate::support::{BaseOfSupport, Margin, MarginForm};

/// Frame, CoM/XCoM in SS and both margins of one sample, in the form `M` (a full
/// [`Margin`], or the signed distance only).
pub(super) struct Stability<M = Margin> {
    pub(super) frame: SaddleFrame,
    pub(super) bos: BaseOfSupport,
    pub(super) c_ss: Vector2<f64>,
    pub(super) v_ss: Vector2<f64>,
    pub(super) side: Side,
    pub(super) xcom: Vector2<f64>,
    pub(super) x_ss: Vector2<f64>,
    pub(super) com_margin: M,
    pub(super) xcom_margin: M,
    /// 1/ω0 on the CoM's side (s).
    pub(super) inv_omega0: f64,
    /// The pendulum lengths l of the left and right side (m), for the checks.
    lengths: (f64, f64),
}

impl SaddleSpace {
    /// The shared per-sample core.
    ///
    /// # Errors
    /// In this order: CoM, velocity, frame ([`SaddleFrame::new`]'s order), pendulum
    /// length on the CoM's side, and a result out of range.
    #[inline(always)]
    pub(super) fn stability(&self, input: &SaddleInput) -> Result<Stability, SaddleError> {
        let s = self.unchecked(input);
        // Only a small verdict crosses from the cold path, so the hot path's results
        // stay in registers.
        if self.plainly_good(input, &s, 0.0) {
            return Ok(s);
        }
        match self.first_error(input) {
            None => Ok(s),
            Some(e) => Err(e),
        }
    }

    /// The arithmetic of [`SaddleSpace::stability`], without a check.
    #[inline(always)]
    pub(super) fn unchecked<M: MarginForm>(&self, input: &SaddleInput) -> Stability<M> {
        let (l_left, l_right) = match self.settings.xcom_length {
            XcomLength::SupportLeg => (input.h_left, input.h_right),
            XcomLength::ComHeight => (input.com.z, input.com.z),
            XcomLength::Fixed(l) => (l, l),
        };
        // 1/ω0 = sqrt(l/g) of both sides, ahead of knowing the CoM's side: the XCoM then
        // does not wait for a root after the CoM is in SS (one root after the side costs
        // `margins` ~10 ns on the Zen 1 we measure; two ahead cost nothing there).
        let inv_omega0_left = math::sqrt(l_left * self.inv_gravity);
        let inv_omega0_right = math::sqrt(l_right * self.inv_gravity);
        let frame = SaddleFrame::unchecked(input.left, input.right, input.h_left, input.h_right);
        let c_ss = frame.to_saddle(input.com.xy());
        let v_ss = frame.to_saddle_vector(input.com_velocity.xy());
        let side = Side::of_y_ss(c_ss.y);
        // `< 0` rather than the side's `≥ 0` (the same choice, NaN aside, which fails the
        // range test): a second select on the side's comparison would be a branch.
        let right = c_ss.y < 0.0;
        let inv_omega0 = if right {
            inv_omega0_right
        } else {
            inv_omega0_left
        };
        // XCoM = c + v/ω0 (Hof 2005); in SS directly, since eq. 1 is affine.
        let x_ss = c_ss + v_ss * inv_omega0;
        let bos = BaseOfSupport::new(&frame, self.settings.heel_to_cop);
        let legs = (input.left, input.right, input.h_left, input.h_right);
        let [com_margin, xcom_margin] = bos.margins_of_frame(&frame, legs, c_ss, x_ss);
        Stability {
            frame,
            bos,
            c_ss,
            v_ss,
            side,
            xcom: frame.to_task(x_ss),
            x_ss,
            com_margin,
            xcom_margin,
            inv_omega0,
            lengths: (l_left, l_right),
        }
    }

    /// A quick test that implies every documented check passes (no branch per check).
    /// It may say no to a good sample (when the sum below overflows): that sample then
    /// takes [`SaddleSpace::first_error`], which finds none.
    ///
    /// A sum is finite only if every term is. The terms: c_ss, x_ss and the XCoM in TS
    /// (the range check), D (finite CoPs far apart can overflow it to +∞, and then the
    /// axes d/D are 0, not NaN), the CoM height and vertical velocity, which nothing else
    /// reads, and `extra` (the mass, for `evaluate`). The other finiteness checks follow:
    /// a non-finite CoP, leg length, t or s0 makes the axes or s0 non-finite, and then
    /// c_ss (a unit-axis component times ±∞ is ±∞ or NaN); a non-finite horizontal CoM or
    /// velocity reaches c_ss or x_ss.
    /// Both sides' pendulum lengths are tested where the checks ask for the CoM's side
    /// only: they are the two leg lengths (tested anyway), or one and the same l. And
    /// D ≥ ε implies D > 0 (ε > 0 is validated).
    #[inline(always)]
    pub(super) fn plainly_good<M>(
        &self,
        input: &SaddleInput,
        s: &Stability<M>,
        extra: f64,
    ) -> bool {
        let (l_left, l_right) = s.lengths;
        // A shallow tree, not a serial chain: the sample's branch resolves when the sum
        // is ready, and nothing after it can retire before.
        let sum = ((s.c_ss.x + s.c_ss.y) + (s.x_ss.x + s.x_ss.y))
            + ((s.xcom.x + s.xcom.y) + (input.com.z + input.com_velocity.z))
            + (s.frame.cop_distance + extra);
        let shortest = min(min(input.h_left, input.h_right), min(l_left, l_right));
        sum.is_finite()
            & (shortest > 0.0)
            & (s.frame.cop_distance >= self.settings.feet_together_epsilon)
    }

    /// The first failing documented check, in order, on the cold path (bad samples
    /// only, and good ones [`SaddleSpace::plainly_good`] could not vouch for).
    #[cold]
    #[inline(never)]
    pub(super) fn first_error(&self, input: &SaddleInput) -> Option<SaddleError> {
        // The margins are not read here: the cheaper form.
        let s = self.unchecked::<f64>(input);
        let checks = || {
            finite3(&input.com, Quantity::ComPosition)?;
            finite3(&input.com_velocity, Quantity::ComVelocity)?;
            s.frame.check(
                input.left,
                input.right,
                input.h_left,
                input.h_right,
                self.settings.feet_together_epsilon,
            )?;
            let l = match s.side {
                Side::Left => s.lengths.0,
                Side::Right => s.lengths.1,
            };
            positive(l, Quantity::PendulumLength)?;
            let probe = (s.c_ss.x + s.c_ss.y) + (s.x_ss.x + s.x_ss.y) + (s.xcom.x + s.xcom.y);
            if probe.is_finite() {
                Ok(())
            } else {
                Err(SaddleError::OutOfRange(Quantity::ComPosition))
            }
        };
        checks().err()
    }
}

/// The smaller of two lengths (either, if equal; NaNs are caught by the finiteness sum).
#[inline(always)]
fn min(a: f64, b: f64) -> f64 {
    if a < b { a } else { b }
}
