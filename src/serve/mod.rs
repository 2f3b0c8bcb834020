//! `whitted serve`: the ray-tree debugger in the browser.
//!
//! A small HTTP server (plain threads, no async runtime: [`http`]) serves a page built
//! into the binary and the JSON endpoints it uses ([`api`]). The page shows the render as
//! it progresses; a click on a pixel traces that pixel on demand and shows its ray tree,
//! the `explain` steps of the selected ray, the rays in a 3D view and the SVG slice.
//!
//! Limits, so that no request can take the server down and no other page can use it:
//! - it listens on 127.0.0.1 unless told otherwise, and then only answers requests whose
//!   `Host` is a loopback name, so that a web page elsewhere cannot reach it through a
//!   name that points here;
//! - every API request must carry the token of a page session ([`session`]): the page has
//!   it, a page on another origin cannot read it; requests that change something (`POST`)
//!   must also come from this origin (`Origin`, `Sec-Fetch-Site`); both hold with
//!   `--host 0.0.0.0` too;
//! - it serves its embedded files and computed results only, and opens no path a request
//!   names (the scene file is the one given on the command line);
//! - every parameter is checked ([`query`], [`settings`]): a bad one is `400` with a JSON
//!   error;
//! - each connection has a thread of its own, at most [`MAX_CONNECTIONS`], with timeouts
//!   to send its request and to take its answer and a bound on its body ([`http`]), so that
//!   slow or stuck clients hold only their own thread;
//! - costly requests take turns, the page session with the fewest under way first
//!   ([`gate`]);
//! - a tree is traced with at most `--max-tree-rays` rays, sent pruned to
//!   [`api::MAX_TREE_BYTES`] (deeper branches are sent when opened), its steps folded (the
//!   objects a ray missed are counted, and listed on demand), and drawn as SVG up to
//!   [`api::SVG_MAX_RAYS`] rays;
//! - a render replaces the one under way in its slot ([`frames`]), and each page session
//!   has its own slots;
//! - a handler that panics answers `500` and the server goes on.

pub mod api;
pub mod diff;
pub mod frames;
pub mod gate;
pub mod http;
pub mod query;
pub mod session;
pub mod settings;
pub mod state;
pub mod steps;

use std::net::{IpAddr, SocketAddr, TcpListener, TcpStream};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;

use crate::ground::error::{Error, Result};
use crate::scene::LoadOptions;

use api::Reply;
use query::ApiError;
use session::{Session, Sessions};
use state::SceneState;

/// The most connections served at once; one more is answered `503` and closed.
pub const MAX_CONNECTIONS: usize = 64;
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
    /// The open page sessions, each with its render slots.
    pub sessions: Sessions,
    /// The turns of costly requests.
    pub gate: gate::Gate,
    /// The ray budget of one tree request.
    pub tree_max_rays: u64,
    /// True when only loopback `Host` names are answered.
    pub loopback_only: bool,
    /// What one connection may take.
    pub limits: http::Limits,
    /// The accelerator of the scene's last version, built once for every request.
    pub accel: std::sync::Mutex<Option<(u64, crate::tracer::SharedAccel)>>,
    connections: AtomicUsize,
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

/// Whether a request that changes something comes from the page itself: its `Origin`,
/// when the browser sends one, is this server's (`http://` and the `Host` asked for), and
/// its `Sec-Fetch-Site`, when sent, is `same-origin` (or `none`, typed by the user).
///
/// # Errors
/// The sentence the `403` answer carries.
pub fn same_origin(
    origin: Option<&str>,
    fetch_site: Option<&str>,
    host: Option<&str>,
) -> std::result::Result<(), String> {
    if let Some(site) = fetch_site {
        if !site.eq_ignore_ascii_case("same-origin") && !site.eq_ignore_ascii_case("none") {
            return Err(format!(
                "this request comes from another site (Sec-Fetch-Site: {site}); only the page itself may change a render"
            ));
        }
    }
    if let Some(origin) = origin {
        let ours = host.map(|h| format!("http://{h}"));
        if !ours.is_some_and(|o| o.eq_ignore_ascii_case(origin)) {
            return Err(format!(
                "this request comes from {origin}, not from this server's page; only the page itself may change a render"
            ));
        }
    }
    Ok(())
}

