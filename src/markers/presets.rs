//! Marker-set presets: the names each common set gives each [`Role`].

use serde::{Deserialize, Serialize};

use super::Role;

/// A marker-set convention.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Preset {
    /// Vicon Plug-in Gait: LASI, RASI, LPSI, RPSI or SACR, LHEE, LTOE (no metatarsals).
    PlugInGait,
    /// ISB-style names of Schreiber & Moissenet 2019: L_IAS, L_IPS, L_FCC, L_FM1, L_FM2,
    /// L_FM5.
    Isb,
    /// HBM2 lower body (gaitalytics): LASIS, LPSIS, LHEE, LMT2, LMT5 (LTOE = MT2 alias).
    Hbm2,
    /// OpenSim example models: R.ASIS, R.PSIS, R.Heel, R.MT5, R.Toe (also `R_` forms).
    OpenSim,
    /// FULLBODY_2009 (opensim-core walking trials): LASI, LPSI, LCAL, LMT1, LMT2.
    FullBody2009,
    /// Every preset's names, tried in the order above.
    Any,
}

const fn side_names(
    left: bool,
    l: &'static [&'static str],
    r: &'static [&'static str],
) -> &'static [&'static str] {
    if left { l } else { r }
}

impl Preset {
    /// Every concrete preset (not [`Preset::Any`]).
    pub const CONCRETE: [Preset; 5] = [
        Preset::PlugInGait,
        Preset::Isb,
        Preset::Hbm2,
        Preset::OpenSim,
        Preset::FullBody2009,
    ];

    /// The names this preset gives `role`, in order of preference (matched
    /// case-insensitively, after stripping a `Subject:` prefix). Empty when the set has no
    /// such marker. [`Preset::Any`] returns nothing here: see [`crate::MarkerMap::resolve`].
    #[must_use]
    pub fn names(self, role: Role) -> &'static [&'static str] {
        use Role as R;
        let left = matches!(
            role,
            R::LeftAsis
                | R::LeftPsis
                | R::LeftHeel
                | R::LeftMt1
                | R::LeftMt2
                | R::LeftMt5
                | R::LeftToe
        );
        match self {
            Preset::PlugInGait => match role {
                R::LeftAsis | R::RightAsis => side_names(left, &["LASI"], &["RASI"]),
                R::LeftPsis | R::RightPsis => side_names(left, &["LPSI"], &["RPSI"]),
                R::Sacrum => &["SACR", "SACRUM"],
                R::LeftHeel | R::RightHeel => side_names(left, &["LHEE"], &["RHEE"]),
                R::LeftToe | R::RightToe => side_names(left, &["LTOE"], &["RTOE"]),
                _ => &[],
            },
            Preset::Isb => match role {
                R::LeftAsis | R::RightAsis => side_names(left, &["L_IAS"], &["R_IAS"]),
                R::LeftPsis | R::RightPsis => side_names(left, &["L_IPS"], &["R_IPS"]),
                R::Sacrum => &["SACR", "SJN_S", "MIPS"],
                R::LeftHeel | R::RightHeel => side_names(left, &["L_FCC"], &["R_FCC"]),
                R::LeftMt1 | R::RightMt1 => side_names(left, &["L_FM1"], &["R_FM1"]),
                R::LeftMt2 | R::RightMt2 => side_names(left, &["L_FM2"], &["R_FM2"]),
                R::LeftMt5 | R::RightMt5 => side_names(left, &["L_FM5"], &["R_FM5"]),
                R::LeftToe | R::RightToe => side_names(left, &["L_TOE"], &["R_TOE"]),
            },
            Preset::Hbm2 => match role {
                R::LeftAsis | R::RightAsis => {
                    side_names(left, &["LASIS", "LASI"], &["RASIS", "RASI"])
                }
                R::LeftPsis | R::RightPsis => {
                    side_names(left, &["LPSIS", "LPSI"], &["RPSIS", "RPSI"])
                }
                R::Sacrum => &["SACR"],
                R::LeftHeel | R::RightHeel => side_names(left, &["LHEE"], &["RHEE"]),
                R::LeftMt1 | R::RightMt1 => side_names(left, &["LMT1"], &["RMT1"]),
                R::LeftMt2 | R::RightMt2 => side_names(left, &["LMT2"], &["RMT2"]),
                R::LeftMt5 | R::RightMt5 => side_names(left, &["LMT5"], &["RMT5"]),
                R::LeftToe | R::RightToe => side_names(left, &["LTOE"], &["RTOE"]),
            },
            Preset::OpenSim => match role {
                R::LeftAsis | R::RightAsis => {
                    side_names(left, &["L.ASIS", "L_ASIS"], &["R.ASIS", "R_ASIS"])
                }
                R::LeftPsis | R::RightPsis => {
                    side_names(left, &["L.PSIS", "L_PSIS"], &["R.PSIS", "R_PSIS"])
                }
                R::Sacrum => &["S2", "SACR", "Sacral"],
                R::LeftHeel | R::RightHeel => {
                    side_names(left, &["L.Heel", "L_Heel"], &["R.Heel", "R_Heel"])
                }
                R::LeftMt1 | R::RightMt1 => {
                    side_names(left, &["L.MT1", "L_MT1"], &["R.MT1", "R_MT1"])
                }
                R::LeftMt2 | R::RightMt2 => {
                    side_names(left, &["L.MT2", "L_MT2"], &["R.MT2", "R_MT2"])
                }
                R::LeftMt5 | R::RightMt5 => {
                    side_names(left, &["L.MT5", "L_MT5"], &["R.MT5", "R_MT5"])
                }
                R::LeftToe | R::RightToe => {
                    side_names(left, &["L.Toe", "L_Toe"], &["R.Toe", "R_Toe"])
                }
            },
            Preset::FullBody2009 => match role {
                R::LeftAsis | R::RightAsis => side_names(left, &["LASI"], &["RASI"]),
                R::LeftPsis | R::RightPsis => side_names(left, &["LPSI"], &["RPSI"]),
                R::Sacrum => &["SACR"],
                R::LeftHeel | R::RightHeel => {
                    side_names(left, &["LCAL", "LHEE"], &["RCAL", "RHEE"])
                }
                R::LeftMt1 | R::RightMt1 => side_names(left, &["LMT1"], &["RMT1"]),
                R::LeftMt2 | R::RightMt2 => side_names(left, &["LMT2"], &["RMT2"]),
                R::LeftMt5 | R::RightMt5 => side_names(left, &["LMT5"], &["RMT5"]),
                R::LeftToe | R::RightToe => side_names(left, &["LTOE"], &["RTOE"]),
            },
            Preset::Any => &[],
        }
    }
}

/// `label` matches `name`: ASCII case-insensitive, ignoring a `Subject:` prefix and
/// surrounding spaces.
pub(crate) fn label_matches(label: &str, name: &str) -> bool {
    let bare = match label.rfind(':') {
        Some(i) => label.get(i + 1..).unwrap_or(""),
        None => label,
    };
    bare.trim().eq_ignore_ascii_case(name)
}
