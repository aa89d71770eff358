//! The messages poise reads and writes, with their JSON Schemas.
//!
//! All JSON messages follow Foxglove's conventions: a `timestamp` written as
//! `{sec, nsec}`, a `frame_id`, positions as `{x, y, z}` in metres in the task-space
//! frame (x forward, y left, z up). A marker that is missing is `null`, never a made-up
//! number: JSON has no NaN.

mod json_schemas;
mod types;

pub use json_schemas::{
    BODY_STATE_SCHEMA, EVENT_SCHEMA, FORCE_SCHEMA, MARKER_FRAME_SCHEMA, SUBJECT_SCHEMA,
    VERDICT_SCHEMA, all_schemas,
};
pub use types::{
    BodyState, FootState, ForceSample, GaitEventMsg, MarkerFrame, NamedPoint, Time, Vec3,
};

/// Schema name of a frame of named markers.
pub const MARKER_FRAME: &str = "poise.MarkerFrame";
/// Schema name of a body state (CoM, feet, contacts).
pub const BODY_STATE: &str = "poise.BodyState";
/// Schema name of a verdict.
pub const VERDICT: &str = "poise.Verdict";
/// Schema name of a gait event (heel strike, toe off, ...).
pub const GAIT_EVENT: &str = "poise.GaitEvent";
/// Schema name of one force-plate sample (force, moment, CoP).
pub const FORCE_SAMPLE: &str = "poise.ForcePlate";
/// Schema name of the subject parameters kept from an import.
pub const SUBJECT: &str = "poise.Subject";
/// Foxglove's scene update (3-D panel entities).
pub const SCENE_UPDATE: &str = "foxglove.SceneUpdate";

/// ROS 2 schema name of a stamped point (one topic per marker).
pub const ROS_POINT_STAMPED: &str = "geometry_msgs/msg/PointStamped";
/// ROS 2 schema name of joint states.
pub const ROS_JOINT_STATE: &str = "sensor_msgs/msg/JointState";
/// ROS 2 (CDR) form of [`BODY_STATE`], for robots that publish it from a ROS 2 node.
pub const ROS_BODY_STATE: &str = "poise/msg/BodyState";

/// The `ros2msg` text of [`ROS_BODY_STATE`], as written into MCAP schema records.
pub const ROS_BODY_STATE_MSG: &str = "\
# poise/msg/BodyState: centre of mass and feet of one instant, task-space frame, SI units.
std_msgs/Header header
geometry_msgs/Point com
geometry_msgs/Vector3 com_velocity
geometry_msgs/Point left_cop
geometry_msgs/Point right_cop
bool left_contact
bool right_contact
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
================================================================================
MSG: geometry_msgs/Point
float64 x
float64 y
float64 z
================================================================================
MSG: geometry_msgs/Vector3
float64 x
float64 y
float64 z
";

/// The `ros2msg` text of [`ROS_JOINT_STATE`] (ROS 2 `sensor_msgs/msg/JointState`).
pub const ROS_JOINT_STATE_MSG: &str = "\
std_msgs/Header header
string[] name
float64[] position
float64[] velocity
float64[] effort
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
";

/// The `ros2msg` text of [`ROS_POINT_STAMPED`].
pub const ROS_POINT_STAMPED_MSG: &str = "\
std_msgs/Header header
geometry_msgs/Point point
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
================================================================================
MSG: geometry_msgs/Point
float64 x
float64 y
float64 z
";
