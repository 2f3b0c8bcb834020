//! `whitted serve`: the ray-tree debugger in the browser.
//!
//! A small HTTP server (tiny_http: plain threads, no async runtime) serves a page built
//! into the binary and the JSON endpoints it uses ([`api`]). The page shows the render as
//! it progresses; a click on a pixel traces that pixel on demand and shows its ray tree,
//! the `explain` steps of the selected ray, the rays in a 3D view and the SVG slice.
//!
//! Limits, so that no request can take the server down:
//! - it listens on 127.0.0.1 unless told otherwise, and then only answers requests whose
//!   `Host` is a loopback name, so that a web page elsewhere cannot reach it through a
//!   name that points here;
//! - it serves its embedded files and computed results only, and opens no path a request
//!   names (the scene file is the one given on the command line);
//! - every parameter is checked ([`query`], [`settings`]): a bad one is `400` with a JSON
//!   error;
//! - requests wait in a queue of [`QUEUE`] places for [`WORKERS`] threads; when the queue is
//!   full the answer is `503` at once;
//! - a tree is traced with at most `--max-tree-rays` rays, explained pruned to the rays
//!   around the one asked for, and drawn as SVG up to [`api::SVG_MAX_RAYS`] rays;
//! - a render replaces the one under way in its slot ([`frames`]);
//! - a handler that panics answers `500` and the server goes on.

pub mod api;
pub mod diff;
pub mod frames;
pub mod query;
pub mod settings;
pub mod state;
pub mod steps;

use std::net::{IpAddr, SocketAddr};
use std::path::PathBuf;
use std::sync::mpsc::{sync_channel, Receiver, TrySendError};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Instant;

use crate::ground::error::{Error, Result};
use crate::scene::LoadOptions;

use api::Reply;
use frames::Slot;
use query::ApiError;
use state::SceneState;

/// Threads answering requests.
pub const WORKERS: usize = 4;
/// Requests that may wait for a thread.
pub const QUEUE: usize = 64;
/// The longest URL answered.
pub const MAX_URL: usize = 4096;
/// The default `--max-tree-rays`: rays one tree request may trace.
pub const DEFAULT_TREE_MAX_RAYS: u64 = 20_000;

/// How to serve.
#[derive(Clone, Debug)]
pub struct Options {
    /// The scene file.
    pub scene: PathBuf,
    /// The address to listen on.
    pub host: IpAddr,
    /// The port; 0 picks a free one.
    pub port: u16,
    /// The scene's limits: its image size, the files it reads.
    pub load: LoadOptions,
    /// The ray budget of one tree request.
    pub tree_max_rays: u64,
}

/// What the handlers share.
#[derive(Debug)]
pub struct Context {
    /// The scene, reloaded when its file changes.
    pub state: Arc<SceneState>,
    /// The render slots.
    pub slots: [Slot; frames::SLOTS],
    /// The ray budget of one tree request.
    pub tree_max_rays: u64,
    /// True when only loopback `Host` names are answered.
    pub loopback_only: bool,
}

/// A running server.
#[derive(Debug)]
pub struct Running {
    /// Its address.
    pub addr: SocketAddr,
    /// The page's URL.
    pub url: String,
    /// What the handlers share.
    pub context: Arc<Context>,
    acceptor: std::thread::JoinHandle<()>,
}

impl Running {
    /// Serves until the process ends.
    pub fn join(self) {
        let _ = self.acceptor.join();
    }
}

/// Runs `answer`; a panic inside it becomes a `500` answer instead of ending the thread.
pub fn guarded(answer: impl FnOnce() -> Reply) -> Reply {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(answer)).unwrap_or_else(|_| {
        Reply::error(&ApiError::status(
            500,
            "internal error while answering this request; the server goes on",
        ))
    })
}

