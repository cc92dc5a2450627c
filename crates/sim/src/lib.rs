//! sslplan-sim: see the crate description. Work in progress.
