//! `whitted serve`: the ray-tree debugger in the browser.

use std::net::IpAddr;
use std::path::PathBuf;

use clap::Args;

use crate::ground::error::Result;
use crate::scene::MAX_PIXELS;
use crate::serve::{Options, DEFAULT_TREE_MAX_RAYS};

/// `whitted serve`.
#[derive(Debug, Args)]
pub struct ServeArgs {
    /// The scene file (JSON); saving it reloads the page's scene.
    pub scene: PathBuf,
    /// The port to listen on; 0 picks a free one (the URL printed says which).
    #[arg(long, default_value_t = 8017)]
    pub port: u16,
    /// The address to listen on. The default, 127.0.0.1, is this machine only; any other
    /// address lets others on the network use the server (a warning says so).
    #[arg(long, default_value = "127.0.0.1")]
    pub host: IpAddr,
    /// Open the page in the default browser.
    #[arg(long)]
    pub open: bool,
    /// The largest image allowed, in pixels (width × height); default 4096×4096 = 16777216,
    /// at most 65536×65536 = 4294967296.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=crate::scene::MAX_PIXELS_LIMIT))]
    pub max_pixels: Option<u64>,
    /// The most rays one pixel's tree may trace when the page asks for it; branches
    /// beyond are cut with the outcome "budget".
    #[arg(long, default_value_t = DEFAULT_TREE_MAX_RAYS,
          value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    pub max_tree_rays: u64,
    /// The limits on the files the scene reads.
    #[command(flatten)]
    pub inputs: super::InputLimits,
}

/// Runs `whitted serve` until the process is stopped.
///
/// # Errors
/// A scene that does not load, an address that cannot be listened on.
pub fn run(args: &ServeArgs) -> Result<()> {
    crate::serve::run(
        &Options {
            scene: args.scene.clone(),
            host: args.host,
            port: args.port,
            load: args
                .inputs
                .load_options(args.max_pixels.unwrap_or(MAX_PIXELS)),
            tree_max_rays: args.max_tree_rays,
        },
        args.open,
    )
}
