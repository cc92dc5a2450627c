//! The view server over real sockets on loopback, spoken to by hand (HTTP/1.1 and the
//! WebSocket framing written here): files, 404s, host and origin checks, the stream.

use sslplan_view::frame::{Frame, Hello, Message, RobotFrame, FORMAT_VERSION};
use sslplan_view::server::FILES;
use sslplan_view::ViewServer;
use sslplan_world::{Field, Team};
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::Duration;

fn start() -> ViewServer {
    let hello = Message::Hello(Hello {
        version: FORMAT_VERSION,
        source: "test".into(),
        timeline: None,
    });
    ViewServer::start("127.0.0.1:0".parse().unwrap(), hello).expect("server starts")
}

fn connect(addr: SocketAddr) -> TcpStream {
    let s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    s
}

/// Sends a request and reads the response head and up to `Content-Length` of body.
fn get(addr: SocketAddr, path: &str, host: &str, extra: &str) -> (u16, String, TcpStream) {
    let mut s = connect(addr);
    write!(s, "GET {path} HTTP/1.1\r\nHost: {host}\r\n{extra}\r\n").unwrap();
    let mut head = Vec::new();
    let mut b = [0u8; 1];
    while !head.ends_with(b"\r\n\r\n") {
        s.read_exact(&mut b).unwrap();
        head.push(b[0]);
    }
    let head = String::from_utf8(head).unwrap();
    let status: u16 = head[9..12].parse().unwrap();
    let len = head
        .lines()
        .find_map(|l| {
            let (k, v) = l.split_once(':')?;
            k.eq_ignore_ascii_case("content-length")
                .then(|| v.trim().parse::<usize>().ok())?
        })
        .unwrap_or(0);
    let mut body = vec![0u8; len];
    s.read_exact(&mut body).unwrap();
    (status, String::from_utf8(body).unwrap(), s)
}

#[test]
fn serves_the_embedded_files_and_nothing_else() {
    let v = start();
    let host = v.addr.to_string();
    for (path, _, body) in FILES {
        let (status, got, _) = get(v.addr, path, &host, "");
        assert_eq!(status, 200, "{path}");
        assert_eq!(got, body, "{path}");
    }
    for path in [
        "/nope",
        "/index.html",
        "/static/view.js",
        "/../Cargo.toml",
        "/view.js/",
        "/%2e%2e/src/lib.rs",
        "/src/server.rs",
    ] {
        assert_eq!(get(v.addr, path, &host, "").0, 404, "{path}");
    }
    // A name that is not this machine's address (DNS rebinding) is refused.
    assert_eq!(get(v.addr, "/", "evil.example:8080", "").0, 403);
}

const UPGRADE: &str = "Upgrade: websocket\r\nConnection: Upgrade\r\n\
    Sec-WebSocket-Version: 13\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n";

#[test]
fn websocket_rejects_a_foreign_origin() {
    let v = start();
    let host = v.addr.to_string();
    for origin in [
        "http://evil.example",
        "https://evil.example",
        &format!("http://{host}.evil.example"),
        "null",
    ] {
        let (status, _, _) = get(
            v.addr,
            "/ws",
            &host,
            &format!("{UPGRADE}Origin: {origin}\r\n"),
        );
        assert_eq!(status, 403, "{origin}");
    }
    let (status, _, _) = get(
        v.addr,
        "/ws",
        &host,
        &format!("{UPGRADE}Origin: http://{host}\r\n"),
    );
    assert_eq!(status, 101);
}

/// Reads one WebSocket message (unmasked, unfragmented, as the server sends them).
fn read_message(s: &mut TcpStream) -> (u8, Vec<u8>) {
    let mut h = [0u8; 2];
    s.read_exact(&mut h).unwrap();
    let len = match h[1] & 0x7f {
        126 => {
            let mut b = [0u8; 2];
            s.read_exact(&mut b).unwrap();
            u16::from_be_bytes(b) as usize
        }
        127 => {
            let mut b = [0u8; 8];
            s.read_exact(&mut b).unwrap();
            u64::from_be_bytes(b) as usize
        }
        n => n as usize,
    };
    let mut body = vec![0u8; len];
    s.read_exact(&mut body).unwrap();
    (h[0] & 0x0f, body)
}

