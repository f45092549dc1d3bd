//! A log end to end: written by a real run, read back, checked against its schemas and the
//! samples the sink was given; the sink's failure paths; the schemas compiled from `proto/`.

use crate::channels::{protobuf_schema, ANALYTIC_TOPIC, PROTOBUF_ENCODING, TOPICS};
use crate::error::ErrorKind;
use crate::messages::{sim_time_ns, NS_PER_S, TO_DEG};
use crate::proto;
use crate::test_support::*;
use crate::{read_metadata, read_topics, tmp_path, McapSink};
use serde_json::Value;
use sha2::{Digest, Sha256};
use sins_core::analytic::{PredictionSample, PredictionSink};
use sins_core::angle_diff;
use sins_core::frames::Vec3;
use sins_core::run;
use sins_core::LocalEnu;
use sins_core::{Sample, SampleSink};
use sins_core::{N_QUANTITIES, QUANTITIES};
use std::collections::BTreeMap;
use std::fs;

#[test]
fn a_real_run_round_trips() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("run.mcap");
    let samples = write_run(&path);
    let cfg = config();
    let e = "protobuf";

    // Complete file under its final name, no temporary left.
    assert!(path.is_file());
    assert!(!tmp_path(&path).exists());
    let n = expected_samples(&cfg);
    assert_eq!(samples.len(), n);
    assert_eq!(n, 201, "20 s at 10 Hz, plus t = 0");

    // Channels: schema names and encodings, from the summary section.
    let bytes = fs::read(&path).expect("read back");
    let summary = mcap::Summary::read(&bytes)
        .expect("summary parses")
        .expect("has a summary");
    let mut schemas: BTreeMap<String, &str> = BTreeMap::new();
    for (topic, name) in TOPICS {
        let ch = summary
            .channels
            .values()
            .find(|c| c.topic == topic)
            .unwrap_or_else(|| panic!("no channel {topic}"));
        assert_eq!(ch.message_encoding, PROTOBUF_ENCODING, "{topic}");
        let sc = ch.schema.as_ref().expect("channel has a schema");
        assert_eq!(sc.name, name, "{topic}");
        assert_eq!(sc.encoding, PROTOBUF_ENCODING, "{topic}");
        let want = protobuf_schema(name).expect("a descriptor set");
        assert_eq!(&sc.data[..], want, "{topic}");
        schemas.insert(topic.into(), name);
    }
    assert_eq!(summary.channels.len(), TOPICS.len());
    let stats = summary.stats.as_ref().expect("statistics");
    // Every sample on each channel, but once a second (and at the end) on the
    // once-a-second ones: 201 samples, 21 of those (t = 0, 1, ..., 20 s).
    let ns = times_ns(&samples);
    let carried_by = |topic: &str| carried(topic, &ns);
    assert_eq!(carried_by("/tf").len(), 21);
    let want: usize = TOPICS.iter().map(|(t, _)| carried_by(t).len()).sum();
    assert_eq!(stats.message_count, want as u64);
    assert!(stats.chunk_count >= 1);
    assert!(summary
        .chunk_indexes
        .iter()
        .all(|c| c.compression == "zstd"));

    // Raw headers: publish time = log time = the sample's time in ns, sequence = sample.
    let mut per_topic: BTreeMap<String, Vec<(u64, u64, u32)>> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).expect("stream") {
        let m = m.expect("message");
        per_topic.entry(m.channel.topic.clone()).or_default().push((
            m.log_time,
            m.publish_time,
            m.sequence,
        ));
    }
    for (topic, hs) in &per_topic {
        let idx = carried_by(topic);
        assert_eq!(hs.len(), idx.len(), "{topic}");
        for (&(log, publish, seq), &i) in hs.iter().zip(&idx) {
            assert_eq!(log, publish, "{e} {topic}");
            assert_eq!(log, sim_time_ns(samples[i].truth.t), "{topic}");
            assert_eq!(seq as usize, i, "{topic}");
        }
    }

    let topics = read_topics(&path).expect("read_topics");
    assert_eq!(topics.len(), TOPICS.len());
    let origin = LocalEnu::new(&samples[0].truth.pos);
    for (topic, msgs) in &topics {
        let idx = carried_by(topic);
        assert_eq!(msgs.len(), idx.len(), "{topic}");
        let schema = schemas[topic];
        let mut last = -1.0;
        for ((t, v), &i) in msgs.iter().zip(&idx) {
            assert!(*t > last, "{topic}: times increase");
            last = *t;
            assert_fields_of(v, schema, topic);
            // `/tf` has its time in each of its transforms, every other message at the top.
            let stamped: Vec<&Value> = match v["transforms"].as_array() {
                Some(list) if topic == "/tf" => list.iter().collect(),
                _ => vec![v],
            };
            assert!(!stamped.is_empty(), "{topic}");
            for m in stamped {
                let ts = &m["timestamp"];
                let ns = ts["sec"].as_u64().expect("sec") * NS_PER_S
                    + ts["nsec"].as_u64().expect("nsec");
                assert_eq!(ns, sim_time_ns(samples[i].truth.t), "{topic} timestamp");
                assert_eq!(*t, ns as f64 * 1e-9, "{topic} log time");
            }
        }
    }

    // Contents against the samples the sink was given (`k`: the sample's message on a
    // once-a-second channel, if it has one).
    let fix_idx = carried_by("/truth/fix");
    for (i, s) in samples.iter().enumerate() {
        let k = fix_idx.iter().position(|&j| j == i);
        let e = &topics["/errors"][i].1;
        for (k, (q, u)) in QUANTITIES.iter().enumerate() {
            let got = num(e, &format!("{q}_err_{u}"));
            assert!(close(got, s.errors.values[k], 1e-15), "{q} at {i}");
        }
        for (topic, pos, euler) in [
            ("/truth/fix", s.truth.pos, s.truth.euler),
            ("/nav/fix", s.nav_pos, s.nav_euler),
        ] {
            let Some(k) = k else { continue };
            let f = &topics[topic][k].1;
            assert_eq!(f["frame_id"], "wgs84");
            assert!(close(num(f, "latitude"), pos.lat * TO_DEG, 1e-15));
            assert!(close(num(f, "longitude"), pos.lon * TO_DEG, 1e-15));
            assert!(close(num(f, "altitude"), pos.height, 1e-15));
            let h = num(f, "heading");
            assert!((0.0..2.0 * std::f64::consts::PI).contains(&h));
            assert!(angle_diff(h, euler.heading).abs() < 1e-12);
            // The all-zero covariance is left out: empty, of type UNKNOWN.
            assert!(f.get("position_covariance").is_none(), "{f}");
            assert_eq!(f["position_covariance_type"], 0);
        }
        if let Some(k) = k {
            assert!(close(
                num(&topics["/truth/fix"][k].1["velocity"], "x"),
                s.truth.v_n.x(),
                1e-15
            ));
        }
        for (topic, child, pos, euler) in [
            ("/truth/pose", "truth_body", s.truth.pos, s.truth.euler),
            ("/nav/pose", "nav_body", s.nav_pos, s.nav_euler),
        ] {
            let p = &topics[topic][i].1;
            assert_eq!(p["parent_frame_id"], "enu");
            assert_eq!(p["child_frame_id"], child);
            let tr = &p["translation"];
            let [east, north, up] = origin.enu_m(&pos);
            assert!((num(tr, "x") - east).abs() < 1e-9, "{topic} east");
            assert!((num(tr, "y") - north).abs() < 1e-9, "{topic} north");
            assert!((num(tr, "z") - up).abs() < 1e-9, "{topic} up");
            // The quaternion is C_b^n: it takes body axes into ENU.
            let r = &p["rotation"];
            let q = [num(r, "x"), num(r, "y"), num(r, "z"), num(r, "w")];
            assert_rotates_like(q, &euler, topic);
        }
        let tt = &topics["/turntable"][i].1;
        assert!(close(
            num(tt, "angle_deg"),
            s.table_angle_rad * TO_DEG,
            1e-15
        ));
        assert!(close(num(tt, "rate_dps"), s.table_rate_rps * TO_DEG, 1e-15));
        assert!(close(num(tt, "encoder_deg"), s.encoder_rad * TO_DEG, 1e-15));
        let imu = &topics["/imu"][i].1;
        for k in 0..3 {
            assert!(close(
                imu["delta_theta_rad"][k].as_f64().expect("number"),
                s.delta_theta[k],
                1e-15
            ));
            assert!(close(
                imu["delta_v_mps"][k].as_f64().expect("number"),
                s.delta_v[k],
                1e-15
            ));
        }
    }

    // The scenario's start: 20° N, pose at the origin of `enu`; the table turns.
    let first = &topics["/truth/fix"][0];
    assert_eq!(first.0, 0.0);
    assert!((num(&first.1, "latitude") - 20.0).abs() < 1e-12);
    let tr0 = &topics["/truth/pose"][0].1["translation"];
    assert_eq!(
        (num(tr0, "x"), num(tr0, "y"), num(tr0, "z")),
        (0.0, 0.0, 0.0)
    );
    assert!(num(&topics["/turntable"][n - 1].1, "rate_dps").abs() > 0.0);

    let md = read_metadata(&path).expect("read_metadata");
    assert_eq!(md["scenario"]["toml"], SCENARIO);
    assert_eq!(md["scenario"]["name"], cfg.name);
    assert_eq!(md["sinsrot"]["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(md["sinsrot"]["imu_full_rate"], "false");
    assert_eq!(md.len(), 2);
}

#[test]
fn an_analytic_run_has_the_prediction_beside_the_errors() {
    use sins_core::run_with_prediction;
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("analytic.mcap");
    let cfg = config();
    let mut sink = McapSink::create(&path, SCENARIO, &cfg.name, false, true, &config().turntable)
        .expect("create");
    // The run through the sink; the predicted samples replaced by synthetic ones (the
    // predictor may give zeros), with NaN and ∞ in one of them, which must be left out.
    let mut times = Vec::new();
    let mut given = Vec::new();
    {
        let sink = std::cell::RefCell::new(&mut sink);
        let mut run_side = |s: &Sample| {
            times.push(s.truth.t);
            sink.borrow_mut().sample(s);
        };
        let mut pred_side = |p: &PredictionSample| {
            let mut q = synthetic_prediction(p.t, given.len());
            if given.len() == 3 {
                q.mean[2] = f64::NAN;
                q.sigma[8] = f64::INFINITY;
            }
            given.push(q);
            sink.borrow_mut().prediction(&q);
        };
        run_with_prediction(&cfg, LOG_RATE_HZ, &mut run_side, &mut pred_side, &|| false)
            .expect("runs");
    }
    sink.finish().expect("finish");
    let n = expected_samples(&cfg);
    assert_eq!((times.len(), given.len()), (n, n));

    // The channel, its schema, after the others.
    let bytes = fs::read(&path).expect("read back");
    let summary = mcap::Summary::read(&bytes)
        .expect("summary")
        .expect("has one");
    assert_eq!(summary.channels.len(), TOPICS.len() + 1);
    let ch = summary
        .channels
        .values()
        .find(|c| c.topic == "/analytic")
        .expect("an /analytic channel");
    let sc = ch.schema.as_ref().expect("schema");
    assert_eq!(
        (
            sc.name.as_str(),
            sc.encoding.as_str(),
            ch.message_encoding.as_str()
        ),
        ("sinsrot.Analytic", PROTOBUF_ENCODING, PROTOBUF_ENCODING)
    );
    assert_eq!(&sc.data[..], proto::ANALYTIC_FDS);
    assert!(summary
        .channels
        .values()
        .all(|c| c.topic == "/analytic" || c.id < ch.id));

    // Same instants as /errors (log time and timestamp); every value as given.
    let topics = read_topics(&path).expect("read_topics");
    let errors = &topics["/errors"];
    let analytic = &topics["/analytic"];
    assert_eq!(analytic.len(), n);
    for (i, ((t, v), (te, e))) in analytic.iter().zip(errors).enumerate() {
        assert_eq!(t, te, "log time at {i}");
        assert_eq!(v["timestamp"], e["timestamp"], "timestamp at {i}");
        assert_eq!(*t, sim_time_ns(times[i]) as f64 * 1e-9);
        assert_fields_of(v, ANALYTIC_TOPIC.1, "/analytic");
        for (k, (q, u)) in QUANTITIES.iter().enumerate() {
            for (key, x) in [
                (format!("{q}_err_{u}"), given[i].mean[k]),
                (format!("{q}_err_{u}_sigma"), given[i].sigma[k]),
            ] {
                if x.is_finite() {
                    assert_eq!(num(v, &key).to_bits(), x.to_bits(), "{key} at {i}");
                } else {
                    assert!(v.get(&key).is_none(), "{key} at {i} is left out: {v}");
                }
            }
        }
    }
    assert_eq!(
        analytic[3].1.as_object().expect("object").len(),
        1 + 2 * N_QUANTITIES - 2
    );
    // Sequence numbers count the predicted samples.
    let seqs: Vec<u32> = mcap::MessageStream::new(&bytes)
        .expect("stream")
        .map(|m| m.expect("message"))
        .filter(|m| m.channel.topic == "/analytic")
        .map(|m| m.sequence)
        .collect();
    assert_eq!(seqs, (0..n as u32).collect::<Vec<_>>());
}

#[test]
fn a_prediction_for_a_log_without_the_channel_is_an_error_and_leaves_no_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("plain.mcap");
    let mut sink =
        McapSink::create(&path, SCENARIO, "p", false, false, &config().turntable).expect("create");
    sink.prediction(&synthetic_prediction(0.0, 0));
    let e = sink.finish().expect_err("refused");
    assert!(
        e.message.contains("/analytic") && e.message.contains("plain.mcap"),
        "{}",
        e.message
    );
    assert_eq!(fs::read_dir(dir.path()).expect("dir").count(), 0);
}

