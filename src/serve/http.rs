//! HTTP/1.1 on a plain TCP stream, with a limit on everything a client controls.
//!
//! Each connection has its own thread ([`super::start`] caps how many); this module
//! reads its requests and writes its answers:
//! - the request line and headers must arrive within [`Limits::head_timeout`] and fit in
//!   [`Limits::head_bytes`], however slowly a client sends them;
//! - a body is read only up to [`Limits::body_bytes`] (the API takes none): a larger
//!   `Content-Length` is answered `413` at once and the connection closed, without
//!   waiting for the bytes; `Transfer-Encoding` is refused (`411`);
//! - an answer must be taken within [`Limits::write_timeout`], or the connection is
//!   closed, so that a client that does not read holds nothing but its own thread;
//! - a kept-alive connection that sends nothing for [`Limits::idle_timeout`] is closed.

use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

/// What one connection may take.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// The longest request line and headers, in bytes.
    pub head_bytes: usize,
    /// The largest body read.
    pub body_bytes: usize,
    /// The time a request's line, headers and body may take to arrive.
    pub head_timeout: Duration,
    /// The time a kept-alive connection may wait for its next request.
    pub idle_timeout: Duration,
    /// The time an answer may take to be written.
    pub write_timeout: Duration,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            head_bytes: 16 * 1024,
            body_bytes: 64 * 1024,
            head_timeout: Duration::from_secs(10),
            idle_timeout: Duration::from_secs(30),
            write_timeout: Duration::from_secs(10),
        }
    }
}

/// One request, as read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Request {
    /// `GET`, `POST`, ...
    pub method: String,
    /// The target, path and query.
    pub url: String,
    /// The headers, names in lower case, in order.
    pub headers: Vec<(String, String)>,
    /// False when the client asked to close (`Connection: close`, or HTTP/1.0).
    pub keep_alive: bool,
}

impl Request {
    /// A header's value (the first of that name).
    #[must_use]
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(k, _)| k.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.as_str())
    }
}

/// Why no request could be read.
#[derive(Debug, PartialEq, Eq)]
pub enum ReadError {
    /// The client closed the connection (or it stayed idle too long) between requests.
    Closed,
    /// A request the server will not read: its status and why. The connection is closed
    /// after the answer.
    Refused(u16, String),
}

fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

/// Reads from `stream` into `buffer` until `done` finds what it needs or `deadline`
/// passes; returns what `done` found.
fn read_until<T>(
    stream: &mut TcpStream,
    buffer: &mut Vec<u8>,
    deadline: Instant,
    max: usize,
    done: impl Fn(&[u8]) -> Option<T>,
) -> Result<T, ReadError> {
    let mut chunk = [0u8; 4096];
    loop {
        if let Some(found) = done(buffer) {
            return Ok(found);
        }
        if buffer.len() > max {
            return Err(ReadError::Refused(
                431,
                format!("the request's headers are over {max} bytes"),
            ));
        }
        let left = deadline.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return Err(if buffer.is_empty() {
                ReadError::Closed
            } else {
                ReadError::Refused(408, "the request took too long to arrive".into())
            });
        }
        if stream.set_read_timeout(Some(left)).is_err() {
            return Err(ReadError::Closed);
        }
        match stream.read(&mut chunk) {
            Ok(0) => return Err(ReadError::Closed),
            Ok(n) => buffer.extend_from_slice(&chunk[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                ) => {}
            Err(_) => return Err(ReadError::Closed),
        }
    }
}

/// Parses the request line and headers of `head` (without the blank line).
fn parse_head(head: &[u8]) -> Result<Request, ReadError> {
    let bad = |why: &str| ReadError::Refused(400, why.to_string());
    let text = std::str::from_utf8(head).map_err(|_| bad("the request's headers are not UTF-8"))?;
    let mut lines = text.split("\r\n");
    let first = lines.next().unwrap_or("");
    let mut parts = first.split(' ');
    let (Some(method), Some(url), Some(version), None) =
        (parts.next(), parts.next(), parts.next(), parts.next())
    else {
        return Err(bad("the request line is not `METHOD TARGET HTTP/1.1`"));
    };
    if !version.starts_with("HTTP/1.") || method.is_empty() || !url.starts_with('/') {
        return Err(bad("the request line is not `METHOD TARGET HTTP/1.1`"));
    }
    let mut headers = Vec::new();
    for line in lines {
        let (name, value) = line
            .split_once(':')
            .ok_or_else(|| bad("a header line has no `:`"))?;
        headers.push((name.trim().to_ascii_lowercase(), value.trim().to_string()));
    }
    let connection = headers
        .iter()
        .find(|(k, _)| k == "connection")
        .map(|(_, v)| v.to_ascii_lowercase());
    let keep_alive = match connection.as_deref() {
        Some(v) if v.contains("close") => false,
        Some(v) if v.contains("keep-alive") => true,
        _ => version == "HTTP/1.1",
    };
    Ok(Request {
        method: method.to_string(),
        url: url.to_string(),
        headers,
        keep_alive,
    })
}

