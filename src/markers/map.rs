//! Resolving names to roles once, reading role points per frame with substitutions.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::presets::label_matches;
use super::{Preset, ROLE_COUNT, Role};
use crate::Side;
use crate::error::SettingsError;

/// Which substitutions a frame (or a whole mapping) needed: a bitset, serialised as `u32`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Substitutions(pub u32);

impl Substitutions {
    /// The sacrum stood for both PSIS (eq. B.1 with SACR counted twice).
    pub const SACRUM_FOR_PSIS: u32 = 1 << 0;
    /// Left MT2 stood for the left MT1.
    pub const LEFT_MT2_FOR_MT1: u32 = 1 << 1;
    /// Left MT2 stood for the left MT5.
    pub const LEFT_MT2_FOR_MT5: u32 = 1 << 2;
    /// Left toe stood for the left MT2 (in the CoP, or as its forefoot point).
    pub const LEFT_TOE_FOR_MT2: u32 = 1 << 3;
    /// Left forefoot point taken from MT2 (toe missing).
    pub const LEFT_MT2_FOR_TOE: u32 = 1 << 4;
    /// Left forefoot point taken from the MT1/MT5 midpoint (toe and MT2 missing).
    pub const LEFT_MT_MID_FOR_TOE: u32 = 1 << 5;
    /// Right MT2 stood for the right MT1.
    pub const RIGHT_MT2_FOR_MT1: u32 = 1 << 6;
    /// Right MT2 stood for the right MT5.
    pub const RIGHT_MT2_FOR_MT5: u32 = 1 << 7;
    /// Right toe stood for the right MT2.
    pub const RIGHT_TOE_FOR_MT2: u32 = 1 << 8;
    /// Right forefoot point taken from MT2.
    pub const RIGHT_MT2_FOR_TOE: u32 = 1 << 9;
    /// Right forefoot point taken from the MT1/MT5 midpoint.
    pub const RIGHT_MT_MID_FOR_TOE: u32 = 1 << 10;
    /// A foot's CoM/CoP input was given directly (no markers): not a substitution, a mark.
    pub const NONE: u32 = 0;

    /// `true` when no substitution was made.
    #[must_use]
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// `true` when `flag` (one of the constants) is set.
    #[must_use]
    pub const fn contains(self, flag: u32) -> bool {
        self.0 & flag == flag && flag != 0
    }

    fn side(side: Side, left: u32, right: u32) -> u32 {
        match side {
            Side::Left => left,
            Side::Right => right,
        }
    }
}

/// Which required roles a frame lacks (after substitutions): bit `Role::index()`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Missing(pub u32);

impl Missing {
    /// `true` when nothing required is missing.
    #[must_use]
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// `true` when `role` is missing.
    #[must_use]
    pub const fn contains(self, role: Role) -> bool {
        self.0 & (1 << role as u32) != 0
    }

    /// The first missing role (lowest index), for messages.
    #[must_use]
    pub fn first(self) -> Option<Role> {
        Role::ALL.into_iter().find(|r| self.contains(*r))
    }

    fn add(&mut self, role: Role) {
        self.0 |= 1 << role as u32;
    }
}

/// The pelvis points of eq. B.1 after substitution (m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PelvisPoints {
    /// Left ASIS.
    pub left_asis: Vector3<f64>,
    /// Right ASIS.
    pub right_asis: Vector3<f64>,
    /// Left PSIS (or the sacrum).
    pub left_psis: Vector3<f64>,
    /// Right PSIS (or the sacrum).
    pub right_psis: Vector3<f64>,
}

/// The foot points of eq. B.2 after substitution (m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FootPoints {
    /// Heel.
    pub heel: Vector3<f64>,
    /// 1st metatarsal head (or its substitute).
    pub mt1: Vector3<f64>,
    /// 5th metatarsal head (or its substitute).
    pub mt5: Vector3<f64>,
    /// The most distal forefoot point: toe, else MT2, else the MT1/MT5 midpoint.
    pub forefoot: Vector3<f64>,
}

