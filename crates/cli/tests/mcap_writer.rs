//! poise's own MCAP writer against the `mcap` crate's readers: every message comes back
//! with the same bytes, times, channel, schema and sequence, linearly (with CRC checks)
//! and through the summary (chunk indexes, message indexes, statistics, metadata), for
//! every compression and for chunks from a few records to one.

use std::collections::BTreeMap;

use poise_cli::mcap_io::{Compression, McapWriter};

/// (channel index, log ns, data) of the messages written.
type Written = Vec<(usize, u64, Vec<u8>)>;

fn write_file(
    compression: Compression,
    level: u32,
    chunk_size: usize,
    n: u64,
) -> (Vec<u8>, Written) {
    let mut w = McapWriter::new(Vec::new(), compression, level, "test").expect("writer");
    w.set_chunk_size(chunk_size);
    let s1 = w
        .add_schema("poise.Verdict", "jsonschema", b"{}")
        .expect("schema");
    let s2 = w
        .add_schema("poise/msg/Verdict", "ros2msg", b"float64 t")
        .expect("schema");
    assert_eq!(
        w.add_schema("poise.Verdict", "jsonschema", b"{}")
            .expect("same"),
        s1
    );
    let channels = [
        w.add_channel(s1, "/a", "json").expect("channel"),
        w.add_channel(s2, "/b", "cdr").expect("channel"),
    ];
    assert_eq!(w.add_channel(s1, "/a", "json").expect("same"), channels[0]);
    let mut written = Vec::new();
    for i in 0..n {
        let c = usize::from(i % 3 == 0);
        // Sizes from 0 to a few KiB, contents that compress and that do not.
        let len = ((i * 7919) % 3000) as usize;
        let data: Vec<u8> = (0..len)
            .map(|k| ((k as u64 * (i + 1)) % 251) as u8)
            .collect();
        let t = 1_000_000 * i + 17;
        w.write(channels[c], t, t + 1, &data).expect("write");
        written.push((c, t, data));
        if i == n / 2 {
            w.metadata("middle", [("k", "v"), ("x", "y")].into_iter())
                .expect("metadata");
        }
    }
    // A channel added late, with no messages.
    w.add_channel(s2, "/late", "cdr").expect("late channel");
    (w.finish().expect("finish"), written)
}

fn check(compression: Compression, level: u32, chunk_size: usize, n: u64) {
    let (file, written) = write_file(compression, level, chunk_size, n);
    let topics = ["/a", "/b"];
    // Linear read, CRCs checked by the reader.
    let msgs: Vec<_> = mcap::MessageStream::new(&file)
        .expect("stream")
        .collect::<Result<_, _>>()
        .expect("every message reads");
    assert_eq!(msgs.len(), written.len());
    let mut seq: BTreeMap<&str, u32> = BTreeMap::new();
    for (m, (c, t, data)) in msgs.iter().zip(&written) {
        assert_eq!(m.channel.topic, topics[*c]);
        assert_eq!(m.log_time, *t);
        assert_eq!(m.publish_time, t + 1);
        assert_eq!(&*m.data, data.as_slice());
        let s = seq.entry(topics[*c]).or_default();
        *s += 1;
        assert_eq!(m.sequence, *s);
        let schema = m.channel.schema.as_ref().expect("schema");
        assert_eq!(
            schema.name,
            if *c == 0 {
                "poise.Verdict"
            } else {
                "poise/msg/Verdict"
            }
        );
    }
    // Indexed read.
    let summary = mcap::Summary::read(&file)
        .expect("summary")
        .expect("has a summary");
    let stats = summary.stats.as_ref().expect("statistics");
    assert_eq!(stats.message_count, n);
    assert_eq!(stats.schema_count, 2);
    assert_eq!(stats.channel_count, 3);
    assert_eq!(stats.metadata_count, u32::from(n > 0));
    assert_eq!(stats.chunk_count as usize, summary.chunk_indexes.len());
    assert_eq!(stats.message_start_time, written.first().map_or(0, |w| w.1));
    assert_eq!(stats.message_end_time, written.last().map_or(0, |w| w.1));
    let on_a = written.iter().filter(|w| w.0 == 0).count() as u64;
    assert_eq!(stats.channel_message_counts.values().sum::<u64>(), n);
    assert!(stats.channel_message_counts.values().any(|&c| c == on_a) || n == 0);
    assert_eq!(summary.channels.len(), 3);
    let mut from_chunks = Vec::new();
    let mut indexed = 0;
    for ci in &summary.chunk_indexes {
        assert_eq!(
            ci.compression,
            match compression {
                Compression::None => "",
                Compression::Lz4 => "lz4",
                Compression::Zstd => "zstd",
            }
        );
        for m in summary.stream_chunk(&file, ci).expect("chunk") {
            let m = m.expect("message");
            from_chunks.push((m.log_time, m.data.into_owned()));
        }
        if ci.message_index_offsets.is_empty() {
            continue;
        }
        for (_, entries) in summary.read_message_indexes(&file, ci).expect("indexes") {
            for e in entries {
                let m = summary.seek_message(&file, ci, &e).expect("seek");
                assert_eq!(m.log_time, e.log_time);
                indexed += 1;
            }
        }
    }
    assert_eq!(indexed, written.len());
    let want: Vec<_> = written.iter().map(|(_, t, d)| (*t, d.clone())).collect();
    assert_eq!(from_chunks, want);
    if n == 0 {
        assert!(summary.metadata_indexes.is_empty());
        return;
    }
    assert_eq!(summary.metadata_indexes.len(), 1);
    let meta = mcap::read::metadata(&file, &summary.metadata_indexes[0]).expect("metadata");
    assert_eq!(meta.name, "middle");
    assert_eq!(meta.metadata.get("x").map(String::as_str), Some("y"));
}

#[test]
fn every_compression_reads_back_with_the_mcap_crate() {
    for compression in [Compression::None, Compression::Lz4, Compression::Zstd] {
        for chunk_size in [1 << 10, 64 << 10, 1 << 20] {
            check(compression, 0, chunk_size, 400);
        }
    }
    check(Compression::Lz4, 9, 256 << 10, 300);
    check(Compression::Zstd, 1, 256 << 10, 300);
}

#[test]
fn an_empty_file_is_valid() {
    for compression in [Compression::None, Compression::Lz4, Compression::Zstd] {
        check(compression, 0, 1 << 20, 0);
    }
}

#[test]
fn unknown_channels_and_schemas_are_errors() {
    let mut w = McapWriter::new(Vec::new(), Compression::None, 0, "test").expect("writer");
    assert!(w.add_channel(7, "/x", "json").is_err());
    assert!(w.write(0, 0, 0, b"").is_err());
    assert!(w.write(3, 0, 0, b"").is_err());
}