#[test]
fn dropping_an_unfinished_sink_leaves_no_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("partial.mcap");
    let cfg = config();
    {
        let mut sink =
            McapSink::create(&path, SCENARIO, &cfg.name, true, false, &config().turntable)
                .expect("create");
        assert!(
            tmp_path(&path).is_file(),
            "written under the temporary name"
        );
        assert!(!path.exists(), "the final name only once finished");
        run(&cfg, LOG_RATE_HZ, &mut sink).expect("no self-alignment to fail");
    }
    assert!(!tmp_path(&path).exists());
    assert!(!path.exists());
    assert_eq!(fs::read_dir(dir.path()).expect("dir").count(), 0);
}

#[test]
fn create_in_a_missing_directory_fails_naming_the_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("no/such/dir/run.mcap");
    let e = match McapSink::create(&path, SCENARIO, "x", false, false, &config().turntable) {
        Ok(_) => panic!("created in a missing directory"),
        Err(e) => e,
    };
    assert_eq!(e.kind, ErrorKind::Failure);
    assert!(e.message.contains("run.mcap"), "{}", e.message);
}

/// SHA-256 of Foxglove's published descriptor sets, as hex: those the Foxglove SDK writes
/// (foxglove-sdk `rust/foxglove/src/messages/data/LocationFix.bin`, `FrameTransform.bin`,
/// commit ca8a1ced73b2737d03e2e3f282b57359a1a4cb72; `FrameTransforms.bin` of the `foxglove`
/// crate 0.30.3), and of foxglove-sdk's `LICENSE`, hashed with `sha256sum`. The sets
/// build.rs compiles from the `.proto` files copied from the same commit must be these
/// bytes: Foxglove's panels recognise the schemas by name and content.
const FOXGLOVE_SHA256: [(&str, &str); 4] = [
    (
        "foxglove.LocationFix",
        "a4213392ac9030972d2a9d19df002349840ae37d60786a2fb5ae98336f6de0c5",
    ),
    (
        "foxglove.FrameTransform",
        "9fea4f3a750674751115b9c7c37f1928a1c6a5f768797fe1d570b162166b460c",
    ),
    (
        "foxglove.FrameTransforms",
        "3833358365a105d961c08f949dd1f1d11a79b944856e209fd1aa7bbfe3eecd84",
    ),
    (
        "LICENSE",
        "da11235665c17d4c1634072dae92b8ba1b38d6fdde2ccf19a6bbede33253f58d",
    ),
];

