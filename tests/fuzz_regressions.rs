//! Inputs on which the fuzz targets of `fuzz/` (see scripts/fuzz.sh) found a panic, an
//! abort or a run-away, through the same public functions the targets call. The MCAP inputs
//! are files under tests/data/fuzz/mcap_reader/ (scripts/fuzz.sh also seeds the fuzzer
//! with them); the motion definitions are written out here.

use sins_cli::commands::import_motion::import_motion_str;
use sins_cli::error::EXIT_USAGE;
use sins_core::scenario::Scenario;
use sins_mcap::{metadata_from_bytes, topics_from_bytes};
use std::path::Path;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/fuzz");

/// Every file of tests/data/fuzz/`target`, as (file name, bytes).
fn inputs(target: &str) -> Vec<(String, Vec<u8>)> {
    let dir = Path::new(DATA).join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("directory entry").path())
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let name = p
                .file_name()
                .expect("file name")
                .to_string_lossy()
                .into_owned();
            (name, std::fs::read(&p).expect("read"))
        })
        .collect()
}

/// Each file is a corrupt MCAP file that made mcap's readers allocate exabytes (a record in a
/// zstd chunk declaring 2^61 bytes), overflow (a record of an uncompressed chunk longer than
/// the chunk, whole or cut off by the end of the file) or panic (an attachment shorter than
/// its header). Both readers must refuse each one as a usage error naming it.
#[test]
fn corrupt_mcap_files_are_usage_errors() {
    let files = inputs("mcap_reader");
    assert!(files.len() >= 4, "the crash inputs are missing: {files:?}");
    for (name, bytes) in &files {
        for e in [
            topics_from_bytes(bytes, name).map(|_| ()).expect_err(name),
            metadata_from_bytes(bytes, name)
                .map(|_| ())
                .expect_err(name),
        ] {
            assert_eq!(e.kind, sins_mcap::ErrorKind::Usage, "{name}: {}", e.message);
            assert!(e.message.contains(name.as_str()), "{}", e.message);
        }
    }
}

/// The byte readers read what sinsrot writes: the fuzz seeds (a 5 s static run with its
/// prediction, 1 Hz log, written as JSON by an earlier version and as protobuf by this one)
/// have their channels and their scenario, and the two the same instants.
#[test]
fn the_byte_readers_read_a_sinsrot_file() {
    let mut errors = Vec::new();
    // JSON and protobuf by earlier versions, and protobuf from the `.proto` files.
    for file in [
        "static-5s.mcap",
        "static-5s-protobuf.mcap",
        "static-5s-proto-files.mcap",
    ] {
        let path = format!(
            "{}/fuzz/corpus/mcap_reader/{file}",
            env!("CARGO_MANIFEST_DIR")
        );
        let bytes = std::fs::read(&path).expect("the fuzz seed");
        let topics = topics_from_bytes(&bytes, file).expect("topics");
        // 5 s at 1 Hz: the start and one sample a second.
        for topic in ["/errors", "/analytic"] {
            assert_eq!(topics.get(topic).map(Vec::len), Some(6), "{file} {topic}");
        }
        let meta = metadata_from_bytes(&bytes, file).expect("metadata");
        let name = meta.get("scenario").and_then(|m| m.get("name"));
        assert_eq!(name.map(String::as_str), Some("static"), "{file}");
        errors.push(topics["/errors"].clone());
    }
    // The same log instants and timestamps (the values may differ: the JSON seed is from
    // an earlier version of the simulation).
    for other in &errors[1..] {
        assert_eq!(errors[0].len(), other.len());
        for ((t, a), (u, b)) in errors[0].iter().zip(other) {
            assert_eq!(t, u);
            assert_eq!(a["timestamp"], b["timestamp"]);
        }
    }
}

