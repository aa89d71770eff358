//! The scene update as ROS 2 CDR, `foxglove_msgs/msg/SceneUpdate` (what Foxglove's 3-D
//! panel and `mcap-ros2-support` decode), beside the CDR verdicts: the same entities as the
//! JSON form, in the field order of the `.msg` definitions, at a fraction of the cost.
//! Binary numbers need no formatting, and with a repeating number of points the messages
//! keep one length and one layout, which the record-aware LZ4 encoder matches word by word.

use super::{Entity, LinePrim, Pose, Rgba, SceneUpdate, SpherePrim};
use crate::cdr::{CdrError, CdrReader, CdrWriter};
use crate::schema::Time;

/// Schema name of the CDR scene.
pub const SCENE_UPDATE_CDR: &str = "foxglove_msgs/msg/SceneUpdate";

/// The `ros2msg` schema text of `foxglove_msgs/msg/SceneUpdate` with every type it uses
/// (Foxglove's definitions, comments left out; type names fully qualified).
pub const SCENE_UPDATE_ROS2MSG: &str = "\
foxglove_msgs/SceneEntityDeletion[] deletions
foxglove_msgs/SceneEntity[] entities
================================================================================
MSG: foxglove_msgs/SceneEntityDeletion
uint8 MATCHING_ID=0
uint8 ALL=1
builtin_interfaces/Time timestamp
uint8 type
string id
================================================================================
MSG: foxglove_msgs/SceneEntity
builtin_interfaces/Time timestamp
string frame_id
string id
builtin_interfaces/Duration lifetime
bool frame_locked
foxglove_msgs/KeyValuePair[] metadata
foxglove_msgs/ArrowPrimitive[] arrows
foxglove_msgs/CubePrimitive[] cubes
foxglove_msgs/SpherePrimitive[] spheres
foxglove_msgs/CylinderPrimitive[] cylinders
foxglove_msgs/LinePrimitive[] lines
foxglove_msgs/TriangleListPrimitive[] triangles
foxglove_msgs/TextPrimitive[] texts
foxglove_msgs/ModelPrimitive[] models
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
================================================================================
MSG: builtin_interfaces/Duration
int32 sec
uint32 nanosec
================================================================================
MSG: foxglove_msgs/KeyValuePair
string key
string value
================================================================================
MSG: foxglove_msgs/Color
float64 r
float64 g
float64 b
float64 a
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
================================================================================
MSG: geometry_msgs/Quaternion
float64 x 0
float64 y 0
float64 z 0
float64 w 1
================================================================================
MSG: geometry_msgs/Pose
geometry_msgs/Point position
geometry_msgs/Quaternion orientation
================================================================================
MSG: foxglove_msgs/ArrowPrimitive
geometry_msgs/Pose pose
float64 shaft_length
float64 shaft_diameter
float64 head_length
float64 head_diameter
foxglove_msgs/Color color
================================================================================
MSG: foxglove_msgs/CubePrimitive
geometry_msgs/Pose pose
geometry_msgs/Vector3 size
foxglove_msgs/Color color
================================================================================
MSG: foxglove_msgs/SpherePrimitive
geometry_msgs/Pose pose
geometry_msgs/Vector3 size
foxglove_msgs/Color color
================================================================================
MSG: foxglove_msgs/CylinderPrimitive
geometry_msgs/Pose pose
geometry_msgs/Vector3 size
float64 bottom_scale
float64 top_scale
foxglove_msgs/Color color
================================================================================
MSG: foxglove_msgs/LinePrimitive
uint8 LINE_STRIP=0
uint8 LINE_LOOP=1
uint8 LINE_LIST=2
uint8 type
geometry_msgs/Pose pose
float64 thickness
bool scale_invariant
geometry_msgs/Point[] points
foxglove_msgs/Color color
foxglove_msgs/Color[] colors
uint32[] indices
================================================================================
MSG: foxglove_msgs/TriangleListPrimitive
geometry_msgs/Pose pose
geometry_msgs/Point[] points
foxglove_msgs/Color color
foxglove_msgs/Color[] colors
uint32[] indices
================================================================================
MSG: foxglove_msgs/TextPrimitive
geometry_msgs/Pose pose
bool billboard
float64 font_size
bool scale_invariant
foxglove_msgs/Color color
string text
================================================================================
MSG: foxglove_msgs/ModelPrimitive
geometry_msgs/Pose pose
geometry_msgs/Vector3 scale
foxglove_msgs/Color color
bool override_color
string url
string media_type
uint8[] data
";

/// A sequence length (`u32`; poise's scenes hold a few dozen elements).
fn len(w: &mut CdrWriter, n: usize) {
    w.u32(u32::try_from(n).unwrap_or(u32::MAX));
}

fn time(w: &mut CdrWriter, t: Time) {
    w.i32(i32::try_from(t.sec).unwrap_or(i32::MAX)).u32(t.nsec);
}

fn pose(w: &mut CdrWriter, p: &Pose) {
    let (x, q) = (p.position, p.orientation);
    w.f64s(&[x.x, x.y, x.z, q.x, q.y, q.z, q.w]);
}

fn color(w: &mut CdrWriter, c: &Rgba) {
    w.f64s(&[c.r, c.g, c.b, c.a]);
}

/// Records, when recording, the offsets of the `n` 8-byte words just written.
fn mark(w: &CdrWriter, slots: &mut Option<&mut Vec<usize>>, n: usize) {
    if let Some(v) = slots.as_deref_mut() {
        let end = w.bytes().len();
        v.extend((0..n).map(|k| end - 8 * (n - k)));
    }
}

