//! # aeolus (Python package)
//!
//! The pyo3 bindings that make the `aeolus` Python package: Gymnasium and PettingZoo
//! environments over the Rust training scene, stepped with the GIL released into zero-copy
//! NumPy buffers. The Rust core crates know nothing of Python; this crate only converts and
//! delegates. It is not a default workspace member, so `cargo test` never needs Python.
//!
//! This crate is laid down with the workspace; its contents arrive with the Python issue.

#![warn(missing_docs)]
