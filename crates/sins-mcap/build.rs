//! Compiles `proto/` with protox (pure Rust, no `protoc`), generates the prost message types
//! with prost-build, and writes one FileDescriptorSet per schema (the schema's file and every
//! file it imports, no source info) to `OUT_DIR/<package>.<Message>.fds`, which
//! `src/proto.rs` embeds and the writer puts in each channel's schema record.

use prost::Message as _;
use prost_types::{FileDescriptorProto, FileDescriptorSet};
use std::collections::HashMap;
use std::path::PathBuf;

/// The schemas a log's channels use: (proto file, full message name).
const SCHEMAS: [(&str, &str); 7] = [
    ("foxglove/LocationFix.proto", "foxglove.LocationFix"),
    ("foxglove/FrameTransform.proto", "foxglove.FrameTransform"),
    ("foxglove/FrameTransforms.proto", "foxglove.FrameTransforms"),
    ("sinsrot/Errors.proto", "sinsrot.Errors"),
    ("sinsrot/Turntable.proto", "sinsrot.Turntable"),
    ("sinsrot/ImuIncrements.proto", "sinsrot.ImuIncrements"),
    ("sinsrot/Analytic.proto", "sinsrot.Analytic"),
];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("cargo:rerun-if-changed=proto");
    let out = PathBuf::from(std::env::var("OUT_DIR")?);
    let files: Vec<&str> = SCHEMAS.iter().map(|(f, _)| *f).collect();
    let mut compiler = protox::Compiler::new(["proto"])?;
    // Source info gives the generated types their doc comments; the sets written below drop it.
    compiler.include_imports(true).include_source_info(true);
    compiler.open_files(files)?;
    let all = compiler.file_descriptor_set();

    // One set per schema: its file after those it imports, transitively (the order protoc
    // writes with --include_imports, and Foxglove publishes).
    let by_name: HashMap<&str, &FileDescriptorProto> =
        all.file.iter().map(|f| (f.name(), f)).collect();
    for (file, message) in SCHEMAS {
        let mut set = FileDescriptorSet::default();
        add_with_imports(file, &by_name, &mut set)?;
        for f in &mut set.file {
            f.source_code_info = None;
        }
        std::fs::write(out.join(format!("{message}.fds")), set.encode_to_vec())?;
    }

    // `google.protobuf.Timestamp` is prost-types' (prost-build's default extern path).
    prost_build::Config::new().compile_fds(all)?;
    Ok(())
}

/// Appends `name`'s imports (depth first) and then `name` itself to `set`, each once.
fn add_with_imports(
    name: &str,
    by_name: &HashMap<&str, &FileDescriptorProto>,
    set: &mut FileDescriptorSet,
) -> Result<(), String> {
    if set.file.iter().any(|f| f.name() == name) {
        return Ok(());
    }
    let f = by_name
        .get(name)
        .ok_or_else(|| format!("`{name}` is not among the compiled files"))?;
    for dep in &f.dependency {
        add_with_imports(dep, by_name, set)?;
    }
    set.file.push((*f).clone());
    Ok(())
}
