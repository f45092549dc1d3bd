//! The paper equivalent-error functions (being written).
