//! The result of one [`crate::Assessor::assess`] call: plain numbers and enums, `Copy`,
//! serde-serialisable, no heap. A value that could not be computed is NaN (see each
//! field); the class and reason say why.

use serde::{Deserialize, Serialize};

use crate::markers::{Missing, Role, Substitutions};
use crate::sample::SupportPhase;

/// The balance class of one sample (DESIGN §7).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum VerdictClass {
    /// XCoM inside the BoS by at least the marginal threshold and, where a ZMP/CoP is
    /// known, inside the support polygon.
    Stable,
    /// Inside, but closer to the border than the threshold (or the ZMP/CoP is outside
    /// the support polygon while the XCoM is inside the BoS).
    Marginal,
    /// XCoM outside the BoS, and one step recovers it. Normal in single support.
    StepRequired,
    /// No single step suffices.
    Unrecoverable,
    /// A required input is missing or not finite: see the reason.
    #[default]
    InvalidInput,
}

/// An input quantity, named in [`Reason::NotFinite`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Input {
    /// The time stamp.
    Time,
    /// The CoM position.
    ComPosition,
    /// The CoM velocity.
    ComVelocity,
    /// The CoM acceleration.
    ComAcceleration,
    /// The left extrapolated CoP.
    LeftCop,
    /// The right extrapolated CoP.
    RightCop,
    /// A measured CoP / force plate.
    MeasuredCop,
    /// A foot point (heel, metatarsal, toe).
    FootPoint,
}

/// Why a sample got its class.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Reason {
    /// Stable: the XCoM is inside the BoS by at least the threshold.
    #[default]
    XcomInside,
    /// Marginal: the XCoM is inside the BoS but nearer the border than the threshold.
    XcomNearBorder,
    /// Marginal: the XCoM is inside the BoS but the centre of pressure is outside the
    /// support polygon: the measured CoP when force plates give one, else the
    /// cart-table ZMP.
    ZmpOutsidePolygon,
    /// Step-required in single support: the step under way (eq. 7 landing) covers it.
    StepUnderWayCovers,
    /// Step-required: the step under way does not cover it (or none is under way), but
    /// one step within the limits does.
    StepNeeded,
    /// Unrecoverable: the required step is longer than the maximum step length.
    StepTooLong,
    /// Unrecoverable: the FPE finds no single step (eq. 27 unsatisfiable or α bound).
    NoSingleStep,
    /// Invalid: a required marker role is missing (the first one).
    MissingMarker(Role),
    /// Invalid: an input is NaN or infinite.
    NotFinite(Input),
    /// Invalid: the time did not increase since the previous sample.
    TimeNotIncreasing,
    /// Invalid: the two extrapolated CoPs are closer than the feet-together threshold;
    /// the saddle frame is undefined.
    FeetTogether,
    /// Invalid: no velocity given and none can be differentiated (first sample).
    NoVelocity,
    /// Invalid: a value is finite but outside what the models accept (e.g. the CoM
    /// below the ground, an absurd speed).
    OutOfRange(Input),
}

/// Everything one sample's assessment says. TS frame, SI units; NaN = not computed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// Time of the sample (s).
    pub t: f64,
    /// The class.
    pub class: VerdictClass,
    /// Why.
    pub reason: Reason,
    /// Support phase used.
    pub phase: SupportPhase,
    /// Saddle point s0 (m, TS), Tiseo 2018 eq. A.5 (vector form).
    pub saddle_point: [f64; 2],
    /// Heading λ of x_SS in TS (rad), eq. 1.
    pub saddle_heading: f64,
    /// Distance D between the extrapolated CoPs (m).
    pub cop_distance: f64,
    /// CoM in SS (m): x_SS, y_SS.
    pub com_ss: [f64; 2],
    /// CoM velocity in SS (m/s).
    pub com_velocity_ss: [f64; 2],
    /// XCoM = c + v/ω0 in TS (m), Hof 2005.
    pub xcom: [f64; 2],
    /// XCoM in SS (m).
    pub xcom_ss: [f64; 2],
    /// ω0 = sqrt(g/l) (1/s).
    pub omega0: f64,
    /// Potential energy U = M g h_CoM on the CoM's side (J), eq. 2–3; NaN out of reach.
    pub potential_energy: f64,
    /// Model CoM height h_CoM (m), eq. 3; NaN out of reach.
    pub model_com_height: f64,
    /// Signed distance of the CoM to the BoS border (m, + inside), eq. 9.
    pub com_margin: f64,
    /// Signed distance of the XCoM to the BoS border (m, + inside), eq. 9.
    pub xcom_margin: f64,
    /// Mediolateral MoS of each foot, Hof 2007 (m): s·(y_CoP − y_XCoM) with s = +1 left,
    /// −1 right (positive while the XCoM is medial of that foot's extrapolated CoP).
    pub mos_ml: [f64; 2],
    /// Cart-table ZMP p = c − (z_c/g)·c̈ (m, TS), Kajita; NaN without acceleration.
    pub zmp: [f64; 2],
    /// Signed distance of the cart-table ZMP to the support polygon (m, + inside).
    pub zmp_margin: f64,
    /// Measured CoP (m, TS) from plates or the sample; NaN if none.
    pub cop: [f64; 2],
    /// Signed distance of the measured CoP to the support polygon (m, + inside).
    pub cop_margin: f64,
    /// Capture point ξ = c + ċ/ω0 signed distance to the support polygon (m, + inside).
    pub capture_margin: f64,
    /// Step required by the FPE (or capture point): distance from the stance CoP to the
    /// required foot placement (m); NaN when none is needed or computable.
    pub step_length_required: f64,
    /// Where the step must land (m, TS); NaN when not computed.
    pub step_target: [f64; 2],
    /// Planned landing of the swing foot from eq. 7 (m, TS); NaN outside single support.
    pub swing_landing: [f64; 2],
    /// Whether eq. 7 was clamped (|Δy| → 0).
    pub swing_clamped: bool,
    /// XCoM margin to the BoS the swing foot's planned landing would make (m, + inside);
    /// ≥ 0 means the step under way covers the XCoM. NaN outside single support and
    /// while the XCoM is inside the current BoS (not needed then).
    pub landing_margin: f64,
    /// Marker substitutions behind this sample.
    pub substitutions: Substitutions,
    /// Missing roles (non-empty only for invalid-input).
    pub missing: Missing,
}

impl Verdict {
    /// A verdict with nothing computed: class invalid-input, `reason`, time `t`.
    #[must_use]
    pub const fn invalid(t: f64, reason: Reason) -> Self {
        const N: f64 = f64::NAN;
        Self {
            t,
            class: VerdictClass::InvalidInput,
            reason,
            phase: SupportPhase::Unknown,
            saddle_point: [N; 2],
            saddle_heading: N,
            cop_distance: N,
            com_ss: [N; 2],
            com_velocity_ss: [N; 2],
            xcom: [N; 2],
            xcom_ss: [N; 2],
            omega0: N,
            potential_energy: N,
            model_com_height: N,
            com_margin: N,
            xcom_margin: N,
            mos_ml: [N; 2],
            zmp: [N; 2],
            zmp_margin: N,
            cop: [N; 2],
            cop_margin: N,
            capture_margin: N,
            step_length_required: N,
            step_target: [N; 2],
            swing_landing: [N; 2],
            swing_clamped: false,
            landing_margin: N,
            substitutions: Substitutions(0),
            missing: Missing(0),
        }
    }
}
