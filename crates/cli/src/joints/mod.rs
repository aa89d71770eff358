//! Joint space: `sensor_msgs/msg/JointState` → poise-ik forward kinematics → the
//! Assessor's sample, and the joint trajectories of `poise generate` (weighted IK).
//!
//! **Names.** A JointState must carry the twelve joints of [`JOINT_NAMES`] — the joint
//! names of poise-ik's URDF export (`left_hip_yaw`, `left_hip_roll`, `left_hip_pitch`,
//! `left_knee`, `left_ankle_pitch`, `left_ankle_roll` and the same for `right_`), in any
//! order, with extra joints ignored. Other names, signs or zeros go in the `[joints.names]`
//! table of the `--subject` TOML: `left_knee = "l_knee_joint"` or
//! `left_knee = { name = "l_knee_joint", sign = -1.0, offset = 0.0 }`
//! (poise angle = sign · log value + offset). A missing joint or a NaN angle gives an
//! invalid-input verdict whose note names the joint.
//!
//! **World frame.** A JointState has no floating-base pose, so the thesis's §8.3
//! floating-support model places the body: the support foot is the base, fixed in the
//! world. At the first sample the support foot stands flat, facing +x, its sole centre
//! at the origin (the left foot, unless the right would then be below it). While it
//! supports, its world pose does not change; when support passes to the other foot the
//! configuration is re-based (`poise_ik::FloatingState::rebase`): the new support foot's
//! world pose is its FK pose at the switch, so every frame is continuous.
//!
//! **Support.** JointState has no contact flags; gravity decides. Support passes to the
//! other foot when, with the support foot kept fixed, the other foot would sink below it
//! by more than [`JointSettings::switch_hysteresis`] (1 mm): that foot is the one standing,
//! so the model is re-based onto its pose of the last sample at which it was not below
//! the support foot. The support foot is in contact; the other is in contact when its
//! lowest sole point is at most [`JointSettings::contact_height`] (1 cm) above the
//! support foot's. A foot in contact pitched toes-up by more than
//! [`JointSettings::heel_toe_pitch`] is on its heel, toes-down on its toe.
//!
//! **CoM.** Whole-body (Winter's segment masses, the subject's height and mass) unless
//! `com = "cog"`; its velocity comes from `velocity[]` through the CoM Jacobian when every
//! joint has a finite rate, else the Assessor differentiates positions. Segment lengths
//! follow the subject's height (`poise_ik::Segments::from_height`) unless
//! `[joints.segments]` gives them.

mod fk;
mod input;
mod names;
mod settings;
pub mod walk;

pub use fk::{BodyFk, BodyModel, FootFk};
pub use input::{JointError, JointInput};
pub use names::{JOINT_NAMES, NameMap, URDF_JOINT_NAMES, biped_joints, urdf_values};
pub use settings::{ComModel, JointSettings, JointSettingsError, JointSource};