/// True when a `Host` header names this machine by a loopback name or address.
#[must_use]
pub fn is_loopback_host(host: &str) -> bool {
    let name = if let Some(rest) = host.strip_prefix('[') {
        rest.split(']').next().unwrap_or("")
    } else {
        host.rsplit_once(':').map_or(host, |(name, _)| name)
    };
    name.eq_ignore_ascii_case("localhost")
        || name.parse::<IpAddr>().is_ok_and(|ip| ip.is_loopback())
}

fn respond(ctx: &Context, request: tiny_http::Request) {
    let method = request.method().as_str().to_string();
    let url = request.url().to_string();
    let host = request
        .headers()
        .iter()
        .find(|h| h.field.equiv("Host"))
        .map(|h| h.value.as_str().to_string());
    let reply = if ctx.loopback_only && !host.as_deref().is_some_and(is_loopback_host) {
        Reply::error(&ApiError::status(
            403,
            "this server answers requests to 127.0.0.1 or localhost only",
        ))
    } else if url.len() > MAX_URL {
        Reply::error(&ApiError::status(
            414,
            format!("URLs are limited to {MAX_URL} bytes"),
        ))
    } else {
        guarded(|| api::handle(ctx, &method, &url))
    };
    send(request, &reply);
}

fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        414 => "URI Too Long",
        503 => "Service Unavailable",
        _ => "Internal Server Error",
    }
}

/// Writes `reply` as one HTTP/1.1 response in a single write.
///
/// Written in pieces (the status and headers, then the body), a response on a kept-alive
/// connection waits for the client's delayed acknowledgement of the first piece before
/// the last one leaves (Nagle's algorithm), some 40 ms per request; one write avoids that.
fn send(request: tiny_http::Request, reply: &Reply) {
    use std::io::Write;
    let mut headers = vec![
        ("Content-Type", reply.content_type),
        ("Cache-Control", "no-store"),
        ("X-Content-Type-Options", "nosniff"),
        ("Referrer-Policy", "no-referrer"),
    ];
    if reply.content_type.starts_with("text/html") {
        headers.push((
            "Content-Security-Policy",
            "default-src 'self'; img-src 'self' blob: data:; style-src 'self' 'unsafe-inline'; script-src 'self'; connect-src 'self'; frame-ancestors 'none'",
        ));
    }
    let head_only = request.method() == &tiny_http::Method::Head;
    let mut out = Vec::with_capacity(reply.body.len() + 400);
    let _ = write!(
        out,
        "HTTP/1.1 {} {}\r\n",
        reply.status,
        reason(reply.status)
    );
    for (field, value) in headers {
        let _ = write!(out, "{field}: {value}\r\n");
    }
    let _ = write!(out, "Content-Length: {}\r\n\r\n", reply.body.len());
    if !head_only {
        out.extend_from_slice(&reply.body);
    }
    let mut writer = request.into_writer();
    // A client that went away is not the server's problem.
    let _ = writer.write_all(&out).and_then(|()| writer.flush());
}

fn worker(ctx: Arc<Context>, queue: Arc<Mutex<Receiver<tiny_http::Request>>>) {
    loop {
        let next = queue.lock().unwrap_or_else(PoisonError::into_inner).recv();
        let Ok(request) = next else { return };
        respond(&ctx, request);
    }
}

