//! Closed-form static responses (being written).
