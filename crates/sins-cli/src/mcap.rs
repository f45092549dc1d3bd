//! The run's MCAP log, from the `sins-mcap` crate (channels, messages, writer, reader), and
//! the `--mcap-encoding` flag's values.

pub use sins_mcap::*;

use crate::error::CliError;

/// The values of `--mcap-encoding`. Only protobuf is written: the JSON encoding would need a
/// second definition of every message (JSON schemas) beside the `.proto` files, so it was
/// retired; asking for it is a usage error that says so. JSON logs of earlier versions still
/// read.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Encoding {
    /// Protobuf messages, each channel's schema a `google.protobuf.FileDescriptorSet`
    /// compiled from the `.proto` files (Foxglove's own for its message types).
    #[default]
    Protobuf,
    /// Retired: JSON messages would need a second definition of every message beside the
    /// `.proto` files, so asking for them is an error.
    Json,
}

impl Encoding {
    /// The word of the `--mcap-encoding` flag.
    pub fn word(self) -> &'static str {
        match self {
            Encoding::Protobuf => "protobuf",
            Encoding::Json => "json",
        }
    }

    /// `Ok` for an encoding the log is written in; for `json` a usage error naming the
    /// flag, the value and why it is gone.
    pub fn check(self) -> Result<(), CliError> {
        match self {
            Encoding::Protobuf => Ok(()),
            Encoding::Json => Err(CliError::usage(
                "--mcap-encoding json is no longer written: the log's messages are defined once, \
                 as .proto files, and JSON would need a second definition of each (JSON schemas); \
                 use --mcap-encoding protobuf (the default). Logs written as JSON by earlier \
                 versions still read.",
            )),
        }
    }
}
