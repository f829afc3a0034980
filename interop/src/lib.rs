//! Interoperability tests of the packaged FMUs with importers that are not
//! the project's own (`tests/fmi_crate.rs`: the `fmi` crate of the rust-fmi
//! project, which needs libclang at build time for its bindings). The crate
//! has no code of its own.
