//! What the server tests share: a small HTTP/1.1 client over a plain TCP stream (enough
//! for the server's JSON and for WebDriver) and `whitted serve` started on a free port.

#![allow(dead_code)]

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::Path;
use std::process::{Child, ChildStdout, Command, Stdio};
use std::time::Duration;

/// An HTTP answer.
#[derive(Debug)]
pub struct Answer {
    /// The status code.
    pub status: u16,
    /// The headers, names in lower case.
    pub headers: Vec<(String, String)>,
    /// The body.
    pub body: Vec<u8>,
}

impl Answer {
    /// The body as text.
    pub fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).into_owned()
    }

    /// The body as JSON.
    pub fn json(&self) -> serde_json::Value {
        serde_json::from_slice(&self.body)
            .unwrap_or_else(|e| panic!("not JSON ({e}): {}", self.text()))
    }

    /// A header's value.
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }
}

fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

fn dechunk(mut data: &[u8]) -> Option<Vec<u8>> {
    let mut out = Vec::new();
    loop {
        let end = find(data, b"\r\n")?;
        let size_text = std::str::from_utf8(&data[..end]).ok()?;
        let size = usize::from_str_radix(size_text.split(';').next()?.trim(), 16).ok()?;
        data = &data[end + 2..];
        if size == 0 {
            return Some(out);
        }
        if data.len() < size + 2 {
            return None;
        }
        out.extend_from_slice(&data[..size]);
        data = &data[size + 2..];
    }
}

/// Sends one request to `addr` (`host:port`) and reads the whole answer.
///
/// # Panics
/// If the connection fails or the answer is not HTTP.
pub fn request(addr: &str, method: &str, path: &str, body: Option<&str>) -> Answer {
    try_request(addr, method, path, body, &[]).unwrap_or_else(|e| panic!("{method} {path}: {e}"))
}

/// [`request`] with extra headers; an error instead of a panic.
pub fn try_request(
    addr: &str,
    method: &str,
    path: &str,
    body: Option<&str>,
    headers: &[(&str, &str)],
) -> std::io::Result<Answer> {
    try_request_within(addr, (method, path), body, headers, Duration::from_secs(60))
}

/// [`try_request`] that waits up to `patience` for the answer: a guard against a hang, not
/// a measure of speed (a browser on a machine busy with builds may take minutes).
pub fn try_request_within(
    addr: &str,
    (method, path): (&str, &str),
    body: Option<&str>,
    headers: &[(&str, &str)],
    patience: Duration,
) -> std::io::Result<Answer> {
    let mut stream = TcpStream::connect(addr)?;
    stream.set_read_timeout(Some(patience))?;
    stream.set_write_timeout(Some(patience))?;
    let body = body.unwrap_or("");
    let mut head = format!(
        "{method} {path} HTTP/1.1\r\nConnection: close\r\nContent-Type: application/json\r\nContent-Length: {}\r\n",
        body.len()
    );
    if !headers.iter().any(|(k, _)| k.eq_ignore_ascii_case("host")) {
        head.push_str(&format!("Host: {addr}\r\n"));
    }
    for (k, v) in headers {
        head.push_str(&format!("{k}: {v}\r\n"));
    }
    head.push_str("\r\n");
    stream.write_all(head.as_bytes())?;
    stream.write_all(body.as_bytes())?;
    let bad = |what: &str| std::io::Error::other(what.to_string());
    let mut data = Vec::new();
    let mut chunk = [0u8; 16384];
    let header_end = loop {
        if let Some(end) = find(&data, b"\r\n\r\n") {
            break end;
        }
        let n = stream.read(&mut chunk)?;
        if n == 0 {
            return Err(bad("the connection closed before the headers ended"));
        }
        data.extend_from_slice(&chunk[..n]);
    };
    let head = String::from_utf8_lossy(&data[..header_end]).into_owned();
    let mut lines = head.split("\r\n");
    let status: u16 = lines
        .next()
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|s| s.parse().ok())
        .ok_or_else(|| bad("no status line"))?;
    let headers: Vec<(String, String)> = lines
        .filter_map(|l| l.split_once(':'))
        .map(|(k, v)| (k.trim().to_ascii_lowercase(), v.trim().to_string()))
        .collect();
    let mut rest = data[header_end + 4..].to_vec();
    let length = headers
        .iter()
        .find(|(k, _)| k == "content-length")
        .and_then(|(_, v)| v.parse::<usize>().ok());
    let chunked = headers
        .iter()
        .any(|(k, v)| k == "transfer-encoding" && v.contains("chunked"));
    let body = loop {
        if let Some(n) = length {
            if rest.len() >= n {
                rest.truncate(n);
                break rest;
            }
        } else if chunked {
            if let Some(body) = dechunk(&rest) {
                break body;
            }
        }
        let n = stream.read(&mut chunk)?;
        if n == 0 {
            if length.is_some() || chunked {
                return Err(bad("the connection closed before the body ended"));
            }
            break rest;
        }
        rest.extend_from_slice(&chunk[..n]);
    };
    Ok(Answer {
        status,
        headers,
        body,
    })
}

