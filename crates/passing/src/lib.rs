//! sslplan-passing: see the crate description. Work in progress.