#[test]
fn the_foxglove_descriptor_sets_are_the_published_ones() {
    for (name, want) in FOXGLOVE_SHA256 {
        let bytes = match name {
            "LICENSE" => include_bytes!("../proto/foxglove/LICENSE"),
            _ => protobuf_schema(name).expect("a schema of the log"),
        };
        let got: String = Sha256::digest(bytes)
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        assert_eq!(got, want, "{name} differs from Foxglove's published file");
    }
}

#[test]
fn the_errors_and_analytic_protos_list_the_quantities_in_order() {
    // The `.proto` files are the schemas; sins-core names the quantities. They must agree,
    // name for name and in order, numbered from 2 after the timestamp.
    let mut errors = vec!["timestamp".to_string()];
    errors.extend(sins_core::field_names());
    assert_eq!(proto_fields("sinsrot.Errors"), numbered(&errors));
    let mut analytic = errors.clone();
    analytic.extend(sins_core::analytic::sigma_field_names());
    assert_eq!(proto_fields("sinsrot.Analytic"), numbered(&analytic));
    // Every quantity is a double (a NaN is written as it is).
    for name in ["sinsrot.Errors", "sinsrot.Analytic"] {
        let d = message_descriptor(name);
        for f in d.fields().skip(1) {
            assert_eq!(f.kind(), prost_reflect::Kind::Double, "{name}.{}", f.name());
            assert!(
                !f.supports_presence() && !f.is_list(),
                "{name}.{}",
                f.name()
            );
        }
    }
}

