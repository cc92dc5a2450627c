//! sslplan-ssl: see the crate description. Work in progress.