/// gnss-ins-sim's header rows, then `rows` as command rows.
fn motion(rows: &[&str]) -> String {
    let mut s = String::from(
        "ini lat (deg),ini lon (deg),ini alt (m),ini vx_body (m/s),ini vy_body (m/s),\
         ini vz_body (m/s),ini yaw (deg),ini pitch (deg),ini roll (deg)\n\
         32,120,0,0,0,0,0,0,0\n\
         command type,yaw (deg),pitch (deg),roll (deg),vx_body (m/s),vy_body (m/s),\
         vz_body (m/s),command duration (s),GPS visibility\n",
    );
    for r in rows {
        s.push_str(r);
        s.push('\n');
    }
    s
}

/// A 4 kB motion definition could keep `import-motion` busy for minutes: each type 2-5 row
/// whose target gnss-ins-sim's controller never reaches (a yaw of 10^9 °) is emulated step by
/// step for its whole maximum time, 30 days = 2.6e8 steps, and only the finished scenario
/// was found too long. The file is now refused at the row where the total passes 30 days,
/// before the rows after it are emulated.
#[test]
fn a_motion_file_longer_than_the_longest_run_is_refused_at_its_row() {
    let mut rows = vec!["1,0,0,0,0,,,2592000,0", "1,0,0,0,0,,,1,0"];
    rows.extend(["2,1e9,0,0,0,,,2592000,0"; 15]);
    let e = import_motion_str(&motion(&rows), "long.csv").expect_err("31 days and more");
    assert_eq!(e.code, EXIT_USAGE);
    for part in ["long.csv: row 5:", "more than 2592000 s", "(0, 2592000] s"] {
        assert!(e.message.contains(part), "{part:?} not in: {}", e.message);
    }
}

/// The same limit cuts short a row that never completes: one with 10 s left of the 30 days
/// still runs its whole 10 s and makes a valid scenario of exactly 30 days; one allowed 20 s
/// is stopped 2 steps past the limit and refused.
#[test]
fn a_row_that_ends_within_the_longest_run_is_kept_and_one_past_it_is_refused() {
    let toml = import_motion_str(
        &motion(&["1,0,0,0,0,,,2591990,0", "2,1e6,0,0,0,,,10,0"]),
        "edge.csv",
    )
    .expect("exactly 30 days");
    let sc = Scenario::from_toml_str(&toml).expect("the output parses");
    assert_eq!(sc.duration_s, 2_592_000.0);
    assert_eq!(sc.segments.len(), 2);
    assert_eq!(sc.segments[1].duration_s, 10.0);

    let e = import_motion_str(
        &motion(&["1,0,0,0,0,,,2591990,0", "2,1e6,0,0,0,,,20,0"]),
        "edge.csv",
    )
    .expect_err("past 30 days");
    assert!(
        e.message.contains("edge.csv: row 5:") && e.message.contains("2592000.02 s"),
        "{}",
        e.message
    );
}

/// A crash input that is a sound log with a mangled descriptor set in a schema record: it
/// made prost-reflect panic (an index out of bounds while it built its error) when the
/// reader decoded with the file's own descriptors. The reader now decodes with this build's
/// descriptor set of the schema the channel names, so the file reads: every channel of a
/// logged run with its prediction, each with messages, and its metadata.
#[test]
fn a_log_with_a_mangled_descriptor_set_reads_through_the_known_schemas() {
    let name = "mangled-descriptor-set.mcap";
    let bytes = std::fs::read(format!("{DATA}/mcap_reader_readable/{name}")).expect("input");
    let topics = topics_from_bytes(&bytes, name).expect("reads");
    let mut names: Vec<&str> = topics.keys().map(String::as_str).collect();
    names.sort_unstable();
    assert_eq!(
        names,
        [
            "/analytic",
            "/errors",
            "/imu",
            "/nav/fix",
            "/nav/pose",
            "/truth/fix",
            "/truth/pose",
            "/turntable"
        ]
    );
    assert!(topics.values().all(|t| !t.is_empty()), "{topics:?}");
    metadata_from_bytes(&bytes, name).expect("metadata reads");
}
