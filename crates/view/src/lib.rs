//! The live field view of sslplan: a web page served by the program itself that shows the
//! field, the robots and what their planners decided, frame by frame, live or from a
//! recorded trace.
//!
//! * [`frame`]: the stream's format (JSON), one definition in Rust.
//! * [`hub`]: [`FrameSink`], the producers' end, which never makes a producer wait.
//! * [`server`]: [`ViewServer`], HTTP and WebSocket on 127.0.0.1:8080 by default, the page
//!   embedded in the binary.
//! * [`replay`]: playing a `sslplan evaluate --trace` file.
//! * [`convert`]: trace lines (the simulator's ticks) to frames.
//! * [`live`]: the control loop's cycles (`sslplan run --view`) to frames.
//! * [`heatmap`]: the pass rating layer.
//!
//! A producer (an evaluation, the simulator, the control loop) publishes one frame per
//! cycle:
//!
//! ```no_run
//! use sslplan_view::frame::{Frame, Hello, Message, FORMAT_VERSION};
//! use sslplan_view::ViewServer;
//!
//! let hello = Message::Hello(Hello { version: FORMAT_VERSION, source: "run".into(), timeline: None });
//! let view = ViewServer::start("127.0.0.1:8080".parse().unwrap(), hello).unwrap();
//! view.sink.set_field(sslplan_world::Field::DIVISION_A);
//! let frame = Frame { index: 0, run: 0, t: 0.0, robots: vec![], ball: None, events: vec![],
//!                     playing: true, speed: 1.0, obstacles: vec![] };
//! view.sink.publish(frame); // false (and dropped) when the page is behind; never blocks
//! ```

#![warn(missing_docs)]

pub mod convert;
pub mod frame;
pub mod heatmap;
pub mod hub;
pub mod live;
pub mod replay;
pub mod server;

pub use frame::{Control, Frame, Message};
pub use hub::FrameSink;
pub use server::{ViewError, ViewServer, DEFAULT_LISTEN};