/// One frame's role points. `None` where a required role is missing.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrameMarkers {
    /// Pelvis points, if all four (with substitutes) are present.
    pub pelvis: Option<PelvisPoints>,
    /// Left and right foot points (index [`crate::side_index`]).
    pub feet: [Option<FootPoints>; 2],
    /// Substitutions made in this frame.
    pub substitutions: Substitutions,
    /// Required roles missing in this frame.
    pub missing: Missing,
}

/// Role → column index of a marker frame. Fixed size, `Copy`, no heap.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct MarkerMap {
    columns: [Option<u16>; ROLE_COUNT],
}

fn find<'a, I>(names: &[&str], labels: I) -> Option<u16>
where
    I: IntoIterator<Item = &'a str> + Clone,
{
    for name in names {
        for (i, label) in labels.clone().into_iter().enumerate() {
            if label_matches(label, name) {
                return u16::try_from(i).ok();
            }
        }
    }
    None
}

impl MarkerMap {
    /// An empty mapping (every role unmapped): fill it with [`MarkerMap::set`].
    #[must_use]
    pub const fn empty() -> Self {
        Self {
            columns: [None; ROLE_COUNT],
        }
    }

    /// Maps every role to the first label (column) that `preset` names for it.
    /// [`Preset::Any`] takes, per role, the first concrete preset with a match.
    /// Set-up time only: O(roles × names × labels) string comparisons.
    #[must_use]
    pub fn resolve<'a, I>(preset: Preset, labels: I) -> Self
    where
        I: IntoIterator<Item = &'a str> + Clone,
    {
        let mut map = Self::empty();
        for role in Role::ALL {
            let col = if preset == Preset::Any {
                Preset::CONCRETE
                    .iter()
                    .find_map(|p| find(p.names(role), labels.clone()))
            } else {
                find(preset.names(role), labels.clone())
            };
            map.columns[role.index()] = col;
        }
        map
    }

    /// A user mapping: `role` is the column labelled `label` (if any label matches).
    /// Returns `false` (and leaves the role as it was) when no label matches.
    pub fn map_label<'a, I>(&mut self, role: Role, label: &str, labels: I) -> bool
    where
        I: IntoIterator<Item = &'a str> + Clone,
    {
        match find(&[label], labels) {
            Some(c) => {
                self.columns[role.index()] = Some(c);
                true
            }
            None => false,
        }
    }

    /// A user mapping by column index (`None` unmaps the role).
    pub fn set(&mut self, role: Role, column: Option<usize>) {
        self.columns[role.index()] = column.and_then(|c| u16::try_from(c).ok());
    }

    /// The column of `role`, if mapped.
    #[must_use]
    pub fn column(&self, role: Role) -> Option<usize> {
        self.columns[role.index()].map(usize::from)
    }

    /// Checks that every required role is mapped, directly or through a documented
    /// substitute, and returns the substitutions the mapping itself implies (roles that
    /// are absent from the marker set, so every frame will substitute them).
    ///
    /// # Errors
    /// [`SettingsError::MissingRole`] naming the first role with neither marker nor
    /// substitute.
    pub fn check(&self) -> Result<Substitutions, SettingsError> {
        let frame = [[0.0_f64; 3]; 1];
        // Read a virtual frame in which every mapped marker is present.
        let mut probe = Self::empty();
        for role in Role::ALL {
            if self.column(role).is_some() {
                probe.columns[role.index()] = Some(0);
            }
        }
        let fm = probe.read(&frame);
        match fm.missing.first() {
            Some(role) => Err(SettingsError::MissingRole(role.name())),
            None => Ok(fm.substitutions),
        }
    }

    fn point(&self, frame: &[[f64; 3]], role: Role) -> Option<Vector3<f64>> {
        let p = frame.get(self.column(role)?)?;
        let v = Vector3::new(p[0], p[1], p[2]);
        (v.iter().all(|x| x.is_finite())).then_some(v)
    }