fn sphere(w: &mut CdrWriter, s: &SpherePrim, slots: &mut Option<&mut Vec<usize>>) {
    pose(w, &s.pose);
    // The centre: the pose's first three numbers, before its orientation's four.
    if let Some(v) = slots.as_deref_mut() {
        let end = w.bytes().len();
        v.extend([end - 56, end - 48, end - 40]);
    }
    w.f64s(&[s.size.x, s.size.y, s.size.z]);
    color(w, &s.color);
}

fn line(w: &mut CdrWriter, l: &LinePrim<'_>, slots: &mut Option<&mut Vec<usize>>) {
    w.u8(l.kind);
    pose(w, &l.pose);
    w.f64(l.thickness).bool(l.scale_invariant);
    len(w, l.points.len());
    for p in l.points {
        w.f64s(&[p.x, p.y, p.z]);
        mark(w, slots, 3);
    }
    color(w, &l.color);
    len(w, l.colors.len());
    len(w, l.indices.len());
}

fn entity(w: &mut CdrWriter, e: &Entity<'_>, slots: &mut Option<&mut Vec<usize>>) {
    time(w, e.timestamp);
    mark(w, slots, 1);
    w.string(e.frame_id).string(e.id);
    time(w, e.lifetime);
    w.bool(e.frame_locked);
    len(w, e.metadata.len());
    for kv in &e.metadata {
        w.string(kv.key).string(kv.value);
    }
    len(w, e.arrows.len());
    len(w, e.cubes.len());
    len(w, e.spheres.len());
    for s in e.spheres {
        sphere(w, s, slots);
    }
    len(w, e.cylinders.len());
    len(w, e.lines.len());
    for l in e.lines {
        line(w, l, slots);
    }
    len(w, e.triangles.len());
    len(w, e.texts.len());
    len(w, e.models.len());
}

/// Writes `u` as one CDR message into `w` (started afresh).
#[cfg(test)]
pub(super) fn update(u: &SceneUpdate<'_>, w: &mut CdrWriter) {
    update_recording(u, w, None);
}

/// [`update`], recording into `slots` the offsets of the words that change from scene
/// to scene (timestamps, sphere centres, line points), in message order: what
/// [`super::cdr_cache`] writes over.
pub(super) fn update_recording(
    u: &SceneUpdate<'_>,
    w: &mut CdrWriter,
    mut slots: Option<&mut Vec<usize>>,
) {
    w.start();
    len(w, u.deletions.len());
    len(w, u.entities.len());
    for e in &u.entities {
        entity(w, e, &mut slots);
    }
}

/// One entity of a decoded CDR scene: what `poise plot` and the tests read.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DecodedEntity {
    /// Entity id.
    pub id: String,
    /// Frame id.
    pub frame_id: String,
    /// Timestamp, ns.
    pub stamp_ns: u64,
    /// Metadata (key, value).
    pub metadata: Vec<(String, String)>,
    /// Sphere centres, m.
    pub spheres: Vec<[f64; 3]>,
    /// Each line's points, m.
    pub lines: Vec<Vec<[f64; 3]>>,
}

/// Decodes a CDR `foxglove_msgs/msg/SceneUpdate` with the primitives poise writes
/// (spheres, lines without per-point colours or indices).
///
/// # Errors
/// A message that does not decode, or a non-empty array of another primitive (arrows,
/// cubes, cylinders, triangles, texts, models, deletions, line colours or indices), named
/// as [`CdrError::BadLength`].
pub fn decode(msg: &[u8]) -> Result<Vec<DecodedEntity>, CdrError> {
    let mut r = CdrReader::new(msg)?;
    let none = |r: &mut CdrReader<'_>, field: &'static str| match r.u32(field)? {
        0 => Ok(()),
        _ => Err(CdrError::BadLength(field)),
    };
    let pose = |r: &mut CdrReader<'_>, field| -> Result<[f64; 3], CdrError> {
        let p = r.vec3(field)?;
        for _ in 0..4 {
            r.f64(field)?;
        }
        Ok(p)
    };
    none(&mut r, "deletions")?;
    let n = r.seq_len("entities", 4)?;
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let mut e = DecodedEntity {
            stamp_ns: r.stamp()?,
            frame_id: r.string("frame_id")?.to_owned(),
            id: r.string("id")?.to_owned(),
            ..DecodedEntity::default()
        };
        r.stamp()?; // lifetime
        r.bool("frame_locked")?;
        for _ in 0..r.seq_len("metadata", 8)? {
            let key = r.string("metadata.key")?.to_owned();
            e.metadata
                .push((key, r.string("metadata.value")?.to_owned()));
        }
        none(&mut r, "arrows")?;
        none(&mut r, "cubes")?;
        for _ in 0..r.seq_len("spheres", 14 * 8)? {
            e.spheres.push(pose(&mut r, "spheres.pose")?);
            r.vec3("spheres.size")?;
            for _ in 0..4 {
                r.f64("spheres.color")?;
            }
        }
        none(&mut r, "cylinders")?;
        for _ in 0..r.seq_len("lines", 8 * 8)? {
            r.bool("lines.type")?;
            pose(&mut r, "lines.pose")?;
            r.f64("lines.thickness")?;
            r.bool("lines.scale_invariant")?;
            let points = r.seq_len("lines.points", 24)?;
            let mut pts = Vec::with_capacity(points);
            for _ in 0..points {
                pts.push(r.vec3("lines.points")?);
            }
            e.lines.push(pts);
            for _ in 0..4 {
                r.f64("lines.color")?;
            }
            none(&mut r, "lines.colors")?;
            none(&mut r, "lines.indices")?;
        }
        none(&mut r, "triangles")?;
        none(&mut r, "texts")?;
        none(&mut r, "models")?;
        out.push(e);
    }
    Ok(out)
}
