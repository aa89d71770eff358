//! The scene update as JSON, written by hand: the bytes serde_json writes for the same
//! structs (checked in the tests), at a fraction of the cost, without allocating.

use super::{Entity, LinePrim, Pose, Rgba, SceneUpdate, SpherePrim, Xyz};
use crate::schema::Time;
use crate::verdict::json::Json;

/// Appends `u` to `out`.
pub(super) fn update(u: &SceneUpdate<'_>, out: &mut Vec<u8>) {
    let mut j = Json::new(out);
    j.raw(b"{\"deletions\":[],\"entities\":[");
    for (i, e) in u.entities.iter().enumerate() {
        if i > 0 {
            j.raw(b",");
        }
        entity(&mut j, e);
    }
    j.raw(b"]}");
}

fn time(j: &mut Json<'_>, t: Time) {
    j.raw(b"{\"sec\":");
    j.uint(t.sec);
    j.raw(b",\"nsec\":");
    j.uint(t.nsec);
    j.raw(b"}");
}

fn xyz(j: &mut Json<'_>, p: Xyz) {
    j.raw(b"{\"x\":");
    j.num(Some(p.x));
    j.raw(b",\"y\":");
    j.num(Some(p.y));
    j.raw(b",\"z\":");
    j.num(Some(p.z));
    j.raw(b"}");
}

fn pose(j: &mut Json<'_>, p: Pose) {
    j.raw(b"{\"position\":");
    xyz(j, p.position);
    j.raw(b",\"orientation\":{\"x\":");
    j.num(Some(p.orientation.x));
    j.raw(b",\"y\":");
    j.num(Some(p.orientation.y));
    j.raw(b",\"z\":");
    j.num(Some(p.orientation.z));
    j.raw(b",\"w\":");
    j.num(Some(p.orientation.w));
    j.raw(b"}}");
}

fn color(j: &mut Json<'_>, c: Rgba) {
    j.raw(b"{\"r\":");
    j.num(Some(c.r));
    j.raw(b",\"g\":");
    j.num(Some(c.g));
    j.raw(b",\"b\":");
    j.num(Some(c.b));
    j.raw(b",\"a\":");
    j.num(Some(c.a));
    j.raw(b"}");
}

fn sphere(j: &mut Json<'_>, s: &SpherePrim) {
    j.raw(b"{\"pose\":");
    pose(j, s.pose);
    j.raw(b",\"size\":");
    xyz(j, s.size);
    j.raw(b",\"color\":");
    color(j, s.color);
    j.raw(b"}");
}

fn line(j: &mut Json<'_>, l: &LinePrim<'_>) {
    j.raw(b"{\"type\":");
    j.uint(u32::from(l.kind));
    j.raw(b",\"pose\":");
    pose(j, l.pose);
    j.raw(b",\"thickness\":");
    j.num(Some(l.thickness));
    j.raw(if l.scale_invariant {
        b",\"scale_invariant\":true,\"points\":["
    } else {
        b",\"scale_invariant\":false,\"points\":["
    });
    for (i, p) in l.points.iter().enumerate() {
        if i > 0 {
            j.raw(b",");
        }
        xyz(j, *p);
    }
    j.raw(b"],\"color\":");
    color(j, l.color);
    j.raw(b",\"colors\":[],\"indices\":[]}");
}

fn entity(j: &mut Json<'_>, e: &Entity<'_>) {
    j.raw(b"{\"timestamp\":");
    time(j, e.timestamp);
    j.raw(b",\"frame_id\":");
    j.string(e.frame_id);
    j.raw(b",\"id\":");
    j.string(e.id);
    j.raw(b",\"lifetime\":");
    time(j, e.lifetime);
    j.raw(if e.frame_locked {
        b",\"frame_locked\":true,\"metadata\":["
    } else {
        b",\"frame_locked\":false,\"metadata\":["
    });
    for (i, kv) in e.metadata.iter().enumerate() {
        if i > 0 {
            j.raw(b",");
        }
        j.raw(b"{\"key\":");
        j.string(kv.key);
        j.raw(b",\"value\":");
        j.string(kv.value);
        j.raw(b"}");
    }
    j.raw(b"],\"arrows\":[],\"cubes\":[],\"cylinders\":[],\"triangles\":[],\"texts\":[],\"models\":[],\"spheres\":[");
    for (i, s) in e.spheres.iter().enumerate() {
        if i > 0 {
            j.raw(b",");
        }
        sphere(j, s);
    }
    j.raw(b"],\"lines\":[");
    for (i, l) in e.lines.iter().enumerate() {
        if i > 0 {
            j.raw(b",");
        }
        line(j, l);
    }
    j.raw(b"]}");
}