/// `names` with their field numbers 1, 2, ...
fn numbered(names: &[String]) -> Vec<(String, u32)> {
    names.iter().cloned().zip(1..).collect()
}

#[test]
fn every_schema_has_its_timestamp_and_a_descriptor_set_of_its_own() {
    for (topic, name) in TOPICS.into_iter().chain([ANALYTIC_TOPIC]) {
        let d = message_descriptor(name);
        // Every message has its time; `/tf`'s is in each of its transforms.
        let stamped = match name {
            "foxglove.FrameTransforms" => message_descriptor("foxglove.FrameTransform"),
            _ => d,
        };
        let ts = stamped.get_field_by_name("timestamp").expect("timestamp");
        assert_eq!(
            ts.kind().as_message().map(|m| m.full_name().to_string()),
            Some("google.protobuf.Timestamp".to_string()),
            "{topic}"
        );
    }
}

#[test]
fn a_sink_can_move_to_a_worker_thread() {
    // Sweeps run in parallel: each run's sink must be Send.
    fn send<T: Send>() {}
    send::<McapSink>();
}

#[test]
fn the_reader_refuses_mangled_logs_without_panicking() {
    use crate::{metadata_from_bytes, topics_from_bytes};
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("run.mcap");
    write_run(&path);
    let good = fs::read(&path).expect("read back");
    assert!(topics_from_bytes(&good, "run.mcap").is_ok());
    assert_eq!(
        metadata_from_bytes(&good, "run.mcap").expect("metadata")["scenario"]["toml"],
        SCENARIO
    );
    // Every cut is an incomplete file: the footer and summary are at the end.
    let n = good.len();
    let cuts = (0..n).step_by(257).chain(n.saturating_sub(32)..n);
    for cut in cuts {
        let e = topics_from_bytes(&good[..cut], "cut.mcap").expect_err("a truncated log");
        assert_eq!(e.kind, ErrorKind::Usage, "{}", e.message);
        assert!(e.message.contains("`cut.mcap`"), "{}", e.message);
        let _ = metadata_from_bytes(&good[..cut], "cut.mcap");
    }
    // Flipped bytes may or may not be noticed (zstd and JSON payloads have no checksum of
    // their own here); what matters is an answer, not a panic. Read through mcap's
    // MessageStream, about half of these flips in the first 8 KB (the first at byte 1111)
    // aborted the process: it allocated a corrupt record length of ~3e17 bytes.
    let dense = n.min(16 * 1024);
    for at in (0..dense).step_by(101).chain((dense..n).step_by(1009)) {
        let mut bad = good.clone();
        bad[at] ^= 0xA5;
        let _ = topics_from_bytes(&bad, "flipped.mcap");
        let _ = metadata_from_bytes(&bad, "flipped.mcap");
    }
    for bytes in [&b""[..], b"\x89MCAP0\r\n", b"not an mcap file"] {
        assert!(topics_from_bytes(bytes, "x").is_err());
        assert!(metadata_from_bytes(bytes, "x").is_err());
    }
}

/// Values proto3 and the reader treat specially come through as the JSON encoding of
/// earlier versions had them: NaN and ±∞ (written, read as left out of an object and
/// `null` in an array), −0.0 (left out by prost as +0.0 is, so it reads as 0), and a
/// prediction with NaN.
#[test]
fn special_values_read_back_as_the_json_encoding_had_them() {
    let cfg = config();
    let mut samples = Vec::new();
    run(&cfg, LOG_RATE_HZ, &mut |s: &Sample| samples.push(*s)).expect("no self-alignment to fail");
    samples[3].errors.values[0] = -0.0;
    samples[3].errors.values[1] = f64::NAN;
    samples[4].errors.values[2] = f64::INFINITY;
    samples[5].delta_theta[1] = f64::NAN;
    samples[5].delta_v[2] = -0.0;
    samples[6].table_rate_rps = f64::NEG_INFINITY;
    samples[7].nav_v_n = Vec3::new(-0.0, 0.0, f64::NAN);
    let dir = tempfile::tempdir().expect("tempdir");
    let mut topics = Vec::new();
    {
        let path = dir.path().join("special.mcap");
        let mut sink =
            McapSink::create(&path, SCENARIO, &cfg.name, false, true, &config().turntable)
                .expect("create");
        for (i, s) in samples.iter().enumerate() {
            sink.sample(s);
            let mut p = synthetic_prediction(s.truth.t, i);
            if i == 2 {
                p.mean[0] = f64::NAN;
                p.sigma[1] = -0.0;
            }
            sink.prediction(&p);
        }
        sink.finish().expect("finish");
        topics.push(read_topics(&path).expect("read back"));
    }
    let pb = &topics[0];
    assert_eq!(pb.len(), TOPICS.len() + 1);
    let ns = times_ns(&samples);
    for (topic, msgs) in pb {
        assert_eq!(msgs.len(), carried(topic, &ns).len(), "{topic}");
    }
    // The values put in came through as the JSON encoding carried them.
    let e3 = &pb["/errors"][3].1;
    // prost, like every proto3 writer that compares with the default, leaves −0.0 out as it
    // does +0.0: it reads back as 0 (a change named in docs/mcap.md).
    assert_eq!(e3["roll_err_deg"].as_f64(), Some(0.0));
    assert!(e3.get("pitch_err_deg").is_none(), "NaN is left out");
    assert!(
        pb["/errors"][4].1.get("heading_err_deg").is_none(),
        "∞ is left out"
    );
    assert!(
        pb["/imu"][5].1["delta_theta_rad"][1].is_null(),
        "NaN in an array is null"
    );
    assert!(pb["/turntable"][6].1.get("rate_dps").is_none());
    assert!(pb["/analytic"][2].1.get("roll_err_deg").is_none());
}

