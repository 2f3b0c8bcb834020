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

/// Writes `text` on standard output, as [`print_stdout`] does, but a failure other than a
/// reader that went away (a full disk, `> /dev/full`) is an error, for the command's exit
/// code.
///
/// # Errors
/// [`crate::ground::error::Error::Write`] naming standard output and why.
pub fn write_stdout(text: &str) -> crate::ground::error::Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(crate::ground::error::Error::Write {
                path: "standard output".into(),
                message: e.to_string(),
            })
        }
        _ => Ok(()),
    }
}

/// Prints `text` on standard output. A reader that went away (`whitted trace ... | head`)
/// is not an error: what it did not read is simply not printed.
pub fn print_stdout(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|()| out.flush());
}