/// Reads the next request of a connection; `buffer` keeps what arrived after it.
///
/// # Errors
/// [`ReadError::Closed`] when the client closed or sent nothing within the idle time;
/// [`ReadError::Refused`] for a request over a limit or malformed.
pub fn read_request(
    stream: &mut TcpStream,
    buffer: &mut Vec<u8>,
    limits: &Limits,
) -> Result<Request, ReadError> {
    // The first byte may wait for the idle time; then the whole request has its own.
    let idle = Instant::now() + limits.idle_timeout;
    read_until(stream, buffer, idle, limits.head_bytes, |b| {
        (!b.is_empty()).then_some(())
    })?;
    let deadline = Instant::now() + limits.head_timeout;
    let end = read_until(stream, buffer, deadline, limits.head_bytes, |b| {
        find(b, b"\r\n\r\n")
    })?;
    if end > limits.head_bytes {
        return Err(ReadError::Refused(
            431,
            format!("the request's headers are over {} bytes", limits.head_bytes),
        ));
    }
    let request = parse_head(&buffer[..end])?;
    buffer.drain(..end + 4);
    if request.header("transfer-encoding").is_some() {
        return Err(ReadError::Refused(
            411,
            "bodies with Transfer-Encoding are not accepted; send Content-Length".into(),
        ));
    }
    let length = match request.header("content-length") {
        None => 0,
        Some(v) => v.parse::<u64>().map_err(|_| {
            ReadError::Refused(400, format!("Content-Length \"{v}\" is not a number"))
        })?,
    };
    if length > limits.body_bytes as u64 {
        return Err(ReadError::Refused(
            413,
            format!(
                "the body is {length} bytes; at most {} are read",
                limits.body_bytes
            ),
        ));
    }
    let length = length as usize;
    read_until(stream, buffer, deadline, limits.body_bytes, |b| {
        (b.len() >= length).then_some(())
    })
    .map_err(|e| match e {
        ReadError::Closed => ReadError::Closed,
        ReadError::Refused(..) => {
            ReadError::Refused(408, "the request's body took too long to arrive".into())
        }
    })?;
    // The API takes no body: what was sent is read and dropped.
    buffer.drain(..length);
    Ok(request)
}

/// The reason phrase of a status.
#[must_use]
pub fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        408 => "Request Timeout",
        409 => "Conflict",
        411 => "Length Required",
        413 => "Content Too Large",
        414 => "URI Too Long",
        431 => "Request Header Fields Too Large",
        503 => "Service Unavailable",
        _ => "Internal Server Error",
    }
}

/// Writes one whole response (head and body in a single buffer, so that Nagle's
/// algorithm does not hold its end back) within `timeout`; false if the client did not
/// take it in time or went away.
pub fn write_all(stream: &mut TcpStream, bytes: &[u8], timeout: Duration) -> bool {
    let deadline = Instant::now() + timeout;
    let mut rest = bytes;
    while !rest.is_empty() {
        let left = deadline.saturating_duration_since(Instant::now());
        if left.is_zero() || stream.set_write_timeout(Some(left)).is_err() {
            return false;
        }
        let piece = &rest[..rest.len().min(64 * 1024)];
        match stream.write(piece) {
            Ok(0) => return false,
            Ok(n) => rest = &rest[n..],
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                ) => {}
            Err(_) => return false,
        }
    }
    stream.flush().is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_request_line_and_headers_are_parsed() {
        let r =
            parse_head(b"GET /api/status?x=1 HTTP/1.1\r\nHost: a:1\r\nConnection: close").unwrap();
        assert_eq!(r.method, "GET");
        assert_eq!(r.url, "/api/status?x=1");
        assert_eq!(r.header("HOST"), Some("a:1"));
        assert!(!r.keep_alive);
        assert!(parse_head(b"GET /a HTTP/1.1").unwrap().keep_alive);
        assert!(!parse_head(b"GET /a HTTP/1.0").unwrap().keep_alive);
        for bad in [
            &b"GET"[..],
            b"GET a HTTP/1.1",
            b"GET /a SPDY",
            b"GET /a HTTP/1.1\r\nno",
        ] {
            assert!(
                matches!(parse_head(bad), Err(ReadError::Refused(400, _))),
                "{}",
                String::from_utf8_lossy(bad)
            );
        }
    }

    fn pair() -> (TcpStream, TcpStream) {
        let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        let client = TcpStream::connect(listener.local_addr().unwrap()).unwrap();
        (client, listener.accept().unwrap().0)
    }

    #[test]
    fn a_huge_body_is_refused_without_waiting_for_it() {
        let (mut client, mut server) = pair();
        client
            .write_all(b"POST /api/render HTTP/1.1\r\nContent-Length: 10737418240\r\n\r\n")
            .unwrap();
        let started = Instant::now();
        let got = read_request(&mut server, &mut Vec::new(), &Limits::default());
        assert!(matches!(got, Err(ReadError::Refused(413, _))), "{got:?}");
        assert!(started.elapsed() < Duration::from_secs(2));
    }

    #[test]
    fn a_request_that_trickles_in_is_cut_at_its_deadline() {
        let (mut client, mut server) = pair();
        client.write_all(b"GET /api/status HTTP/1.1\r\n").unwrap();
        let limits = Limits {
            head_timeout: Duration::from_millis(200),
            ..Limits::default()
        };
        let started = Instant::now();
        let got = read_request(&mut server, &mut Vec::new(), &limits);
        assert!(matches!(got, Err(ReadError::Refused(408, _))), "{got:?}");
        let took = started.elapsed();
        assert!(took >= Duration::from_millis(200) && took < Duration::from_secs(5));
    }

    #[test]
    fn two_requests_on_one_connection_are_read_in_turn() {
        let (mut client, mut server) = pair();
        client
            .write_all(b"GET /a HTTP/1.1\r\n\r\nPOST /b HTTP/1.1\r\nContent-Length: 3\r\n\r\nxyz")
            .unwrap();
        let mut buffer = Vec::new();
        let limits = Limits::default();
        assert_eq!(
            read_request(&mut server, &mut buffer, &limits).unwrap().url,
            "/a"
        );
        assert_eq!(
            read_request(&mut server, &mut buffer, &limits).unwrap().url,
            "/b"
        );
        assert!(buffer.is_empty());
        drop(client);
        assert_eq!(
            read_request(&mut server, &mut buffer, &limits),
            Err(ReadError::Closed)
        );
    }
}
