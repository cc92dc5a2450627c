//! UDP endpoints of the league: multicast receivers (vision, referee) with interface
//! selection, and senders. Everything we send defaults to loopback: multicast leaves through
//! 127.0.0.1 (`IP_MULTICAST_IF`), with multicast loop on and TTL 1, unless the caller names
//! another interface.

use socket2::{Domain, Protocol, SockAddr, Socket, Type};
use std::io;
use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4, ToSocketAddrs, UdpSocket};
use std::time::Duration;

/// SSL-Vision (224.5.23.2:10006).
pub const VISION_ADDR: SocketAddrV4 = SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), 10006);
/// Vision port most simulators publish on (224.5.23.2:10020).
pub const SIM_VISION_ADDR: SocketAddrV4 = SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), 10020);
/// Game controller referee messages (224.5.23.1:10003).
pub const REFEREE_ADDR: SocketAddrV4 = SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 1), 10003);
/// Simulation protocol: simulator control port.
pub const SIM_CONTROL_PORT: u16 = 10300;
/// Simulation protocol: blue robot control port.
pub const SIM_BLUE_PORT: u16 = 10301;
/// Simulation protocol: yellow robot control port.
pub const SIM_YELLOW_PORT: u16 = 10302;
/// grSim legacy command port.
pub const GRSIM_COMMAND_PORT: u16 = 20011;

/// Errors setting up an endpoint, with the address in the message.
#[derive(Debug, thiserror::Error)]
pub enum NetError {
    /// The address text could not be parsed or resolved.
    #[error("cannot resolve address '{addr}': {reason}")]
    Resolve {
        /// The text given.
        addr: String,
        /// Why.
        reason: String,
    },
    /// A socket operation failed.
    #[error("{what} {addr}: {source}")]
    Io {
        /// What we tried.
        what: &'static str,
        /// The address involved.
        addr: String,
        /// The OS error.
        source: io::Error,
    },
}

fn io_err(what: &'static str, addr: impl ToString) -> impl FnOnce(io::Error) -> NetError {
    let addr = addr.to_string();
    move |source| NetError::Io { what, addr, source }
}

/// Parses `HOST[:PORT]` into an IPv4 socket address, with `default_port` when none is given.
/// Literal addresses and `localhost` are parsed without any name lookup.
pub fn resolve(text: &str, default_port: u16) -> Result<SocketAddrV4, NetError> {
    let err = |reason: &str| NetError::Resolve {
        addr: text.to_string(),
        reason: reason.to_string(),
    };
    let (host, port) = match text.rsplit_once(':') {
        Some((h, p)) => (h, p.parse::<u16>().map_err(|_| err("bad port number"))?),
        None => (text, default_port),
    };
    if host.is_empty() {
        return Err(err("empty host"));
    }
    if host == "localhost" {
        return Ok(SocketAddrV4::new(Ipv4Addr::LOCALHOST, port));
    }
    if let Ok(ip) = host.parse::<Ipv4Addr>() {
        return Ok(SocketAddrV4::new(ip, port));
    }
    let addrs = (host, port)
        .to_socket_addrs()
        .map_err(|e| err(&e.to_string()))?;
    for a in addrs {
        if let SocketAddr::V4(v4) = a {
            return Ok(v4);
        }
    }
    Err(err("no IPv4 address"))
}

/// A receiving socket for `addr`: for a multicast group, bound to the group's port with
/// address reuse (several programs may listen) and joined on `iface` (127.0.0.1 for
/// loopback, 0.0.0.0 to let the OS choose); for a unicast address, bound to it. Reads time
/// out after `timeout` (`None`: block).
pub fn receiver(
    addr: SocketAddrV4,
    iface: Ipv4Addr,
    timeout: Option<Duration>,
) -> Result<UdpSocket, NetError> {
    let s = Socket::new(Domain::IPV4, Type::DGRAM, Some(Protocol::UDP))
        .map_err(io_err("create socket for", addr))?;
    s.set_reuse_address(true)
        .map_err(io_err("SO_REUSEADDR on", addr))?;
    #[cfg(unix)]
    s.set_reuse_port(true)
        .map_err(io_err("SO_REUSEPORT on", addr))?;
    if addr.ip().is_multicast() {
        // Binding to the group address filters out other groups on the same port (Linux).
        s.bind(&SockAddr::from(addr))
            .or_else(|_| {
                s.bind(&SockAddr::from(SocketAddrV4::new(
                    Ipv4Addr::UNSPECIFIED,
                    addr.port(),
                )))
            })
            .map_err(io_err("bind", addr))?;
        s.join_multicast_v4(addr.ip(), &iface)
            .map_err(io_err("join multicast group", format!("{addr} on {iface}")))?;
    } else {
        s.bind(&SockAddr::from(addr))
            .map_err(io_err("bind", addr))?;
    }
    s.set_read_timeout(timeout)
        .map_err(io_err("set read timeout on", addr))?;
    // A large receive buffer absorbs bursts of several cameras.
    let _ = s.set_recv_buffer_size(1 << 20);
    Ok(s.into())
}

