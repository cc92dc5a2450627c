//! sslplan-ssl: playing for real. The league's wire formats with decoding to SI units at the
//! boundary ([`wire`], over our own `.proto` files in [`proto`]), UDP endpoints with loopback
//! defaults ([`net`]), the vision filter ([`filter`]), the control cycle on the path planner
//! ([`control`]), the AI's loop ([`live`]: its logic on an injected clock, with [`vclock`],
//! [`referee`], [`stats`] and [`contacts`]; [`runner`]: on the network), and the built-in simulator as a network
//! peer ([`peer_sim`], [`serve`]); thread priorities for a busy machine ([`sched`]).
//!
//! ```
//! use sslplan_ssl::peer_sim::{PeerSim, PeerSimConfig};
//! use sslplan_ssl::{filter::{VisionFilter, WorldState}, wire};
//! use sslplan_world::{Division, Team};
//! use prost::Message;
//!
//! // The simulator's vision, as bytes on the wire (millimetres) ...
//! let mut sim = PeerSim::new(PeerSimConfig::new(Division::DivisionB));
//! let mut filter = VisionFilter::new(Default::default());
//! for _ in 0..3 {
//!     for packet in sim.detection_packets() {
//!         let bytes = packet.encode_to_vec();
//!         // ... decoded to SI (metres) and merged by the filter.
//!         let frame = wire::decode_vision(&bytes)?.detection.unwrap();
//!         filter.add_frame(&frame);
//!     }
//!     sim.step(0.01);
//! }
//! let mut world = WorldState::default();
//! filter.world_at(sim.time, &mut world);
//! let blue0 = world.robot(Team::Blue, 0).unwrap();
//! assert!((blue0.pos - sim.robots[0].pos).length() < 0.01);
//! # Ok::<(), wire::WireError>(())
//! ```

pub mod closed_loop;
pub mod contacts;
pub mod control;
pub mod filter;
pub mod live;
pub mod net;
pub mod peer_sim;
pub mod proto;
pub mod referee;
pub mod runner;
pub mod sched;
pub mod serve;
pub mod stats;
pub mod vclock;
pub mod wire;