/// The page's HTML with its session's token, or why no session was opened.
fn open_page(ctx: &Context, request: &http::Request) -> Reply {
    // Only a top-level page opens a session: an `<img>` or `fetch` of `/` from another
    // page would otherwise end the user's session (the oldest is dropped past the limit).
    let dest = request.header("sec-fetch-dest");
    if dest.is_some_and(|d| !d.eq_ignore_ascii_case("document")) {
        return Reply::error(&ApiError::status(
            403,
            "the page opens only as a page of its own",
        ));
    }
    match ctx.sessions.open() {
        Ok(session) => {
            start_first_render(ctx, &session);
            api::page(&session.token)
        }
        Err(e) => Reply::error(&ApiError::status(
            503,
            format!("cannot open a page session: {e}"),
        )),
    }
}

/// Starts a session's first render, with the scene's own settings, so that it is under
/// way by the time the page asks for it.
fn start_first_render(ctx: &Context, session: &Session) {
    let snapshot = ctx.state.snapshot();
    session.slots[0].render(frames::Job {
        scene: Arc::new(settings::Settings::default().apply(&snapshot.scene, u64::MAX)),
        settings: settings::Settings::default(),
        version: snapshot.version,
    });
}

/// Answers one request.
#[must_use]
pub fn respond(ctx: &Context, request: &http::Request) -> Reply {
    let host = request.header("host");
    let refuse = |status, why: String| Reply::error(&ApiError::status(status, why));
    if ctx.loopback_only && !host.is_some_and(is_loopback_host) {
        return refuse(
            403,
            "this server answers requests to 127.0.0.1 or localhost only".into(),
        );
    }
    if request.url.len() > MAX_URL {
        return refuse(414, format!("URLs are limited to {MAX_URL} bytes"));
    }
    let path = request.url.split('?').next().unwrap_or("");
    if path == "/" && (request.method == "GET" || request.method == "HEAD") {
        return guarded(|| open_page(ctx, request));
    }
    if !path.starts_with("/api/") {
        return guarded(|| api::asset(&request.method, path));
    }
    let token = request.header(session::HEADER).unwrap_or("");
    let Some(session) = ctx.sessions.get(token) else {
        let why = if token.is_empty() {
            "this request has no page session token: the API answers the page that this server serves (open it again)"
        } else {
            "this page's session has ended (too many pages were opened since): reload the page"
        };
        return Reply::error_with(&ApiError::status(403, why), "session");
    };
    if request.method != "GET" && request.method != "HEAD" {
        if let Err(why) = same_origin(
            request.header("origin"),
            request.header("sec-fetch-site"),
            host,
        ) {
            return refuse(403, why);
        }
    }
    let replacing = request.header("x-whitted-replace").is_some();
    guarded(|| api::handle(ctx, &session, &request.method, &request.url, replacing))
}

/// Writes `reply` as one HTTP/1.1 response; false if the client did not take it.
fn send(stream: &mut TcpStream, method: &str, reply: &Reply, close: bool, ctx: &Context) -> bool {
    use std::io::Write;
    let mut headers = vec![
        ("Content-Type", reply.content_type),
        ("Cache-Control", "no-store"),
        ("X-Content-Type-Options", "nosniff"),
        ("Referrer-Policy", "no-referrer"),
        ("Connection", if close { "close" } else { "keep-alive" }),
    ];
    if reply.content_type.starts_with("text/html") {
        headers.push((
            "Content-Security-Policy",
            "default-src 'self'; img-src 'self' blob: data:; style-src 'self' 'unsafe-inline'; script-src 'self'; connect-src 'self'; frame-ancestors 'none'",
        ));
    }
    let mut out = Vec::with_capacity(reply.body.len() + 400);
    let _ = write!(
        out,
        "HTTP/1.1 {} {}\r\n",
        reply.status,
        http::reason(reply.status)
    );
    for (field, value) in headers {
        let _ = write!(out, "{field}: {value}\r\n");
    }
    let _ = write!(out, "Content-Length: {}\r\n\r\n", reply.body.len());
    if method != "HEAD" {
        out.extend_from_slice(&reply.body);
    }
    http::write_all(stream, &out, ctx.limits.write_timeout)
}

