//! `whitted serve` over HTTP, as the page and a script use it: the answers agree with the
//! command line, bad parameters get a 400 with a JSON error, nothing outside the built-in
//! files and the computed results is served, and 50 requests at once are all answered.

mod support;

use std::path::Path;
use std::sync::{Arc, Barrier};

use support::{scratch, try_request, whitted, Served};

fn glass() -> Served {
    Served::start(Path::new("scenes/glass-cube.json"), &[])
}

#[test]
fn the_tree_is_the_one_whitted_trace_writes() {
    let server = glass();
    let dir = scratch("serve-tree");
    let json = dir.join("tree.json");
    let out = whitted(&[
        "trace",
        "scenes/glass-cube.json",
        "--pixel",
        "160,60",
        "--max-depth",
        "5",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let cli: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let answer = server.get("/api/tree?x=160&y=60&max_depth=5");
    assert_eq!(answer.status, 200);
    assert_eq!(answer.header("content-type"), Some("application/json"));
    let served = answer.json();
    assert_eq!(served["tree"], cli, "the same tree, number for number");
    let count = |n: &serde_json::Value| -> usize {
        fn walk(n: &serde_json::Value) -> usize {
            1 + n["children"]
                .as_array()
                .unwrap()
                .iter()
                .map(walk)
                .sum::<usize>()
        }
        n["samples"].as_array().unwrap().iter().map(walk).sum()
    };
    assert_eq!(served["nodes"].as_u64(), Some(count(&cli) as u64));
    // Each node's line is the text tree's line.
    let text = String::from_utf8_lossy(
        &whitted(&[
            "trace",
            "scenes/glass-cube.json",
            "--pixel",
            "160,60",
            "--max-depth",
            "5",
        ])
        .stdout,
    )
    .into_owned();
    for info in served["info"].as_array().unwrap() {
        let line = info["line"].as_str().unwrap();
        assert!(text.contains(line), "{line}");
    }
}

#[test]
fn the_compare_views_diff_is_the_one_whitted_diff_finds() {
    let server = glass();
    let dir = scratch("serve-diff");
    let tree = |name: &str, depth: &str| {
        let json = dir.join(name);
        let out = whitted(&[
            "trace",
            "scenes/glass-cube.json",
            "--pixel",
            "160,60",
            "--max-depth",
            depth,
            "--json",
            json.to_str().unwrap(),
        ]);
        assert!(out.status.success());
        json
    };
    let (a, b) = (tree("a.json", "5"), tree("b.json", "2"));
    let out = whitted(&[
        "diff",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(1), "the trees differ");
    let cli: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let answer = server.get("/api/diff?x=160&y=60&max_depth=5&b.max_depth=2");
    assert_eq!(answer.status, 200);
    let served = answer.json();
    let differences = cli["differences"].as_array().unwrap();
    assert_eq!(served["count"].as_u64(), Some(differences.len() as u64));
    assert_eq!(served["rays_compared"], cli["rays_compared"]);
    // The first quantity that differs, at the same ray, with the same values.
    let first = &served["first"];
    for key in ["path", "quantity", "a", "b", "a_id", "b_id"] {
        assert_eq!(first[key], differences[0][key], "{key}");
    }
    assert_eq!(served["differences"][0], *first);
    // Nothing differs between a setting and itself.
    let same = server
        .get("/api/diff?x=160&y=60&max_depth=5&b.max_depth=5")
        .json();
    assert_eq!(same["count"], 0);
    assert!(same["first"].is_null());
    assert_eq!(same["nodes"][0], same["rays_compared"]);
}

#[test]
fn a_rays_steps_are_what_whitted_explain_ray_prints() {
    let server = glass();
    for ray in ["1", "4", "5", "22"] {
        let cli = whitted(&[
            "explain",
            "scenes/glass-cube.json",
            "--pixel",
            "160,60",
            "--ray",
            ray,
        ]);
        assert!(cli.status.success());
        let answer = server
            .get(&format!("/api/explain?x=160&y=60&node={ray}"))
            .json();
        assert_eq!(
            answer["text"].as_str().unwrap(),
            String::from_utf8_lossy(&cli.stdout),
            "#{ray}"
        );
        // The tree's answer carries the same steps.
        let tree = server
            .get(&format!("/api/tree?x=160&y=60&node={ray}"))
            .json();
        assert_eq!(tree["steps"]["text"], answer["text"], "#{ray}");
    }
    // A ray the tree does not have: 400 from /api/explain, the viewing ray's steps from
    // /api/tree (a page that keeps its selection while moving between pixels).
    let missing = server.get("/api/explain?x=160&y=60&node=999");
    assert_eq!(missing.status, 400);
    assert!(missing.json()["error"]
        .as_str()
        .unwrap()
        .contains("has no ray #999"));
    assert_eq!(
        server.get("/api/tree?x=160&y=60&node=999").json()["steps"]["node"],
        1
    );
}

#[test]
fn bad_parameters_are_a_400_with_a_json_error() {
    let server = glass();
    for (path, expected) in [
        ("/api/tree?x=320&y=0", "outside the 320×240 image"),
        ("/api/tree?x=-1&y=0", "not a whole number"),
        ("/api/tree?x=1", "\"y\" is missing"),
        (
            "/api/tree?x=1&y=1&max_depth=65",
            "max_depth = 65 is outside 1..=64",
        ),
        (
            "/api/tree?x=1&y=1&samples=17",
            "samples = 17 is outside 1..=16",
        ),
        ("/api/tree?x=1&y=1&effects=glow", "unknown effect \"glow\""),
        ("/api/tree?x=1&y=1&min_weight=2", "not a weight from 0 to 1"),
        (
            "/api/tree?x=1&y=1&kernels=fast",
            "kernels = \"fast\" is unknown",
        ),
        (
            "/api/tree?x=1&y=1&maxdepth=3",
            "unknown parameter \"maxdepth\", did you mean \"max_depth\"?",
        ),
        ("/api/tree?x=1&y=1&x=2", "given twice"),
        ("/api/aov?kind=colour", "kind = \"colour\" is unknown"),
        ("/api/image?slot=2", "slot = 2 is outside 0..=1"),
        (
            "/api/diff?x=1&y=1&b.samples=99",
            "b.samples = 99 is outside 1..=16",
        ),
    ] {
        let answer = server.get(path);
        assert_eq!(answer.status, 400, "{path}: {}", answer.text());
        assert_eq!(answer.header("content-type"), Some("application/json"));
        let error = answer.json()["error"].as_str().unwrap().to_string();
        assert!(error.contains(expected), "{path}: {error}");
    }
    let post_only = server.get("/api/render");
    assert_eq!(post_only.status, 405);
    let get_only = server.post("/api/tree?x=1&y=1");
    assert_eq!(get_only.status, 405);
}

#[test]
fn only_the_built_in_files_and_computed_results_are_served() {
    let server = glass();
    let page = server.get("/");
    assert_eq!(page.status, 200);
    assert!(page.text().contains("<title>whitted"));
    assert!(page
        .header("content-security-policy")
        .is_some_and(|p| p.contains("script-src 'self'")));
    for asset in [
        "/assets/app.js",
        "/assets/tree.js",
        "/assets/view3d.js",
        "/assets/style.css",
    ] {
        assert_eq!(server.get(asset).status, 200, "{asset}");
    }
    for path in [
        "/Cargo.toml",
        "/../Cargo.toml",
        "/assets/../Cargo.toml",
        "/assets/..%2f..%2fCargo.toml",
        "/%2e%2e/%2e%2e/etc/passwd",
        "/scenes/glass-cube.json",
        "/api/scene/../../Cargo.toml",
        "//etc/passwd",
    ] {
        let answer = server.get(path);
        assert_eq!(answer.status, 404, "{path}");
        let body = answer.text();
        assert!(
            !body.contains("[package]") && !body.contains("root:"),
            "{path}: {body}"
        );
    }
    // A request that names this server by another host is refused (a page elsewhere
    // cannot reach it through a name that points here).
    let foreign = try_request(
        &server.addr,
        "GET",
        "/api/status",
        None,
        &[("Host", "attacker.example")],
    )
    .unwrap();
    assert_eq!(foreign.status, 403);
    let local = server.send("GET", "/api/status", &[("Host", "localhost:1234")]);
    assert_eq!(local.status, 200);
}

#[test]
fn fifty_requests_at_once_are_all_answered() {
    let mut server = glass();
    server.render("");
    let paths: Vec<String> = (0..50)
        .map(|i| match i % 10 {
            0 => format!("/api/tree?x={}&y={}", 100 + i, 40 + i),
            1 => format!("/api/explain?x=160&y=60&node={}", 1 + i % 20),
            2 => "/api/status".into(),
            3 => "/api/image?slot=0".into(),
            4 => format!(
                "/api/aov?kind={}",
                ["depth", "rays", "tests", "object", "cuts"][i % 5]
            ),
            5 => "/api/scene".into(),
            6 => format!("/api/svg?x={}&y=60", 150 + i),
            7 => format!("/api/diff?x=160&y={}&b.max_depth=2", 50 + i),
            8 => "/api/tree?x=9999&y=0".into(),
            _ => format!(
                "/api/legend?kind={}",
                ["depth", "rays", "tests", "object", "cuts"][i % 5]
            ),
        })
        .collect();
    let barrier = Arc::new(Barrier::new(paths.len()));
    let threads: Vec<_> = paths
        .into_iter()
        .map(|path| {
            let (addr, barrier) = (server.addr.clone(), Arc::clone(&barrier));
            let token = server.token.clone();
            std::thread::spawn(move || {
                barrier.wait();
                let answer =
                    try_request(&addr, "GET", &path, None, &[("X-Whitted-Session", &token)])
                        .unwrap();
                (path, answer.status, answer.body.len())
            })
        })
        .collect();
    for thread in threads {
        let (path, status, length) = thread.join().expect("a request thread");
        let expected = if path.contains("9999") { 400 } else { 200 };
        assert_eq!(status, expected, "{path}");
        assert!(length > 0, "{path}");
    }
    assert!(server.running());
    assert_eq!(server.get("/api/status").status, 200);
}

#[test]
fn a_new_render_replaces_the_one_under_way() {
    let server = Served::start(Path::new("scenes/whitted-1980.json"), &[]);
    let first = server.post("/api/render?slot=0&samples=4").json();
    let second = server.post("/api/render?slot=0&max_depth=1").json();
    assert_eq!(
        second["generation"].as_u64(),
        first["generation"].as_u64().map(|g| g + 1)
    );
    let done = server.render("max_depth=2");
    assert_eq!(done["settings"]["max_depth"], 2);
    assert_eq!(done["rows_done"], done["height"]);
    // The image is the finished render, all rows opaque.
    let png = server.get("/api/image?slot=0");
    assert_eq!(png.header("content-type"), Some("image/png"));
    let image = image::load_from_memory(&png.body).unwrap().to_rgba8();
    assert_eq!(image.dimensions(), (320, 240));
    assert!(image.pixels().all(|p| p.0[3] == 255));
}

#[test]
fn the_cuts_view_counts_the_glass_cubes_total_internal_reflections() {
    // 13,483 of the 76,800 pixels of the glass cube have a ray that meets total internal
    // reflection (counted over `whitted render --trace-region` JSON Lines); 2,010 of them
    // are painted red, for max_depth, listed first, so the legend counts the 11,473 that
    // the view paints cyan.
    let server = glass();
    server.render("");
    let legend = server.get("/api/legend?kind=cuts").json();
    let tir = legend["entries"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["label"] == "total internal reflection")
        .unwrap();
    assert_eq!(tir["pixels"], 11473);
    let rays = server.get("/api/legend?kind=rays").json();
    let at = rays["scale"]["max_at"].as_array().unwrap().clone();
    let tree = server
        .get(&format!("/api/tree?x={}&y={}", at[0], at[1]))
        .json();
    let traced = tree["info"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|i| i["cut"].is_null())
        .count() as u64;
    assert_eq!(
        Some(traced),
        rays["scale"]["max"].as_u64(),
        "the costliest pixel's rays"
    );
}

/// A raw request without the page's token, with `headers`.
fn raw(server: &Served, method: &str, path: &str, headers: &[(&str, &str)]) -> support::Answer {
    try_request(&server.addr, method, path, None, headers).unwrap()
}

#[test]
fn the_api_answers_only_a_page_session_and_changes_come_only_from_its_origin() {
    let server = glass();
    // No token, a wrong one: 403, and no work done.
    let none = raw(&server, "GET", "/api/status", &[]);
    assert_eq!(none.status, 403);
    assert_eq!(none.json()["code"], "session");
    let wrong = raw(
        &server,
        "GET",
        "/api/tree?x=160&y=60",
        &[("X-Whitted-Session", "0123456789abcdef0123456789abcdef")],
    );
    assert_eq!(wrong.status, 403);
    assert!(wrong.json()["error"].as_str().unwrap().contains("reload"));
    // A no-cors POST from a page on another local origin: no token, refused.
    let cross = raw(
        &server,
        "POST",
        "/api/render?slot=0&samples=16&max_depth=64",
        &[
            ("Origin", "http://127.0.0.1:9"),
            ("Sec-Fetch-Site", "same-site"),
        ],
    );
    assert_eq!(cross.status, 403);
    // Even with the token, a state change must come from this origin.
    let origin = format!("http://{}", server.addr);
    for headers in [
        vec![("Origin", "http://127.0.0.1:9")],
        vec![("Origin", "null")],
        vec![("Sec-Fetch-Site", "cross-site")],
        vec![("Origin", origin.as_str()), ("Sec-Fetch-Site", "same-site")],
    ] {
        let answer = server.send("POST", "/api/render?slot=0&samples=16", &headers);
        assert_eq!(answer.status, 403, "{headers:?}: {}", answer.text());
    }
    let before = server.get("/api/status").json()["slots"][0]["generation"].clone();
    let ours = server.send(
        "POST",
        "/api/render?slot=0&max_depth=2",
        &[("Origin", &origin), ("Sec-Fetch-Site", "same-origin")],
    );
    assert_eq!(ours.status, 200, "{}", ours.text());
    let after = server.get("/api/status").json()["slots"][0]["generation"].clone();
    assert_eq!(after.as_u64(), before.as_u64().map(|g| g + 1));
    // An <img> or fetch of the page from elsewhere opens no session (it would push out
    // the user's); a page of its own does.
    let image = raw(&server, "GET", "/", &[("Sec-Fetch-Dest", "image")]);
    assert_eq!(image.status, 403);
    let page = raw(&server, "GET", "/", &[("Sec-Fetch-Dest", "document")]);
    assert_eq!(page.status, 200);
    let token = support::page_token(&page.text());
    assert_eq!(token.len(), 32);
    assert_ne!(token, server.token);
    assert!(
        page.header("set-cookie").is_none(),
        "the token is never a cookie"
    );
}

#[test]
fn listening_on_every_address_keeps_the_token_and_origin_rules() {
    let server = Served::start(
        Path::new("scenes/lessons/02-sphere.json"),
        &["--host", "0.0.0.0"],
    );
    assert_eq!(raw(&server, "GET", "/api/status", &[]).status, 403);
    assert_eq!(server.get("/api/status").status, 200);
    let cross = server.send(
        "POST",
        "/api/render?slot=0",
        &[("Origin", "http://192.168.1.9:8017")],
    );
    assert_eq!(cross.status, 403);
    assert_eq!(server.post("/api/render?slot=0").status, 200);
}

#[test]
fn each_page_session_has_its_own_renders() {
    let server = glass();
    let a = server.render("max_depth=3");
    let other = server.another();
    let b = other.render("max_depth=1");
    assert_eq!(b["settings"]["max_depth"], 1);
    let a_now = server.get("/api/status").json()["slots"][0].clone();
    assert_eq!(a_now["generation"], a["generation"]);
    assert_eq!(
        a_now["settings"]["max_depth"], 3,
        "B's render left A's alone"
    );
}

#[test]
fn slow_and_stuck_clients_leave_the_page_answered() {
    use std::io::Write;
    let server = glass();
    let started = std::time::Instant::now();
    // Four sockets that announce a 10 GiB body and send none: refused at once.
    let mut huge = Vec::new();
    for _ in 0..4 {
        let mut s = std::net::TcpStream::connect(&server.addr).unwrap();
        write!(
            s,
            "POST /api/render?slot=0 HTTP/1.1\r\nHost: {}\r\nX-Whitted-Session: {}\r\nContent-Length: 10737418240\r\n\r\n",
            server.addr, server.token
        )
        .unwrap();
        huge.push(s);
    }
    // Four that send half a request and stop, four that ask for costly trees and never
    // read their answers.
    let mut stuck = Vec::new();
    for i in 0..8 {
        let mut s = std::net::TcpStream::connect(&server.addr).unwrap();
        if i < 4 {
            write!(s, "GET /api/status HTTP/1.1\r\nHost: {}\r\n", server.addr).unwrap();
        } else {
            write!(
                s,
                "GET /api/tree?x={}&y=60&samples=16&aa=adaptive&aa_depth=4 HTTP/1.1\r\nHost: {}\r\nX-Whitted-Session: {}\r\n\r\n",
                150 + i,
                server.addr,
                server.token
            )
            .unwrap();
        }
        stuck.push(s);
    }
    let page = server.another();
    let t = std::time::Instant::now();
    assert_eq!(page.get("/api/status").status, 200);
    let tree = page.get("/api/tree?x=160&y=60");
    assert_eq!(tree.status, 200);
    println!(
        "with 12 slow clients: status and a click answered in {:.0} ms",
        t.elapsed().as_secs_f64() * 1000.0
    );
    for mut s in huge {
        use std::io::Read;
        s.set_read_timeout(Some(std::time::Duration::from_secs(5)))
            .unwrap();
        let mut head = [0u8; 12];
        s.read_exact(&mut head).unwrap();
        assert_eq!(&head, b"HTTP/1.1 413", "a huge body is refused at once");
    }
    assert!(started.elapsed() < std::time::Duration::from_secs(60));
    drop(stuck);
}
