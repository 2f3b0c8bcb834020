//! A small WebDriver client: chromedriver started on a free port and commands sent as
//! plain HTTP JSON (the W3C WebDriver protocol), enough to drive headless Chromium.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::{json, Value};

use crate::support::{try_request, try_request_within};

/// Where Debian's packages put the browser and its driver (`.ci/run` installs them).
pub const CHROMIUM: &str = "/usr/bin/chromium";
/// See [`CHROMIUM`].
pub const CHROMEDRIVER: &str = "/usr/bin/chromedriver";

/// The key under which WebDriver names an element.
const ELEMENT: &str = "element-6066-11e4-a52e-4f735466cecf";

/// chromedriver, stopped when dropped.
pub struct Driver {
    child: Child,
    addr: String,
}

impl Driver {
    /// Starts chromedriver. Fails (never skips) when the browser or the driver is missing.
    pub fn start() -> Self {
        for exe in [CHROMIUM, CHROMEDRIVER] {
            assert!(
                Path::new(exe).exists(),
                "{exe} is missing: install Chromium and its driver with \
                 `apt-get install -y chromium chromium-driver` (.ci/run does)"
            );
        }
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .and_then(|l| l.local_addr())
            .expect("a free port")
            .port();
        let child = Command::new(CHROMEDRIVER)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("chromedriver starts");
        let driver = Self {
            child,
            addr: format!("127.0.0.1:{port}"),
        };
        let start = Instant::now();
        loop {
            if let Ok(answer) = try_request(&driver.addr, "GET", "/status", None, &[]) {
                if answer.json()["value"]["ready"] == true {
                    return driver;
                }
            }
            assert!(
                start.elapsed() < Duration::from_secs(30),
                "chromedriver does not start"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// A new headless Chromium session with a fresh profile in `profile`.
    pub fn session(&self, profile: &Path, width: u32, height: u32) -> Session<'_> {
        let args = [
            "--headless".to_string(),
            "--no-sandbox".into(),
            "--disable-gpu".into(),
            "--disable-quic".into(),
            "--no-first-run".into(),
            "--disable-background-networking".into(),
            "--disable-component-update".into(),
            "--disable-sync".into(),
            "--disable-dev-shm-usage".into(),
            format!("--window-size={width},{height}"),
            format!("--user-data-dir={}", profile.display()),
        ];
        let capabilities = json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {"binary": CHROMIUM, "args": args},
            "goog:loggingPrefs": {"browser": "ALL"},
        }}});
        let answer = try_request_within(
            &self.addr,
            ("POST", "/session"),
            Some(&capabilities.to_string()),
            &[],
            Duration::from_secs(300),
        )
        .expect("chromedriver answers");
        let value = answer.json()["value"].clone();
        let id = value["sessionId"]
            .as_str()
            .unwrap_or_else(|| panic!("no session: {value}"))
            .to_string();
        Session { driver: self, id }
    }
}

impl Drop for Driver {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// One browser session, closed when dropped.
pub struct Session<'d> {
    driver: &'d Driver,
    id: String,
}

