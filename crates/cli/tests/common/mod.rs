//! Helpers shared by the integration tests that talk UDP over loopback.

use std::net::UdpSocket;

/// An ephemeral port that was free a moment ago.
pub fn free_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}
