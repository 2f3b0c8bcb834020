//! A student's program whose stages are the reference's: `whitted::coursework::main` with
//! [`Robust`] as the type parameter, the way a generated project calls it with the
//! student's `Stages`. `cargo run --example reference_stages -- render --reference` is the
//! coursework's render with the reference's stages; the coursework guide compares its
//! instruction count with `whitted render`'s.

use std::process::ExitCode;

use whitted::coursework::Assignment;
use whitted::stages::kernels::Robust;

fn main() -> ExitCode {
    whitted::coursework::main(Assignment::Refraction, &Robust)
}
