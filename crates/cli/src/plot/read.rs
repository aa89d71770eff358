//! Reading a verdict log for the figure: the verdict fields per sample (CDR or JSON) and
//! the outlines of the Foxglove scene updates.

use std::path::Path;

use anyhow::{Context, bail};
use mcap::records::{Channel, MessageHeader, SchemaHeader};

use crate::assess::scene::DecodedEntity;
use crate::mcap_io::{SkippedChunk, Visitor, read_mcap};

/// The verdict fields a figure needs, one per sample.
#[derive(Clone, Debug, Default)]
pub struct Series {
    /// Log time, s.
    pub t: Vec<f64>,
    /// Class index (into [`crate::verdict::CLASSES`]).
    pub class: Vec<usize>,
    /// CoM (x, y), m.
    pub com: Vec<(f64, f64)>,
    /// XCoM (x, y), m.
    pub xcom: Vec<(f64, f64)>,
    /// Left and right extrapolated CoPs, m.
    pub feet: Vec<(f64, f64)>,
    /// XCoM margin, m.
    pub xcom_margin: Vec<f64>,
    /// CoM margin, m.
    pub com_margin: Vec<f64>,
    /// Cart-table ZMP (x, y), m (NaN without a CoM acceleration).
    pub zmp: Vec<(f64, f64)>,
    /// Measured (force-plate) CoP (x, y), m (NaN without plates).
    pub cop: Vec<(f64, f64)>,
    /// ZMP margin, m.
    pub zmp_margin: Vec<f64>,
    /// Measured-CoP margin, m.
    pub cop_margin: Vec<f64>,
    /// Scene outlines, in log-time order.
    pub outlines: Vec<Outlines>,
}

/// The outlines of one scene update (ground plane, m).
#[derive(Clone, Debug, Default)]
pub struct Outlines {
    /// Log time, s.
    pub t: f64,
    /// Class index of the verdict it shows.
    pub class: usize,
    /// BoS outline (closed), empty when none.
    pub bos: Vec<(f64, f64)>,
    /// Support polygon (closed), empty when none.
    pub support: Vec<(f64, f64)>,
}

/// The part of a `foxglove.SceneUpdate` the figure reads.
#[derive(serde::Deserialize)]
struct SceneMsg {
    entities: Vec<SceneEntity>,
}

#[derive(serde::Deserialize)]
struct SceneEntity {
    id: String,
    #[serde(default)]
    metadata: Vec<SceneKeyValue>,
    #[serde(default)]
    lines: Vec<SceneLine>,
}

#[derive(serde::Deserialize)]
struct SceneKeyValue {
    key: String,
    value: String,
}

#[derive(serde::Deserialize)]
struct SceneLine {
    points: Vec<ScenePoint>,
}

#[derive(serde::Deserialize)]
struct ScenePoint {
    x: f64,
    y: f64,
}

#[derive(Default)]
struct Collect {
    schemas: std::collections::HashMap<u16, String>,
    /// Verdict channels and their message encoding.
    verdict_channels: std::collections::HashMap<u16, String>,
    /// Scene channels: whether CDR (else JSON).
    scene_channels: std::collections::HashMap<u16, bool>,
    s: Series,
}

fn class_index(name: &str) -> usize {
    crate::verdict::CLASSES
        .iter()
        .position(|c| crate::verdict::class_name(*c) == name)
        .unwrap_or(4)
}

/// The outlines of a JSON scene update (`foxglove.SceneUpdate`).
fn scene_outlines(t: f64, data: &[u8]) -> Option<Outlines> {
    let msg: SceneMsg = serde_json::from_slice(data).ok()?;
    let entities: Vec<DecodedEntity> = msg
        .entities
        .into_iter()
        .map(|e| DecodedEntity {
            id: e.id,
            metadata: e
                .metadata
                .into_iter()
                .map(|kv| (kv.key, kv.value))
                .collect(),
            lines: e
                .lines
                .into_iter()
                .map(|l| l.points.into_iter().map(|p| [p.x, p.y, 0.0]).collect())
                .collect(),
            ..DecodedEntity::default()
        })
        .collect();
    Some(outlines_of(t, &entities))
}