/// Loads the scene, starts the render slots, the scene watcher and the server.
///
/// # Errors
/// The scene's error if it does not load; [`Error::Usage`] if the address cannot be
/// listened on or a thread cannot be started.
pub fn start(options: &Options) -> Result<Running> {
    let state = Arc::new(SceneState::load(&options.scene, options.load.clone())?);
    let thread_error = |e: std::io::Error| Error::Usage(format!("cannot start a thread: {e}"));
    let slots = [
        Slot::start(0).map_err(thread_error)?,
        Slot::start(1).map_err(thread_error)?,
    ];
    let server = tiny_http::Server::http((options.host, options.port)).map_err(|e| {
        Error::Usage(format!(
            "cannot listen on {}: {e}",
            SocketAddr::new(options.host, options.port)
        ))
    })?;
    let addr = server
        .server_addr()
        .to_ip()
        .ok_or_else(|| Error::Usage("the server has no IP address".into()))?;
    let context = Arc::new(Context {
        state: Arc::clone(&state),
        slots,
        tree_max_rays: options.tree_max_rays,
        loopback_only: options.host.is_loopback(),
    });
    state.watch();
    // The first render starts now, with the scene's own settings, so that it is there by
    // the time the page asks for it.
    let snapshot = state.snapshot();
    context.slots[0].render(frames::Job {
        scene: Arc::new(settings::Settings::default().apply(&snapshot.scene, u64::MAX)),
        settings: settings::Settings::default(),
        version: snapshot.version,
    });
    let (sender, receiver) = sync_channel::<tiny_http::Request>(QUEUE);
    let receiver = Arc::new(Mutex::new(receiver));
    for i in 0..WORKERS {
        let (ctx, queue) = (Arc::clone(&context), Arc::clone(&receiver));
        std::thread::Builder::new()
            .name(format!("http-{i}"))
            .spawn(move || worker(ctx, queue))
            .map_err(thread_error)?;
    }
    let acceptor = std::thread::Builder::new()
        .name("http-accept".into())
        .spawn(move || {
            for request in server.incoming_requests() {
                match sender.try_send(request) {
                    Ok(()) => {}
                    Err(TrySendError::Full(request)) => send(
                        request,
                        &Reply::error(&ApiError::status(
                            503,
                            "the server is busy; try again in a moment",
                        )),
                    ),
                    Err(TrySendError::Disconnected(_)) => return,
                }
            }
        })
        .map_err(thread_error)?;
    Ok(Running {
        addr,
        url: format!("http://{addr}/"),
        context,
        acceptor,
    })
}

/// Starts the server, prints its URL and serves until the process ends.
///
/// # Errors
/// As [`start`].
pub fn run(options: &Options, open: bool) -> Result<()> {
    let started = Instant::now();
    let running = start(options)?;
    if !options.host.is_loopback() {
        eprintln!(
            "warning: listening on {}: anyone who can reach this machine can use the server",
            running.addr
        );
    }
    crate::output::print_stdout(&format!(
        "whitted serve: {} at {} (ready in {:.0} ms; Ctrl-C stops)\n",
        options.scene.display(),
        running.url,
        started.elapsed().as_secs_f64() * 1000.0
    ));
    if open {
        open_browser(&running.url);
    }
    running.join();
    Ok(())
}

/// Asks the desktop to open `url` in the default browser.
fn open_browser(url: &str) {
    let opener = if cfg!(target_os = "macos") {
        "open"
    } else if cfg!(windows) {
        "explorer"
    } else {
        "xdg-open"
    };
    if let Err(e) = std::process::Command::new(opener)
        .arg(url)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
    {
        eprintln!("warning: cannot open a browser ({opener}: {e}); open {url} yourself");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_loopback_names_are_loopback() {
        for host in [
            "127.0.0.1:8080",
            "localhost:1",
            "LOCALHOST",
            "[::1]:80",
            "127.1.2.3",
        ] {
            assert!(is_loopback_host(host), "{host}");
        }
        for host in [
            "example.com",
            "evil.localhost.example:80",
            "192.168.1.2:80",
            "[fe80::1]:80",
            "",
        ] {
            assert!(!is_loopback_host(host), "{host}");
        }
    }

    #[test]
    fn a_panicking_handler_answers_500() {
        let reply = guarded(|| panic!("a bug"));
        assert_eq!(reply.status, 500);
        let body: serde_json::Value = serde_json::from_slice(&reply.body).unwrap();
        assert!(body["error"].as_str().unwrap().contains("internal error"));
        assert_eq!(guarded(|| Reply::json(&1)).status, 200);
    }
}
