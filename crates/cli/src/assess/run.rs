//! The MCAP visitor of `poise assess`: channels, decoding, grouping of per-marker topics,
//! force plates joined to the marker frame of the same log time.

use mcap::records::{Channel, MessageHeader, SchemaHeader};
use poise::MAX_PLATES;

use super::decode::{self, ChannelKind};
use super::engine::{Engine, Frame, Sink, plate};
use super::ids::ChannelMap;
use super::summary::Summary;
use crate::mcap_io::{SkippedChunk, Visitor};

/// One input channel.
#[derive(Clone, Debug)]
pub struct ChannelInfo {
    /// Topic.
    pub topic: String,
    /// Schema name.
    pub schema: String,
    /// What it carries.
    pub kind: ChannelKind,
}

/// The visitor: decodes, groups and hands samples to the [`Engine`].
pub struct Run<S: Sink> {
    schemas: ChannelMap<(String, String)>,
    /// Channels by id.
    pub channels: ChannelMap<ChannelInfo>,
    /// The engine.
    pub engine: Engine,
    /// The outputs.
    pub sink: S,
    /// What happened.
    pub summary: Summary,
    /// The sample channel being assessed (the first one that carried a sample).
    primary: Option<u16>,
    pending: Option<Frame>,
    /// Plates that arrived before the frame of their log time.
    early_plates: Option<(u64, [Option<poise::PlateSample>; MAX_PLATES])>,
    /// PointStamped grouping: marker label → column, frame being collected and its stamp.
    point_columns: ChannelMap<usize>,
    point_frame: Option<(u64, Frame)>,
    /// Why a PointStamped message logged before the next frame did not decode (that
    /// frame's note).
    point_note: Option<String>,
    /// Last message: (channel, log time), for the damage report.
    pub last: Option<(u16, u64)>,
    /// Take the subject from a `/subject` message (when none was given).
    pub subject_from_log: bool,
    /// The subject taken from the log.
    pub subject_used: Option<crate::import::SubjectInfo>,
    /// Progress callback (bytes read).
    pub on_progress: Option<Box<dyn FnMut(u64)>>,
}

impl<S: Sink> std::fmt::Debug for Run<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Run")
            .field("channels", &self.channels.len())
            .finish_non_exhaustive()
    }
}

impl<S: Sink> Run<S> {
    /// A new run.
    pub fn new(engine: Engine, mut sink: S) -> Self {
        sink.subject(&engine.settings().subject);
        Self {
            schemas: ChannelMap::default(),
            channels: ChannelMap::default(),
            engine,
            sink,
            summary: Summary::default(),
            primary: None,
            pending: None,
            early_plates: None,
            point_columns: ChannelMap::default(),
            point_frame: None,
            point_note: None,
            last: None,
            subject_from_log: true,
            subject_used: None,
            on_progress: None,
        }
    }

    /// Topic of a channel (for messages).
    #[must_use]
    pub fn topic(&self, channel: u16) -> &str {
        self.channels
            .get(&channel)
            .map_or("?", |c| c.topic.as_str())
    }

    fn flush_pending(&mut self) -> anyhow::Result<()> {
        if let Some(f) = self.pending.take() {
            self.engine.push_frame(f, &mut self.sink)?;
        }
        Ok(())
    }

    /// End of input: pending frames, the engine's delay line.
    ///
    /// # Errors
    /// A sink error.
    pub fn finish(&mut self) -> anyhow::Result<()> {
        // The frame before the last PointStamped stamp may still be pending: it goes
        // first, then the last stamp's frame (moving that in first would drop it).
        self.flush_pending()?;
        if let Some((_, f)) = self.point_frame.take() {
            self.pending = Some(f);
        }
        self.flush_pending()?;
        self.engine.finish(&mut self.sink)
    }

    fn new_frame(&mut self, log_ns: u64, t: f64, channel: u16, n: usize) -> Frame {
        let mut plates = [None; MAX_PLATES];
        if let Some((ns, p)) = self.early_plates.take()
            && ns == log_ns
        {
            plates = p;
        }
        Frame {
            log_ns,
            t,
            channel,
            markers: vec![[f64::NAN; 3]; n],
            plates,
            note: None,
        }
    }

    fn marker_json(&mut self, h: &MessageHeader, data: &[u8]) -> anyhow::Result<()> {
        let t = h.log_time as f64 * 1e-9;
        let frame = match decode::marker_frame(data) {
            Ok(m) => {
                if self.engine.labels.is_empty() {
                    self.engine
                        .set_labels(m.markers.iter().map(|p| p.name.to_string()).collect());
                }
                let mut f = self.new_frame(h.log_time, t, h.channel_id, self.engine.labels.len());
                let same_order = m.markers.len() == f.markers.len()
                    && m.markers
                        .iter()
                        .zip(&self.engine.labels)
                        .all(|(p, l)| p.name == l.as_str());
                for (i, p) in m.markers.iter().enumerate() {
                    let col = if same_order {
                        Some(i)
                    } else {
                        self.engine.labels.iter().position(|l| *l == p.name)
                    };
                    if let (Some(c), Some(pos)) = (col, p.position)
                        && let Some(slot) = f.markers.get_mut(c)
                    {
                        *slot = [pos.x, pos.y, pos.z];
                    }
                }
                f
            }
            Err(e) => {
                let mut f = self.new_frame(h.log_time, t, h.channel_id, self.engine.labels.len());
                f.note = Some(format!(
                    "undecodable: topic {} (poise.MarkerFrame): {e}",
                    self.topic(h.channel_id)
                ));
                f
            }
        };
        self.pending = Some(frame);
        Ok(())
    }

