//! Numbers as the import writes them: the scenario writer's own float literal, so that an
//! imported file reads back as the same numbers.

use sins_core::scenario::float_literal;

/// A float that reads back as the same `f64`, always with a `.` or an exponent (`1.0`, not
/// `1`). `-0.0` is written `0.0`.
pub(super) fn fmt_num(x: f64) -> String {
    float_literal(x + 0.0)
}