fn frame(index: usize) -> Frame {
    Frame {
        index,
        run: 0,
        t: 0.5,
        robots: vec![RobotFrame {
            team: Team::Yellow,
            id: 7,
            pos: [1.25, -0.5],
            o: 0.0,
            vel: [0.0, 0.0],
            plan: None,
        }],
        ball: Some([0.0, 0.0]),
        events: vec![],
        playing: true,
        speed: 1.0,
        obstacles: vec![],
    }
}

/// Messages until a frame and a field have arrived, publishing all the while (the hub
/// merges frames).
fn until_frame(s: &mut TcpStream, v: &ViewServer, deflate: bool) -> Vec<Message> {
    let mut got = Vec::new();
    for i in 0..200 {
        v.sink.publish(frame(i));
        let (op, body) = read_message(s);
        let text = if deflate {
            assert_eq!(op, 2, "binary");
            let mut t = String::new();
            flate2::read::DeflateDecoder::new(&body[..])
                .read_to_string(&mut t)
                .unwrap();
            t
        } else {
            assert_eq!(op, 1, "text");
            String::from_utf8(body).unwrap()
        };
        let m: Message = serde_json::from_str(&text).unwrap();
        got.push(m);
        let seen = |f: fn(&Message) -> bool| got.iter().any(f);
        if seen(|m| matches!(m, Message::Frame(_))) && seen(|m| matches!(m, Message::Field(_))) {
            return got;
        }
    }
    panic!("no frame arrived");
}

#[test]
fn the_stream_starts_with_hello_then_field_and_carries_frames() {
    let v = start();
    v.sink.set_field(Field::DIVISION_B);
    let host = v.addr.to_string();
    for deflate in [false, true] {
        let path = if deflate { "/ws?deflate=1" } else { "/ws" };
        let (status, _, mut s) = get(v.addr, path, &host, UPGRADE);
        assert_eq!(status, 101);
        let got = until_frame(&mut s, &v, deflate);
        assert!(matches!(&got[0], Message::Hello(h) if h.source == "test"));
        assert!(got.contains(&Message::Field(Field::DIVISION_B)));
        let Some(Message::Frame(f)) = got.iter().find(|m| matches!(m, Message::Frame(_))) else {
            unreachable!()
        };
        assert_eq!(f.robots, frame(0).robots);
    }
}

/// A page that never reads does not hold up the producer or the other pages: its own
/// ring loses frames while another page keeps getting new ones.
#[test]
fn a_stalled_page_holds_up_nobody() {
    let v = start();
    let host = v.addr.to_string();
    let (status, _, _stalled) = get(v.addr, "/ws", &host, UPGRADE);
    assert_eq!(status, 101);
    let (status, _, mut live) = get(v.addr, "/ws", &host, UPGRADE);
    assert_eq!(status, 101);
    // Big frames, to fill the stalled page's socket buffers quickly.
    let big = |i: usize| {
        let mut f = frame(i);
        f.robots = (0..32)
            .map(|k| RobotFrame {
                id: k,
                ..f.robots[0].clone()
            })
            .collect();
        f
    };
    let mut newest = 0;
    for i in 0..1500 {
        v.sink.publish(big(i));
        if i % 10 == 0 {
            let (op, body) = read_message(&mut live);
            assert_eq!(op, 1);
            if let Ok(Message::Frame(f)) = serde_json::from_slice(&body) {
                assert!(f.index >= newest, "frames arrive in order");
                newest = f.index;
            }
        }
    }
    assert!(newest > 500, "the live page kept up: newest frame {newest}");
}