    /// Reads one frame: columns as mapped, metres, any non-finite coordinate meaning
    /// "missing". Applies the substitutions of the module docs and reports them.
    #[must_use]
    pub fn read(&self, frame: &[[f64; 3]]) -> FrameMarkers {
        let mut subs = 0_u32;
        let mut missing = Missing::default();
        let la = self.point(frame, Role::LeftAsis);
        let ra = self.point(frame, Role::RightAsis);
        let sacrum = self.point(frame, Role::Sacrum);
        let (lp, rp) = match (
            self.point(frame, Role::LeftPsis),
            self.point(frame, Role::RightPsis),
        ) {
            (Some(l), Some(r)) => (Some(l), Some(r)),
            (l, r) => match sacrum {
                Some(s) => {
                    subs |= Substitutions::SACRUM_FOR_PSIS;
                    (Some(s), Some(s))
                }
                None => (l, r),
            },
        };
        for (p, role) in [
            (la, Role::LeftAsis),
            (ra, Role::RightAsis),
            (lp, Role::LeftPsis),
            (rp, Role::RightPsis),
        ] {
            if p.is_none() {
                missing.add(role);
            }
        }
        let pelvis = match (la, ra, lp, rp) {
            (Some(left_asis), Some(right_asis), Some(left_psis), Some(right_psis)) => {
                Some(PelvisPoints {
                    left_asis,
                    right_asis,
                    left_psis,
                    right_psis,
                })
            }
            _ => None,
        };
        let mut feet = [None, None];
        for (slot, side) in feet.iter_mut().zip([Side::Left, Side::Right]) {
            *slot = self.read_foot(frame, side, &mut subs, &mut missing);
        }
        FrameMarkers {
            pelvis,
            feet,
            substitutions: Substitutions(subs),
            missing,
        }
    }

    fn read_foot(
        &self,
        frame: &[[f64; 3]],
        side: Side,
        subs: &mut u32,
        missing: &mut Missing,
    ) -> Option<FootPoints> {
        let s = |l, r| Substitutions::side(side, l, r);
        let heel = self.point(frame, Role::heel(side));
        let toe = self.point(frame, Role::toe(side));
        let mt2_direct = self.point(frame, Role::mt2(side));
        let mut toe_for_mt2 = false;
        let mt2 = mt2_direct.or_else(|| {
            toe_for_mt2 = toe.is_some();
            toe
        });
        let mut sub_mt = |p: Option<Vector3<f64>>, flag: u32| {
            p.or_else(|| {
                if mt2.is_some() {
                    *subs |= flag;
                    if toe_for_mt2 {
                        *subs |= s(
                            Substitutions::LEFT_TOE_FOR_MT2,
                            Substitutions::RIGHT_TOE_FOR_MT2,
                        );
                    }
                }
                mt2
            })
        };
        let mt1 = sub_mt(
            self.point(frame, Role::mt1(side)),
            s(
                Substitutions::LEFT_MT2_FOR_MT1,
                Substitutions::RIGHT_MT2_FOR_MT1,
            ),
        );
        let mt5 = sub_mt(
            self.point(frame, Role::mt5(side)),
            s(
                Substitutions::LEFT_MT2_FOR_MT5,
                Substitutions::RIGHT_MT2_FOR_MT5,
            ),
        );
        if heel.is_none() {
            missing.add(Role::heel(side));
        }
        if mt1.is_none() {
            missing.add(Role::mt1(side));
        }
        if mt5.is_none() {
            missing.add(Role::mt5(side));
        }
        let (heel, mt1, mt5) = (heel?, mt1?, mt5?);
        let forefoot = match (toe, mt2_direct) {
            (Some(t), _) => t,
            (None, Some(m)) => {
                *subs |= s(
                    Substitutions::LEFT_MT2_FOR_TOE,
                    Substitutions::RIGHT_MT2_FOR_TOE,
                );
                m
            }
            (None, None) => {
                *subs |= s(
                    Substitutions::LEFT_MT_MID_FOR_TOE,
                    Substitutions::RIGHT_MT_MID_FOR_TOE,
                );
                (mt1 + mt5) * 0.5
            }
        };
        Some(FootPoints {
            heel,
            mt1,
            mt5,
            forefoot,
        })
    }
}