    fn point_stamped(&mut self, h: &MessageHeader, data: &[u8]) -> anyhow::Result<()> {
        let p = match crate::cdr::decode_point_stamped(data) {
            Ok(p) => p,
            Err(e) => {
                self.summary.undecodable_points += 1;
                self.undecodable_point(h, &e.to_string());
                return Ok(());
            }
        };
        if self.engine.labels.is_empty() {
            // The marker set: every PointStamped channel known now, in id order.
            let mut ids: Vec<(u16, String)> = self
                .channels
                .iter()
                .filter_map(|(id, c)| match &c.kind {
                    ChannelKind::PointStamped(l) => Some((*id, l.clone())),
                    _ => None,
                })
                .collect();
            ids.sort();
            self.point_columns = ids
                .iter()
                .enumerate()
                .map(|(i, (id, _))| (*id, i))
                .collect();
            self.engine
                .set_labels(ids.into_iter().map(|(_, l)| l).collect());
        }
        let Some(&col) = self.point_columns.get(&h.channel_id) else {
            // The marker set (the front end's columns) was fixed at the first frame: this
            // topic cannot join it. Say so once, by topic, and skip its messages.
            if let Some(c) = self.channels.get_mut(&h.channel_id) {
                c.kind = ChannelKind::Unsupported(format!(
                    "marker topic declared after the first PointStamped frame (its first \
                     message at log time {:.3} s): not one of the marker set's columns, its \
                     messages are skipped",
                    h.log_time as f64 * 1e-9
                ));
            }
            *self
                .summary
                .unsupported_messages
                .entry(h.channel_id)
                .or_insert(0) += 1;
            return Ok(());
        };
        if self
            .point_frame
            .as_ref()
            .is_some_and(|(stamp, _)| *stamp != p.stamp_ns)
            && let Some((_, f)) = self.point_frame.take()
        {
            self.flush_pending()?;
            self.pending = Some(f);
        }
        if self.point_frame.is_none() {
            let n = self.engine.labels.len();
            let mut f = self.new_frame(h.log_time, p.stamp_ns as f64 * 1e-9, h.channel_id, n);
            f.note = self.point_note.take();
            self.point_frame = Some((p.stamp_ns, f));
            self.summary.input_samples += 1;
        }
        if let Some((_, f)) = self.point_frame.as_mut()
            && let Some(slot) = f.markers.get_mut(col)
        {
            *slot = p.point;
        }
        Ok(())
    }

    /// An undecodable PointStamped message: its stamp is unknown, so it is taken as
    /// belonging to the frame being collected when logged at that frame's log time (or
    /// before), else to the next frame; that frame's verdict names the topic and the log
    /// time (its marker is missing from it).
    fn undecodable_point(&mut self, h: &MessageHeader, why: &str) {
        let note = format!(
            "undecodable: topic {} (geometry_msgs/msg/PointStamped) at log time {:.3} s: {why}",
            self.topic(h.channel_id),
            h.log_time as f64 * 1e-9
        );
        let slot = match self.point_frame.as_mut() {
            Some((_, f)) if h.log_time <= f.log_ns => &mut f.note,
            _ => &mut self.point_note,
        };
        // Several in one frame: the first one is named (the count is in the summary).
        if slot.is_none() {
            *slot = Some(note);
        }
    }

    fn force_plate(&mut self, h: &MessageHeader, data: &[u8]) {
        let Ok(fs) = decode::force(data) else {
            self.summary.undecodable_plates += 1;
            return;
        };
        let Some(i) = usize::try_from(fs.plate)
            .ok()
            .and_then(|p| p.checked_sub(1))
            .filter(|&i| i < MAX_PLATES)
        else {
            return;
        };
        // The PointStamped frame being collected, else the frame waiting for its plates,
        // else the next frame (plates logged before their markers).
        let collecting = self
            .point_frame
            .as_mut()
            .map(|(_, f)| f)
            .filter(|f| f.log_ns == h.log_time);
        let target = match collecting.or(self.pending.as_mut()) {
            Some(f) if f.log_ns == h.log_time => &mut f.plates,
            _ => {
                if self
                    .early_plates
                    .as_ref()
                    .is_none_or(|(ns, _)| *ns != h.log_time)
                {
                    self.early_plates = Some((h.log_time, [None; MAX_PLATES]));
                }
                match self.early_plates.as_mut() {
                    Some((_, p)) => p,
                    None => return,
                }
            }
        };
        if let Some(slot) = target.get_mut(i) {
            *slot = Some(plate(&fs));
        }
    }
}