/// The container's own bookkeeping, read back through the `mcap` crate's indexed access:
/// every message index entry leads to a message of its channel at its log time, the chunk
/// indexes cover their chunks, the statistics count each channel, the metadata indexes
/// lead to the metadata and both CRCs are those of the bytes they cover.
#[test]
fn the_indexes_statistics_and_crcs_of_a_log_are_right() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("run.mcap");
    // Every IMU interval of 2 min at 50 Hz: 6001 samples, about 5 MB of records, 5 chunks.
    let cfg = sins_core::scenario::Scenario::from_toml_str(
        "duration_s = 120\n[turntable]\nschedule = \"continuous\"\n",
    )
    .expect("parses")
    .to_sim_config();
    let mut sink =
        McapSink::create(&path, SCENARIO, "x", true, false, &config().turntable).expect("create");
    run(&cfg, cfg.imu.rate_hz, &mut sink).expect("no self-alignment to fail");
    sink.finish().expect("finish");
    let bytes = fs::read(&path).expect("read");
    let summary = mcap::Summary::read(&bytes)
        .expect("summary")
        .expect("has one");
    assert!(
        summary.chunk_indexes.len() >= 3,
        "{} chunks",
        summary.chunk_indexes.len()
    );
    let stats = summary.stats.as_ref().expect("statistics");
    let mut counted = BTreeMap::new();
    let mut total = 0;
    for ci in &summary.chunk_indexes {
        assert_eq!(ci.compression, "zstd");
        // The chunk's messages per channel, in order, against its message indexes.
        let mut in_chunk: BTreeMap<u16, Vec<u64>> = BTreeMap::new();
        for m in summary.stream_chunk(&bytes, ci).expect("chunk") {
            let m = m.expect("message");
            assert!((ci.message_start_time..=ci.message_end_time).contains(&m.log_time));
            in_chunk.entry(m.channel.id).or_default().push(m.log_time);
        }
        let indexes = summary
            .read_message_indexes(&bytes, ci)
            .expect("message indexes");
        assert_eq!(
            indexes.len(),
            in_chunk.len(),
            "one index per channel in the chunk"
        );
        for (channel, entries) in &indexes {
            *counted.entry(channel.id).or_insert(0u64) += entries.len() as u64;
            let times: Vec<u64> = entries.iter().map(|e| e.log_time).collect();
            assert_eq!(times, in_chunk[&channel.id], "channel {}", channel.id);
            total += entries.len() as u64;
            // Each index's first and last offset lead to that message (a seek decompresses
            // the chunk: not for every entry).
            for entry in [&entries[0], &entries[entries.len() - 1]] {
                let m = summary
                    .seek_message(&bytes, ci, entry)
                    .expect("the message");
                assert_eq!((m.channel.id, m.log_time), (channel.id, entry.log_time));
            }
        }
    }
    assert_eq!(total, stats.message_count);
    assert_eq!(counted, stats.channel_message_counts);
    assert_eq!(stats.chunk_count as usize, summary.chunk_indexes.len());
    // 6001 samples on five channels, 121 + 1 on the three once-a-second ones.
    assert_eq!(stats.message_count, 5 * (cfg.steps() + 1) + 3 * 121);
    // Every message read in file order, with each chunk's CRC checked.
    let streamed = mcap::MessageStream::new(&bytes).expect("stream").count();
    assert_eq!(streamed as u64, stats.message_count);
    // Metadata through its index.
    assert_eq!(summary.metadata_indexes.len(), 2);
    for mi in &summary.metadata_indexes {
        let m = mcap::read::metadata(&bytes, mi).expect("metadata");
        assert_eq!(m.name, mi.name);
    }
    // Data end: the CRC of everything before it; footer: that of the summary through the
    // footer's offsets.
    let footer_at = bytes.len() - 8 - (1 + 8 + 20);
    let f = &bytes[footer_at..];
    assert_eq!(f[0], 0x02);
    let summary_start = u64::from_le_bytes(f[9..17].try_into().expect("8")) as usize;
    let summary_crc = u32::from_le_bytes(f[25..29].try_into().expect("4"));
    assert_eq!(
        crc32fast::hash(&bytes[summary_start..footer_at + 25]),
        summary_crc
    );
    let data_end = summary_start - (1 + 8 + 4);
    assert_eq!(bytes[data_end], 0x0F);
    let data_crc = u32::from_le_bytes(bytes[data_end + 9..data_end + 13].try_into().expect("4"));
    assert_eq!(crc32fast::hash(&bytes[..data_end]), data_crc);
}

