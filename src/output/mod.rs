//! Outputs: the PNG of a render, the ray tree as text, JSON, SVG and a page of its own
//! (HTML), statistics.
//! Every file is written atomically ([`atomic::write_atomic`]).

pub mod atomic;
pub mod html;
pub mod json;
pub mod mark;
pub mod png;
pub mod stats;
pub mod svg;
pub mod text;

/// Prints `text` on standard output. A reader that went away (`whitted trace ... | head`)
/// is not an error: what it did not read is simply not printed.
pub fn print_stdout(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|()| out.flush());
}
