//! `docs/foxglove/sinsrot-layout.json`, the Foxglove layout shipped with the project, names
//! only topics, fields and frames that a fresh log has: every string of the layout that
//! starts with `/` is `<topic>` or `<topic>.<field path>` of a message of that topic, and
//! every `frame:<id>` and `followTf` a frame of `/tf` or the poses.

use serde_json::Value;
use sins_core::run;
use sins_core::scenario::Scenario;
use sins_mcap::{read_topics, McapSink};
use std::collections::BTreeSet;

/// Every string in `v`, with the object keys.
fn strings<'a>(v: &'a Value, out: &mut Vec<&'a str>) {
    match v {
        Value::String(s) => out.push(s),
        Value::Array(xs) => xs.iter().for_each(|x| strings(x, out)),
        Value::Object(m) => {
            for (k, x) in m {
                out.push(k);
                strings(x, out);
            }
        }
        _ => {}
    }
}

#[test]
fn every_topic_field_and_frame_the_layout_names_is_in_a_fresh_log() {
    let text = include_str!("../docs/foxglove/sinsrot-layout.json");
    let layout: Value = serde_json::from_str(text).expect("the layout is JSON");
    // 2 s of the static run: every channel, every field.
    let sc = Scenario::shipped("static").expect("static");
    let cfg = sc.to_sim_config();
    let dir = std::env::temp_dir().join(format!("sinsrot-layout-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch directory");
    let path = dir.join("run.mcap");
    let mut sink = McapSink::create(&path, &sc.to_toml(), &sc.name, false, false, &cfg.turntable)
        .expect("create");
    let mut short = cfg.clone();
    short.duration_s = 2.0;
    run(&short, 10.0, &mut sink).expect("no self-alignment to fail");
    sink.finish().expect("finish");
    let topics = read_topics(&path).expect("reads");
    let _ = std::fs::remove_dir_all(&dir);

    let mut frames: BTreeSet<String> = BTreeSet::new();
    for t in ["/tf"] {
        for (_, m) in &topics[t] {
            for x in m["transforms"].as_array().expect("transforms") {
                frames.insert(x["parent_frame_id"].as_str().expect("id").to_string());
                frames.insert(x["child_frame_id"].as_str().expect("id").to_string());
            }
        }
    }
    for t in ["/truth/pose", "/nav/pose"] {
        frames.insert(
            topics[t][0].1["child_frame_id"]
                .as_str()
                .expect("id")
                .to_string(),
        );
    }

    let mut all = Vec::new();
    strings(&layout["configById"], &mut all);
    let mut named = 0;
    for s in all {
        if let Some(frame) = s.strip_prefix("frame:") {
            assert!(
                frames.contains(frame),
                "frame `{frame}` is not in the log: {frames:?}"
            );
            named += 1;
        } else if s.starts_with('/') {
            let (topic, field) = s.split_once('.').unwrap_or((s, ""));
            let msgs = topics
                .get(topic)
                .unwrap_or_else(|| panic!("topic `{topic}` is not in the log"));
            let mut v = &msgs[0].1;
            for part in field.split('.').filter(|p| !p.is_empty()) {
                v = v
                    .get(part)
                    .unwrap_or_else(|| panic!("`{s}`: no field `{part}` in {v}"));
            }
            assert!(
                field.is_empty() || v.is_number(),
                "`{s}` is not a number: {v}"
            );
            named += 1;
        }
    }
    let follow = layout["configById"]["3D!table"]["followTf"]
        .as_str()
        .expect("the 3D panel follows a frame");
    assert!(frames.contains(follow), "{follow}");
    assert!(
        named > 20,
        "the layout names only {named} topics and frames"
    );
}
