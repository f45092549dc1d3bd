//! Counter-based random numbers (being written).