/// [`scene_outlines`] of a CDR scene.
fn cdr_scene_outlines(t: f64, data: &[u8]) -> Option<Outlines> {
    let entities = crate::assess::scene::decode_cdr(data).ok()?;
    Some(outlines_of(t, &entities))
}

/// The BoS outline (with the class it is drawn in) and the support polygon among a
/// scene's entities, by their ids.
fn outlines_of(t: f64, entities: &[DecodedEntity]) -> Outlines {
    let mut o = Outlines {
        t,
        ..Outlines::default()
    };
    let points = |e: &DecodedEntity| {
        e.lines
            .iter()
            .flatten()
            .map(|p| (p[0], p[1]))
            .collect::<Vec<_>>()
    };
    for e in entities {
        match e.id.as_str() {
            crate::assess::scene::BOS_ENTITY => {
                o.bos = points(e);
                if let Some((_, class)) = e.metadata.iter().find(|(k, _)| k == "class") {
                    o.class = class_index(class);
                }
            }
            crate::assess::scene::SUPPORT_ENTITY => o.support = points(e),
            _ => {}
        }
    }
    o
}

fn nan(x: Option<f64>) -> f64 {
    x.unwrap_or(f64::NAN)
}

impl Visitor for Collect {
    fn schema(&mut self, h: &SchemaHeader, _: &[u8]) {
        self.schemas.insert(h.id, h.name.clone());
    }
    fn channel(&mut self, c: &Channel) {
        match self.schemas.get(&c.schema_id).map(String::as_str) {
            Some(name) if crate::verdict::is_verdict_schema(name) => {
                self.verdict_channels
                    .insert(c.id, c.message_encoding.clone());
            }
            Some(crate::schema::SCENE_UPDATE) if c.message_encoding == "json" => {
                self.scene_channels.insert(c.id, false);
            }
            Some(crate::assess::scene::SCENE_UPDATE_CDR) if c.message_encoding == "cdr" => {
                self.scene_channels.insert(c.id, true);
            }
            _ => {}
        }
    }
    fn message(&mut self, h: &MessageHeader, data: &[u8]) -> anyhow::Result<()> {
        let t = h.log_time as f64 * 1e-9;
        if let Some(&cdr) = self.scene_channels.get(&h.channel_id) {
            let outlines = if cdr {
                cdr_scene_outlines(t, data)
            } else {
                scene_outlines(t, data)
            };
            self.s.outlines.extend(outlines);
            return Ok(());
        }
        let Some(encoding) = self.verdict_channels.get(&h.channel_id) else {
            return Ok(());
        };
        let Ok(v) = crate::verdict::decode(encoding, data) else {
            return Ok(());
        };
        let s = &mut self.s;
        s.t.push(t);
        s.class.push(class_index(&v.class));
        s.com.push((nan(v.com[0]), nan(v.com[1])));
        s.xcom.push((nan(v.xcom[0]), nan(v.xcom[1])));
        s.zmp.push((nan(v.zmp[0]), nan(v.zmp[1])));
        s.cop.push((nan(v.cop[0]), nan(v.cop[1])));
        for f in v.feet_cop {
            s.feet.push((nan(f[0]), nan(f[1])));
        }
        s.xcom_margin.push(nan(v.xcom_margin));
        s.com_margin.push(nan(v.com_margin));
        s.zmp_margin.push(nan(v.zmp_margin));
        s.cop_margin.push(nan(v.cop_margin));
        Ok(())
    }
    fn chunk_skipped(&mut self, _: &SkippedChunk) {}
}

/// Reads the verdicts of a log.
///
/// # Errors
/// When the file cannot be read or holds no `poise.Verdict` messages.
pub fn read_series(path: &Path) -> anyhow::Result<Series> {
    let f = std::fs::File::open(path).with_context(|| format!("cannot open {}", path.display()))?;
    let mut c = Collect::default();
    read_mcap(f, &mut c)?;
    if c.s.t.is_empty() {
        bail!(
            "{}: no poise.Verdict messages (plot the output of `poise assess -o`)",
            path.display()
        );
    }
    Ok(c.s)
}