/// The test run on a table with every angle of its geometry non-zero (degrees).
const TILTED: &str = "duration_s = 20\n[turntable]\nschedule = \"continuous\"\n\
tilt_gs_deg = [1.2, 1.3, 1.5]\ntilt_sf_deg = [0.4, -0.7, 0.9]\n\
fixed_to_body_deg = [2.0, -3.0, 5.0]\n";

/// A dual-axis table with every tilt of the chain non-zero (the outer bearing's too), turned
/// inner +180°, outer +180°, inner +180°, outer −180° in 5 s steps: both angles pass through
/// every quadrant within the 30 s.
const TILTED_DUAL: &str = "duration_s = 30\n[turntable]\nstructure = \"traditional\"\n\
tilt_gs_deg = [1.2, 1.3, 1.5]\ntilt_sf_deg = [0.4, -0.7, 0.9]\n\
fixed_to_body_deg = [2.0, -3.0, 5.0]\nouter_tilt_deg = [0.8, -0.6, 1.1]\n\
[[turntable.steps]]\naxis = \"inner\"\nangle_deg = 180\nduration_s = 5\ndwell_after_s = 1\n\
[[turntable.steps]]\naxis = \"outer\"\nangle_deg = 180\nduration_s = 5\ndwell_after_s = 1\n\
[[turntable.steps]]\naxis = \"inner\"\nangle_deg = 180\nduration_s = 5\n\
[[turntable.steps]]\naxis = \"outer\"\nangle_deg = -180\nduration_s = 5\n";

#[test]
fn tf_is_the_true_table_chain_with_each_rotation_c_child_parent() {
    // Entries of unit size, ε = 2⁻⁵²: building each link's matrix (sin/cos of ≤ 3 angles,
    // ≤ 3 products of 3×3 matrices, 3-term sums) is within 12ε of the exact rotation; the
    // quaternion of it (nalgebra's Shepperd extraction: one sqrt, one division) within 8ε;
    // the test's own rotation of a unit vector by it (`rotate`, two cross products) 8ε.
    // 28ε, rounded up to 64ε; the three links composed and compared with sins-core's C_g^b
    // (its cos θ·A + sin θ·B + D form, ≤ 12ε) three times that, 192ε. The wrong convention
    // (C_parent^child) differs by about 2 sin(tilt) ≈ 0.03 for these angles.
    tf_is_the_chain(TILTED, 64.0 * f64::EPSILON, 192.0 * f64::EPSILON);
}

#[test]
fn tf_of_a_dual_axis_table_is_the_gimbal_chain_with_the_outer_gimbal_between() {
    // The links as above, 64ε each (the outer one is C_ob^f · R_u(θ_o), a product of two
    // matrices built from sin/cos of ≤ 3 angles: within the same 12ε). Four links composed:
    // 4·64ε = 256ε; sins-core's C_g^b(θ_o, θ_i) is a sum of nine constant matrices, each a
    // product of seven 3×3 matrices (≤ 7·3ε = 21ε), weighted by products of two sines or
    // cosines (≤ 1, 2ε): ≤ 9·23ε = 207ε. 463ε, rounded up to 512ε. The wrong convention, or
    // the outer turn left out or put on the wrong side of a tilt, differs by ≥ 0.01.
    tf_is_the_chain(TILTED_DUAL, 64.0 * f64::EPSILON, 512.0 * f64::EPSILON);
}