/// Serves one connection: its requests in turn, until it closes, breaks a limit or times
/// out.
fn serve_connection(ctx: &Context, mut stream: TcpStream) {
    let _ = stream.set_nodelay(true);
    let mut buffer = Vec::new();
    loop {
        match http::read_request(&mut stream, &mut buffer, &ctx.limits) {
            Ok(request) => {
                let reply = respond(ctx, &request);
                let close = !request.keep_alive;
                if !send(&mut stream, &request.method, &reply, close, ctx) || close {
                    return;
                }
            }
            Err(http::ReadError::Closed) => return,
            Err(http::ReadError::Refused(status, why)) => {
                let reply = Reply::error(&ApiError::status(status, why));
                let _ = send(&mut stream, "GET", &reply, true, ctx);
                return;
            }
        }
    }
}

/// Counts a connection while it is served.
struct Counted<'c>(&'c AtomicUsize);

impl Drop for Counted<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

fn accept(ctx: &Arc<Context>, listener: &TcpListener) {
    for stream in listener.incoming() {
        let Ok(mut stream) = stream else { continue };
        if ctx.connections.fetch_add(1, Ordering::SeqCst) >= MAX_CONNECTIONS {
            ctx.connections.fetch_sub(1, Ordering::SeqCst);
            let busy = Reply::error(&ApiError::status(
                503,
                "the server has too many connections open; try again in a moment",
            ));
            let _ = send(&mut stream, "GET", &busy, true, ctx);
            continue;
        }
        let worker = Arc::clone(ctx);
        let spawned = std::thread::Builder::new()
            .name("http-connection".into())
            .spawn(move || {
                let _counted = Counted(&worker.connections);
                serve_connection(&worker, stream);
            });
        if spawned.is_err() {
            ctx.connections.fetch_sub(1, Ordering::SeqCst);
        }
    }
}

/// Builds the accelerator of the scene as loaded, shared by the trees the page asks
/// for, so that the first click does not wait for it (seconds on a scene of thousands of
/// objects).
fn build_accel(ctx: &Context) {
    let snapshot = ctx.state.snapshot();
    let settings = settings::Settings::default();
    let scene = settings.apply(&snapshot.scene, ctx.tree_max_rays);
    let _ = api::tracer(ctx, &settings, &scene, snapshot.version).accelerator();
}

/// Loads the scene, starts the scene watcher and the server.
///
/// # Errors
/// The scene's error if it does not load; [`Error::Usage`] if the address cannot be
/// listened on or a thread cannot be started.
pub fn start(options: &Options) -> Result<Running> {
    let state = Arc::new(SceneState::load(&options.scene, options.load.clone())?);
    let thread_error = |e: std::io::Error| Error::Usage(format!("cannot start a thread: {e}"));
    let at = SocketAddr::new(options.host, options.port);
    let listener =
        TcpListener::bind(at).map_err(|e| Error::Usage(format!("cannot listen on {at}: {e}")))?;
    let addr = listener
        .local_addr()
        .map_err(|e| Error::Usage(format!("the server has no address: {e}")))?;
    let context = Arc::new(Context {
        state: Arc::clone(&state),
        sessions: Sessions::default(),
        gate: gate::Gate::default(),
        tree_max_rays: options.tree_max_rays,
        loopback_only: options.host.is_loopback(),
        limits: http::Limits::default(),
        accel: std::sync::Mutex::new(None),
        connections: AtomicUsize::new(0),
    });
    state.watch();
    let warm = Arc::clone(&context);
    std::thread::Builder::new()
        .name("accel-build".into())
        .spawn(move || build_accel(&warm))
        .map_err(thread_error)?;
    let ctx = Arc::clone(&context);
    let acceptor = std::thread::Builder::new()
        .name("http-accept".into())
        .spawn(move || accept(&ctx, &listener))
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
    fn only_the_pages_own_origin_may_change_a_render() {
        let host = Some("127.0.0.1:8017");
        assert!(
            same_origin(None, None, host).is_ok(),
            "a script sends neither"
        );
        assert!(same_origin(Some("http://127.0.0.1:8017"), Some("same-origin"), host).is_ok());
        assert!(same_origin(Some("HTTP://LOCALHOST:8017"), None, Some("localhost:8017")).is_ok());
        for (origin, site) in [
            (Some("http://127.0.0.1:9000"), None),
            (Some("http://localhost:8017"), None),
            (Some("null"), None),
            (None, Some("same-site")),
            (None, Some("cross-site")),
            (Some("http://127.0.0.1:8017"), Some("same-site")),
        ] {
            assert!(
                same_origin(origin, site, host).is_err(),
                "{origin:?} {site:?}"
            );
        }
        assert!(same_origin(Some("http://0.0.0.0:8017"), None, None).is_err());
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
