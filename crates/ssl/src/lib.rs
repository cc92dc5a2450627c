//! sslplan-ssl: the league's wire formats, networking, the vision filter and the control loop.

pub mod control;
pub mod filter;
pub mod net;
pub mod peer_sim;
pub mod proto;
pub mod runner;
pub mod serve;
pub mod wire;