/// Runs `toml` into a log and checks that `/tf` is the true table's chain
/// at every sample: each link C_child^parent within `link_tol`, and the links composed equal
/// to the C_g^b the IMU model senses with within `chain_tol`.
fn tf_is_the_chain(toml: &str, link_tol: f64, chain_tol: f64) {
    let sc = sins_core::scenario::Scenario::from_toml_str(toml).expect("scenario");
    let cfg = sc.to_sim_config();
    let table = &cfg.turntable;
    let g = table.geometry;
    let dual = table.is_dual();
    assert!(g.tilt_gs.iter().chain(&g.tilt_sf).all(|x| x.abs() > 1e-3));
    if dual {
        assert!(table.outer.tilt.iter().all(|x| x.abs() > 1e-3));
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("tilted.mcap");
    let samples = write_run_of(&path, toml, &cfg);
    let topics = read_topics(&path).expect("read");
    let tf = &topics["/tf"];
    let idx = carried("/tf", &times_ns(&samples));
    assert_eq!(tf.len(), idx.len());
    let mut last: Vec<Option<[f64; 4]>> = vec![None; 4];
    for (m, &i) in idx.iter().enumerate() {
        let s = &samples[i];
        let th = s.table_angle_rad;
        let tho = s.outer_angle_rad;
        // R_z(θ) = C_s^r, written out (active rotation about z by θ).
        let (sn, cs) = th.sin_cos();
        let rz = nalgebra::Matrix3::new(cs, -sn, 0.0, sn, cs, 0.0, 0.0, 0.0, 1.0);
        let want = if dual {
            // R_u(θ_o) about the outer axis u, written out: u u^T + cos (I − u u^T)
            // + sin [u×].
            let u = table.outer_axis.unit();
            let (so, co) = tho.sin_cos();
            let i3 = nalgebra::Matrix3::identity();
            let ru = u * u.transpose() * (1.0 - co) + i3 * co + u.cross_matrix() * so;
            vec![
                ("truth_body", "table_fixed", g.c_f_b().matrix()),
                ("table_fixed", "table_outer", table.outer.c_ob_f() * ru),
                ("table_outer", "table_rotating", g.c_r_f().matrix() * rz),
                ("table_rotating", "imu", g.c_g_s().matrix()),
            ]
        } else {
            vec![
                ("truth_body", "table_fixed", g.c_f_b().matrix()),
                ("table_fixed", "table_rotating", g.c_r_f().matrix() * rz),
                ("table_rotating", "imu", g.c_g_s().matrix()),
            ]
        };
        let list = tf[m].1["transforms"].as_array().expect("transforms");
        assert_eq!(list.len(), want.len(), "at {i}");
        let mut qs = Vec::new();
        for (k, ((parent, child, m), t)) in want.iter().zip(list).enumerate() {
            let at = format!("sample {i} link {k}");
            assert_eq!(t["parent_frame_id"], *parent, "{at}");
            assert_eq!(t["child_frame_id"], *child, "{at}");
            let tr = &t["translation"];
            assert_eq!((num(tr, "x"), num(tr, "y"), num(tr, "z")), (0.0, 0.0, 0.0));
            let r = &t["rotation"];
            let q = [num(r, "x"), num(r, "y"), num(r, "z"), num(r, "w")];
            let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!((n - 1.0).abs() < link_tol, "{at}: |q| = {n}");
            // q takes child coordinates into parent ones: column j of C_child^parent.
            for j in 0..3 {
                let mut e = [0.0; 3];
                e[j] = 1.0;
                let v = rotate(q, e);
                for row in 0..3 {
                    let d = (v[row] - m[(row, j)]).abs();
                    assert!(d < link_tol, "{at}: ({row}, {j}) off by {d:e}");
                }
            }
            // The sign is kept continuous from sample to sample.
            if let Some(p) = last[k] {
                assert!(
                    p.iter().zip(&q).map(|(a, b)| a * b).sum::<f64>() > 0.0,
                    "{at}"
                );
            }
            last[k] = Some(q);
            qs.push(q);
        }
        // The chain composed: body ← f (← o) ← s ← g is the C_g^b the IMU model senses
        // with (sins-core's own expressions of it, not the links above).
        let c_g_b = if dual {
            table.c_g_b(tho, th).matrix()
        } else {
            g.matrices().c_g_b(th).matrix()
        };
        for j in 0..3 {
            let mut e = [0.0; 3];
            e[j] = 1.0;
            let v = qs.iter().rev().fold(e, |v, q| rotate(*q, v));
            for row in 0..3 {
                let d = (v[row] - c_g_b[(row, j)]).abs();
                assert!(d < chain_tol, "sample {i} C_g^b ({row}, {j}) off by {d:e}");
            }
        }
        // The angles are the ones `/turntable` logs.
        let logged = &topics["/turntable"][i].1;
        assert!(close(num(logged, "angle_deg"), th * TO_DEG, 1e-15));
        assert!(close(num(logged, "outer_angle_deg"), tho * TO_DEG, 1e-15));
    }
    // The table turned through more than a right angle: the links were checked at
    // angles of every sign of sin and cos, not near θ = 0 only.
    let max = |f: fn(&Sample) -> f64| samples.iter().map(|s| f(s).abs()).fold(0.0, f64::max);
    assert!(max(|s| s.table_angle_rad) > 2.0);
    if dual {
        assert!(max(|s| s.outer_angle_rad) > 2.0);
    }
}

#[test]
fn reading_some_topics_keeps_exactly_their_messages() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("run.mcap");
    write_run(&path);
    let all = read_topics(&path).expect("all topics");
    let some =
        crate::read_topics_of(&path, &["/errors", "/tf", "/no-such-topic"]).expect("some topics");
    let mut names: Vec<&String> = some.keys().collect();
    names.sort();
    assert_eq!(names, ["/errors", "/tf"]);
    for t in ["/errors", "/tf"] {
        assert_eq!(some[t], all[t], "{t}");
    }
    assert!(all.len() > some.len());
    // A file that is not MCAP is refused as by read_topics.
    let text = dir.path().join("notes.txt");
    fs::write(&text, "not a log").expect("write");
    let e = crate::read_topics_of(&text, &["/errors"]).expect_err("not MCAP");
    assert_eq!(e.kind, ErrorKind::Usage);
}

/// The logs of a 5 s run (`duration_s = 5`, continuous rotation, `--analytic`) as the
/// version before the `.proto` files wrote them, protobuf and JSON (`tests/data/mcap/`).
const OLD_PROTOBUF_LOG: &[u8] = include_bytes!("../../../tests/data/mcap/v0.1.0-protobuf.mcap");
const OLD_JSON_LOG: &[u8] = include_bytes!("../../../tests/data/mcap/v0.1.0-json.mcap");