/// A sending socket for multicast or unicast: multicast leaves through `iface` (default
/// loopback: pass `Ipv4Addr::LOCALHOST`), with loop on and the given TTL (1 keeps packets on
/// the local link). Bound to an ephemeral port on `iface` when it is loopback, so replies
/// (simulation protocol) come back to this socket.
pub fn sender(iface: Ipv4Addr, ttl: u32) -> Result<UdpSocket, NetError> {
    let s = Socket::new(Domain::IPV4, Type::DGRAM, Some(Protocol::UDP))
        .map_err(io_err("create sender on", iface))?;
    s.set_multicast_if_v4(&iface)
        .map_err(io_err("IP_MULTICAST_IF", iface))?;
    s.set_multicast_loop_v4(true)
        .map_err(io_err("IP_MULTICAST_LOOP", iface))?;
    s.set_multicast_ttl_v4(ttl)
        .map_err(io_err("IP_MULTICAST_TTL", iface))?;
    let bind_ip = if iface.is_loopback() {
        iface
    } else {
        Ipv4Addr::UNSPECIFIED
    };
    s.bind(&SockAddr::from(SocketAddrV4::new(bind_ip, 0)))
        .map_err(io_err("bind sender on", iface))?;
    Ok(s.into())
}

/// A socket connected to a unicast `target` (robot or simulator control), bound on loopback
/// when the target is loopback. Fails with a clear error when the address cannot be used
/// (a connected UDP socket checks routing at connect time).
pub fn client(target: SocketAddrV4) -> Result<UdpSocket, NetError> {
    let bind_ip = if target.ip().is_loopback() {
        Ipv4Addr::LOCALHOST
    } else {
        Ipv4Addr::UNSPECIFIED
    };
    let s = UdpSocket::bind(SocketAddrV4::new(bind_ip, 0)).map_err(io_err("bind for", target))?;
    s.connect(target).map_err(io_err("connect to", target))?;
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolve_with_and_without_port() {
        assert_eq!(
            resolve("127.0.0.1", 10301).unwrap(),
            SocketAddrV4::new(Ipv4Addr::LOCALHOST, 10301)
        );
        assert_eq!(
            resolve("127.0.0.1:20011", 10301).unwrap(),
            SocketAddrV4::new(Ipv4Addr::LOCALHOST, 20011)
        );
        assert_eq!(
            resolve("localhost:5", 1).unwrap(),
            SocketAddrV4::new(Ipv4Addr::LOCALHOST, 5)
        );
        assert!(resolve("127.0.0.1:99999", 1).is_err());
        assert!(resolve(":10301", 1).is_err());
    }

    #[test]
    fn unicast_loopback_round_trip() {
        let rx = receiver(
            SocketAddrV4::new(Ipv4Addr::LOCALHOST, 0),
            Ipv4Addr::LOCALHOST,
            Some(Duration::from_secs(2)),
        )
        .unwrap();
        let port = rx.local_addr().unwrap().port();
        let tx = client(SocketAddrV4::new(Ipv4Addr::LOCALHOST, port)).unwrap();
        tx.send(b"hello").unwrap();
        let mut buf = [0u8; 16];
        let n = rx.recv(&mut buf).unwrap();
        assert_eq!(&buf[..n], b"hello");
    }

    #[test]
    fn multicast_on_loopback_round_trip() {
        // A test-specific group and port, so parallel tests and real traffic do not mix.
        let group = SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 77), 41_977);
        let rx = receiver(group, Ipv4Addr::LOCALHOST, Some(Duration::from_millis(200))).unwrap();
        let tx = sender(Ipv4Addr::LOCALHOST, 1).unwrap();
        let mut buf = [0u8; 16];
        // UDP may drop; try a bounded number of times.
        let mut got = None;
        for _ in 0..10 {
            tx.send_to(b"vision", group).unwrap();
            if let Ok(n) = rx.recv(&mut buf) {
                got = Some(buf[..n].to_vec());
                break;
            }
        }
        assert_eq!(got.as_deref(), Some(&b"vision"[..]));
    }
}