/// `whitted serve` running on a free port of 127.0.0.1; stopped when dropped.
pub struct Served {
    child: Child,
    _stdout: BufReader<ChildStdout>,
    /// The URL it printed.
    pub url: String,
    /// The first page session's client.
    pub client: Client,
}

/// A client of one page session of a server.
#[derive(Clone, Debug)]
pub struct Client {
    /// `127.0.0.1:PORT`.
    pub addr: String,
    /// The token of the page session this client opened (`GET /`), sent with each request.
    pub token: String,
}

impl std::ops::Deref for Served {
    type Target = Client;
    fn deref(&self) -> &Client {
        &self.client
    }
}

/// The page session token in the page's HTML (`<meta name="whitted-session">`).
pub fn page_token(html: &str) -> String {
    let key = "name=\"whitted-session\" content=\"";
    let at = html
        .find(key)
        .unwrap_or_else(|| panic!("no session token in the page: {html}"));
    let rest = &html[at + key.len()..];
    rest[..rest.find('"').expect("the token ends")].to_string()
}

impl Served {
    /// Starts `whitted serve SCENE --port 0 EXTRA...` and reads the URL it prints.
    pub fn start(scene: &Path, extra: &[&str]) -> Self {
        let mut child = Command::new(env!("CARGO_BIN_EXE_whitted"))
            .arg("serve")
            .arg(scene)
            .args(["--port", "0"])
            .args(extra)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("whitted serve starts");
        let mut stdout = BufReader::new(child.stdout.take().expect("stdout"));
        let mut line = String::new();
        stdout
            .read_line(&mut line)
            .expect("the server prints a line");
        let url = line
            .split_whitespace()
            .find(|w| w.starts_with("http://"))
            .unwrap_or_else(|| panic!("no URL in {line:?}"))
            .to_string();
        let addr = url
            .trim_start_matches("http://")
            .trim_end_matches('/')
            .to_string();
        let token = page_token(&request(&addr, "GET", "/", None).text());
        Self {
            child,
            _stdout: stdout,
            url,
            client: Client { addr, token },
        }
    }

    /// True while the process runs.
    pub fn running(&mut self) -> bool {
        matches!(self.child.try_wait(), Ok(None))
    }
}

impl Client {
    /// Opens one more page session, as a new tab does, and returns its token.
    pub fn new_session(&self) -> String {
        page_token(&request(&self.addr, "GET", "/", None).text())
    }

    /// A client of a new page session of the same server.
    pub fn another(&self) -> Client {
        Client {
            addr: self.addr.clone(),
            token: self.new_session(),
        }
    }

    /// A request of this client's page session, with more headers.
    pub fn send(&self, method: &str, path: &str, headers: &[(&str, &str)]) -> Answer {
        let mut all = vec![("X-Whitted-Session", self.token.as_str())];
        all.extend_from_slice(headers);
        try_request(&self.addr, method, path, None, &all)
            .unwrap_or_else(|e| panic!("{method} {path}: {e}"))
    }

    /// `GET path`, in this client's page session.
    pub fn get(&self, path: &str) -> Answer {
        self.send("GET", path, &[])
    }

    /// `POST path`, in this client's page session.
    pub fn post(&self, path: &str) -> Answer {
        self.send("POST", path, &[])
    }

    /// Starts a render in slot 0 with `settings` and waits until it is finished.
    pub fn render(&self, settings: &str) -> serde_json::Value {
        let started = self.post(&format!("/api/render?slot=0&{settings}"));
        assert_eq!(started.status, 200, "{}", started.text());
        let generation = started.json()["generation"].clone();
        for _ in 0..2000 {
            let status = self.get("/api/status").json();
            let slot = &status["slots"][0];
            if slot["generation"] == generation && slot["finished"] == true {
                return slot.clone();
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        panic!("the render did not finish");
    }
}

impl Drop for Served {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The repository's folder, where the scenes' relative paths start.
pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the `whitted` binary from the repository's folder.
pub fn whitted(args: &[&str]) -> std::process::Output {
    whitted_in(root(), args)
}

/// Runs the `whitted` binary from `dir`.
pub fn whitted_in(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_whitted"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}

/// Runs the `whitted` binary from `dir` and kills it if it has not finished within
/// `limit`, failing the test by the command's name: a run that never ends cannot hang
/// the suite.
pub fn whitted_within<S: AsRef<std::ffi::OsStr> + std::fmt::Debug>(
    dir: &Path,
    args: &[S],
    limit: Duration,
) -> std::process::Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_whitted"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("whitted {args:?} still runs after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    child.wait_with_output().unwrap()
}

/// A fresh folder under the system's temporary folder.
pub fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("whitted-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