impl<S: Sink> Visitor for Run<S> {
    fn schema(&mut self, header: &SchemaHeader, _data: &[u8]) {
        self.schemas
            .insert(header.id, (header.name.clone(), header.encoding.clone()));
    }

    fn channel(&mut self, ch: &Channel) {
        if self.channels.contains_key(&ch.id) {
            return;
        }
        let (name, enc) = self.schemas.get(&ch.schema_id).cloned().unwrap_or_default();
        let kind = decode::classify(&ch.topic, &name, &enc, &ch.message_encoding);
        self.sink.channel(ch.id, &ch.topic);
        self.channels.insert(
            ch.id,
            ChannelInfo {
                topic: ch.topic.clone(),
                schema: name,
                kind,
            },
        );
    }

    fn message(&mut self, h: &MessageHeader, data: &[u8]) -> anyhow::Result<()> {
        self.last = Some((h.channel_id, h.log_time));
        let Some(info) = self.channels.get(&h.channel_id) else {
            self.summary.orphan_messages += 1;
            return Ok(());
        };
        let kind = info.kind.without_text();
        if kind.is_sample() {
            let mine = *self.primary.get_or_insert(h.channel_id);
            let grouped = matches!(kind, ChannelKind::PointStamped(_))
                && matches!(
                    self.channels.get(&mine).map(|c| &c.kind),
                    Some(ChannelKind::PointStamped(_))
                );
            if mine != h.channel_id && !grouped {
                self.summary
                    .other_sample_messages
                    .entry(h.channel_id)
                    .and_modify(|n| *n += 1)
                    .or_insert(1);
                return Ok(());
            }
            // A frame waits for the plates logged at its time; a later message releases it.
            if self.pending.as_ref().is_some_and(|f| f.log_ns < h.log_time) && !grouped {
                self.flush_pending()?;
            }
        }
        match kind {
            ChannelKind::MarkerFrameJson => self.marker_json(h, data)?,
            ChannelKind::BodyStateJson | ChannelKind::BodyStateCdr => {
                self.summary.input_samples += 1;
                let (state, note) = match decode::body_state(&kind, data) {
                    Ok(b) => (Some(b), None),
                    Err(e) => (
                        None,
                        Some(format!(
                            "undecodable: topic {} ({}): {e}",
                            self.topic(h.channel_id),
                            info_schema(&self.channels, h.channel_id)
                        )),
                    ),
                };
                self.engine.push_body(
                    h.log_time,
                    h.channel_id,
                    state.as_ref(),
                    note.as_deref(),
                    &mut self.sink,
                )?;
                return Ok(());
            }
            ChannelKind::JointState => {
                self.summary.input_samples += 1;
                let topic = self.topic(h.channel_id).to_owned();
                self.engine
                    .push_joints(h.log_time, h.channel_id, data, &topic, &mut self.sink)?;
                return Ok(());
            }
            ChannelKind::PointStamped(_) => self.point_stamped(h, data)?,
            ChannelKind::ForcePlate => self.force_plate(h, data),
            ChannelKind::GaitEvent => match decode::event(data) {
                Ok(e) => self.summary.file_event(&e),
                Err(_) => self.summary.undecodable_events += 1,
            },
            ChannelKind::Subject => {
                if self.subject_from_log
                    && self.summary.input_samples == 0
                    && let Ok(info) = serde_json::from_slice::<crate::import::SubjectInfo>(data)
                {
                    let rec = poise::SubjectRecord {
                        mass: info.mass,
                        height: info.height,
                        leg_length_left: info.leg_length,
                        leg_length_right: info.leg_length,
                        foot_length: None,
                    };
                    self.engine.set_subject(&rec)?;
                    self.sink.subject(&self.engine.settings().subject);
                    self.subject_used = Some(info);
                }
            }
            ChannelKind::Passive => {}
            ChannelKind::Unsupported(_) => {
                self.summary
                    .unsupported_messages
                    .entry(h.channel_id)
                    .and_modify(|n| *n += 1)
                    .or_insert(1);
            }
        }
        if matches!(kind, ChannelKind::MarkerFrameJson) {
            self.summary.input_samples += 1;
        }
        Ok(())
    }

    fn chunk_skipped(&mut self, skipped: &SkippedChunk) {
        self.summary.skipped_chunks.push(skipped.clone());
    }

    fn progress(&mut self, bytes: u64) {
        if let Some(f) = self.on_progress.as_mut() {
            f(bytes);
        }
    }
}

fn info_schema(channels: &ChannelMap<ChannelInfo>, id: u16) -> String {
    channels
        .get(&id)
        .map_or_else(String::new, |c| c.schema.clone())
}