impl Session<'_> {
    fn command(&self, method: &str, path: &str, body: Option<Value>) -> Value {
        self.try_command(method, path, body)
            .unwrap_or_else(|e| panic!("{e}"))
    }

    /// A WebDriver command; its failure (no answer, or an answer other than 200) as a
    /// message instead of a panic.
    fn try_command(&self, method: &str, path: &str, body: Option<Value>) -> Result<Value, String> {
        let body = body.map(|b| b.to_string());
        let path = format!("/session/{}{path}", self.id);
        // A command waits as long as the browser needs (a page busy on a loaded machine
        // answers late); how fast the page is, is measured by `cargo bench --bench page`.
        let patience = Duration::from_secs(300);
        let answer = try_request_within(
            &self.driver.addr,
            (method, &path),
            body.as_deref(),
            &[],
            patience,
        )
        .map_err(|e| format!("{method} {path}: {e}"))?;
        let value = answer.json()["value"].clone();
        if answer.status == 200 {
            Ok(value)
        } else {
            Err(format!("{method} {path}: {} {value}", answer.status))
        }
    }

    /// Opens `url`.
    pub fn goto(&self, url: &str) {
        self.command("POST", "/url", Some(json!({ "url": url })));
    }

    /// Runs `script` in the page (`return ...` gives its value).
    pub fn execute(&self, script: &str, args: Value) -> Value {
        self.command(
            "POST",
            "/execute/sync",
            Some(json!({"script": script, "args": args})),
        )
    }

    /// Waits until `script` returns something truthy, and returns it.
    ///
    /// A page that is not ready counts as "not yet", never as a failure: a script that
    /// throws (`window.whitted` not defined yet, right after a navigation) or a command
    /// the browser refuses while it loads the page is tried again. Only the deadline
    /// fails the wait, with the last thing the script returned or threw and what the page
    /// shows.
    pub fn wait_for(&self, what: &str, script: &str, timeout: Duration) -> Value {
        let guarded = guard_script(script);
        let start = Instant::now();
        loop {
            let last = match self.try_command(
                "POST",
                "/execute/sync",
                Some(json!({"script": guarded, "args": []})),
            ) {
                Ok(value) => match value.get(NOT_READY) {
                    Some(thrown) => format!("the script threw {thrown}"),
                    None if truthy(&value) => return value,
                    None => format!("the script returned {value}"),
                },
                Err(refused) => format!("the browser refused the script: {refused}"),
            };
            if start.elapsed() > timeout {
                let page = self
                    .try_command(
                        "POST",
                        "/execute/sync",
                        Some(json!({"script": "return [document.body ? document.body.innerText.slice(0, 1500) : '',
                             JSON.stringify(window.whitted || null).slice(0, 1500)]", "args": []})),
                    )
                    .unwrap_or_else(Value::String);
                panic!(
                    "timed out after {timeout:?} waiting for {what}; last, {last}; the page shows {page}"
                );
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    /// The first element matching a CSS selector.
    pub fn find(&self, css: &str) -> String {
        let value = self.command(
            "POST",
            "/element",
            Some(json!({"using": "css selector", "value": css})),
        );
        value[ELEMENT].as_str().expect("an element").to_string()
    }

    /// Clicks an element at its centre.
    pub fn click(&self, element: &str) {
        self.command(
            "POST",
            &format!("/element/{element}/click"),
            Some(json!({})),
        );
    }

    /// Clicks at `(x, y)` CSS pixels of the window's viewport.
    pub fn click_in_window(&self, x: i64, y: i64) {
        self.command(
            "POST",
            "/actions",
            Some(json!({"actions": [{
                "type": "pointer", "id": "mouse", "parameters": {"pointerType": "mouse"},
                "actions": [
                    {"type": "pointerMove", "duration": 0, "origin": "viewport", "x": x, "y": y},
                    {"type": "pointerDown", "button": 0},
                    {"type": "pointerUp", "button": 0},
                ],
            }]})),
        );
        self.command("DELETE", "/actions", None);
    }

    /// Moves the mouse to `(dx, dy)` CSS pixels from an element's centre, without a click.
    pub fn hover_at(&self, element: &str, dx: i64, dy: i64) {
        self.command(
            "POST",
            "/actions",
            Some(json!({"actions": [{
                "type": "pointer", "id": "mouse", "parameters": {"pointerType": "mouse"},
                "actions": [
                    {"type": "pointerMove", "duration": 0, "origin": {ELEMENT: element}, "x": dx, "y": dy},
                ],
            }]})),
        );
        self.command("DELETE", "/actions", None);
    }

    /// Presses keys on whatever has the focus (`\u{E004}` Tab, `\u{E007}` Enter,
    /// `\u{E012}`–`\u{E015}` the arrows left, up, right, down).
    pub fn keys(&self, text: &str) {
        let mut actions = Vec::new();
        for c in text.chars() {
            actions.push(json!({"type": "keyDown", "value": c.to_string()}));
            actions.push(json!({"type": "keyUp", "value": c.to_string()}));
        }
        self.command(
            "POST",
            "/actions",
            Some(json!({"actions": [{"type": "key", "id": "keyboard", "actions": actions}]})),
        );
        self.command("DELETE", "/actions", None);
    }

    /// Resizes the window (its outer size).
    pub fn set_size(&self, width: u32, height: u32) {
        self.command(
            "POST",
            "/window/rect",
            Some(json!({"width": width, "height": height})),
        );
    }

    /// Opens a new tab and returns its handle.
    pub fn new_tab(&self) -> String {
        let value = self.command("POST", "/window/new", Some(json!({"type": "tab"})));
        value["handle"]
            .as_str()
            .expect("a window handle")
            .to_string()
    }

    /// The handle of the current tab.
    pub fn tab(&self) -> String {
        self.command("GET", "/window", None)
            .as_str()
            .expect("a window handle")
            .to_string()
    }

    /// Switches to the tab `handle`.
    pub fn switch_to(&self, handle: &str) {
        self.command("POST", "/window", Some(json!({ "handle": handle })));
    }

    /// Closes the current tab.
    pub fn close_tab(&self) {
        self.command("DELETE", "/window", None);
    }

    /// Empties an input.
    pub fn clear(&self, element: &str) {
        self.command(
            "POST",
            &format!("/element/{element}/clear"),
            Some(json!({})),
        );
    }

    /// Types `text` into an element (`\u{E004}` is Tab, `\u{E014}` the right arrow).
    pub fn send_keys(&self, element: &str, text: &str) {
        self.command(
            "POST",
            &format!("/element/{element}/value"),
            Some(json!({ "text": text })),
        );
    }

    /// The text of an element, as shown.
    pub fn text(&self, element: &str) -> String {
        self.command("GET", &format!("/element/{element}/text"), None)
            .as_str()
            .unwrap_or("")
            .to_string()
    }

    /// A PNG of the window (or of one element).
    pub fn screenshot(&self, element: Option<&str>) -> Vec<u8> {
        let path = match element {
            Some(e) => format!("/element/{e}/screenshot"),
            None => "/screenshot".into(),
        };
        let value = self.command("GET", &path, None);
        base64(value.as_str().expect("base64 PNG"))
    }

    /// The browser console's messages since the last call.
    pub fn console(&self) -> Vec<Value> {
        self.command("POST", "/se/log", Some(json!({"type": "browser"})))
            .as_array()
            .cloned()
            .unwrap_or_default()
    }
}

impl Drop for Session<'_> {
    fn drop(&mut self) {
        let path = format!("/session/{}", self.id);
        let _ = try_request(&self.driver.addr, "DELETE", &path, None, &[]);
    }
}

/// The key under which a guarded script reports what it threw.
const NOT_READY: &str = "whitted-wait-not-ready";

/// `script` (a function body that may `return`) wrapped so that an exception comes back
/// as `{NOT_READY: message}` instead of failing the WebDriver command.
fn guard_script(script: &str) -> String {
    format!(
        "try {{ return (function () {{ {script}\n }}).call(this); }} \
         catch (e) {{ return {{ '{NOT_READY}': String(e && e.message || e) }}; }}"
    )
}

/// JavaScript's truthiness of a returned value, as far as JSON shows it.
fn truthy(value: &Value) -> bool {
    !matches!(value, Value::Null | Value::Bool(false)) && value != &json!(0) && value != &json!("")
}

/// Decodes standard base64.
pub fn base64(text: &str) -> Vec<u8> {
    let value = |c: u8| -> Option<u32> {
        Some(match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => return None,
        } as u32)
    };
    let digits: Vec<u32> = text.bytes().filter_map(value).collect();
    let mut out = Vec::with_capacity(digits.len() * 3 / 4);
    for chunk in digits.chunks(4) {
        let n = chunk.iter().fold(0u32, |acc, &d| acc << 6 | d) << (6 * (4 - chunk.len()));
        let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
        out.extend_from_slice(&bytes[..chunk.len().saturating_sub(1)]);
    }
    out
}

/// Where the browser test writes its screenshots: `target/browser/`.
pub fn screenshot_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(
        || Path::new(env!("CARGO_MANIFEST_DIR")).join("target"),
        PathBuf::from,
    );
    let dir = target.join("browser");
    std::fs::create_dir_all(&dir).expect("target/browser");
    dir
}

#[cfg(test)]
mod tests {
    #[test]
    fn base64_decodes() {
        assert_eq!(super::base64("aGVsbG8="), b"hello");
        assert_eq!(super::base64("aGk="), b"hi");
        assert_eq!(super::base64("YWJj"), b"abc");
    }
}