#[test]
fn a_log_reads_back_as_the_same_run_logged_by_the_previous_version() {
    // Compatibility: the same run, written now, reads back with the same topics, fields
    // and values (every double bit for bit) as the previous version's logs of it, in both
    // of its encodings, save the changes allowed: the all-zero position covariance is
    // left out, and the fixes and `/tf` are once a second.
    let old_meta = crate::metadata_from_bytes(OLD_PROTOBUF_LOG, "old").expect("metadata");
    let toml = &old_meta["scenario"]["toml"];
    let cfg = sins_core::scenario::Scenario::from_toml_str(toml)
        .expect("parses")
        .to_sim_config();
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("run.mcap");
    let mut sink =
        McapSink::create(&path, toml, &cfg.name, false, true, &cfg.turntable).expect("create");
    {
        let sink = std::cell::RefCell::new(&mut sink);
        let mut run_side = |s: &Sample| sink.borrow_mut().sample(s);
        let mut pred_side = |p: &PredictionSample| sink.borrow_mut().prediction(p);
        sins_core::run_with_prediction(&cfg, LOG_RATE_HZ, &mut run_side, &mut pred_side, &|| false)
            .expect("runs");
    }
    sink.finish().expect("finish");
    let new = read_topics(&path).expect("new log");
    let new_meta = read_metadata(&path).expect("new metadata");
    assert_eq!(new_meta["scenario"], old_meta["scenario"]);
    for (name, old) in [("protobuf", OLD_PROTOBUF_LOG), ("json", OLD_JSON_LOG)] {
        let mut old = crate::topics_from_bytes(old, name).expect("old log reads");
        for fix in ["/truth/fix", "/nav/fix"] {
            for (_, m) in old.get_mut(fix).expect("fix topic") {
                let cov = m
                    .as_object_mut()
                    .and_then(|o| o.shift_remove("position_covariance"))
                    .expect("the old log's covariance");
                assert_eq!(cov, Value::from(vec![0.0; 9]), "{name}");
            }
        }
        // The other allowed change: the once-a-second channels keep the messages of the
        // first sample of each second, of any after a 10° turn, and of the last one.
        let deg = |m: &Value, key: &str| m[key].as_f64().unwrap_or(0.0).to_radians();
        let ns: Vec<(u64, f64, f64)> = old["/errors"]
            .iter()
            .zip(&old["/turntable"])
            .map(|((t, _), (_, table))| {
                let ns = (t * 1e9).round() as u64;
                (ns, deg(table, "angle_deg"), deg(table, "outer_angle_deg"))
            })
            .collect();
        for topic in ["/truth/fix", "/nav/fix", "/tf"] {
            let keep = carried(topic, &ns);
            if let Some(msgs) = old.get_mut(topic) {
                assert_eq!(msgs.len(), ns.len(), "{name} {topic}");
                *msgs = keep.iter().map(|&i| msgs[i].clone()).collect();
            }
        }
        assert_eq!(
            new.keys().collect::<Vec<_>>(),
            old.keys().collect::<Vec<_>>(),
            "{name}"
        );
        for (topic, msgs) in &new {
            assert_eq!(msgs.len(), old[topic].len(), "{name} {topic}");
            for (i, ((t, a), (u, b))) in msgs.iter().zip(&old[topic]).enumerate() {
                assert_eq!(t.to_bits(), u.to_bits(), "{name} {topic}[{i}] time");
                assert_identical(a, b, &format!("{name} {topic}[{i}]"));
            }
        }
    }
}

/// A protobuf channel whose schema is not one of a sinsrot log's is refused, naming the
/// schema and the ones the reader reads: the reader decodes with this build's own
/// descriptor sets, never with the file's (a malformed set made prost-reflect panic).
#[test]
fn a_schema_the_reader_does_not_know_is_a_usage_error_naming_it() {
    let mut out = std::io::Cursor::new(Vec::new());
    {
        let mut w = mcap::Writer::new(&mut out).expect("writer");
        let schema = w
            .add_schema("other.Thing", PROTOBUF_ENCODING, b"\x0a\xff\xff")
            .expect("schema");
        let channel = w
            .add_channel(schema, "/thing", PROTOBUF_ENCODING, &Default::default())
            .expect("channel");
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: 0,
            log_time: 0,
            publish_time: 0,
        };
        w.write_to_known_channel(&header, b"\x08\x01")
            .expect("message");
        w.finish().expect("finish");
    }
    let e = crate::topics_from_bytes(out.get_ref(), "other.mcap").expect_err("unknown schema");
    assert_eq!(e.kind, ErrorKind::Usage);
    for part in ["other.mcap", "/thing", "other.Thing", "sinsrot.Errors"] {
        assert!(e.message.contains(part), "{part}: {}", e.message);
    }
}

/// A run that ends between two whole seconds still has its last instant on the
/// once-a-second channels: the tracks and the table's frames end where the run ends.
#[test]
fn the_once_a_second_channels_have_the_first_of_each_second_and_the_last_sample() {
    let mut samples = Vec::new();
    run(&config(), LOG_RATE_HZ, &mut |s: &Sample| samples.push(*s))
        .expect("no self-alignment to fail");
    samples.truncate(14); // t = 0, 0.1, ..., 1.3 s
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("short.mcap");
    let mut sink = McapSink::create(&path, SCENARIO, "short", false, false, &config().turntable)
        .expect("create");
    for s in &samples {
        sink.sample(s);
    }
    sink.finish().expect("finish");
    let topics = read_topics(&path).expect("read back");
    for (topic, _) in TOPICS {
        let times: Vec<f64> = topics[topic].iter().map(|(t, _)| *t).collect();
        if ["/truth/fix", "/nav/fix", "/tf"].contains(&topic) {
            assert_eq!(times.len(), 3, "{topic}: {times:?}");
            assert_eq!(times[0], 0.0, "{topic}");
            assert!((times[1] - 1.0).abs() < 1e-9, "{topic}: {times:?}");
            assert!((times[2] - 1.3).abs() < 1e-9, "{topic}: {times:?}");
        } else {
            assert_eq!(times.len(), 14, "{topic}");
        }
    }
    // The last sample's fix is that sample's, not the one of the second before.
    let last = &samples[13];
    let fix = &topics["/nav/fix"][2].1;
    assert!(close(
        num(fix, "latitude"),
        last.nav_pos.lat * TO_DEG,
        1e-15
    ));
}
