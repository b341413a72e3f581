//! The `lumina` command line: flags are parsed here (clap), validated into
//! the library's types, and every failure leaves through one place, [`main`],
//! as one line on stderr and exit code 2 (`lumina batch` exits with 1 when
//! some of its objects failed, each recorded).

mod batch;
mod color;
mod explain;
mod export;
#[cfg(feature = "gpu")]
mod gpu;
mod outputs;
mod pictures;
mod render;
mod timing;
#[cfg(feature = "viewer")]
mod view;

use clap::{Parser, Subcommand};
use std::fmt;
use std::io::{self, Write};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

#[derive(Debug, Parser)]
#[command(name = "lumina", version, about = "A renderer of light in images")]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Convert colors between models and interpolate in a model.
    #[command(subcommand)]
    Color(color::ColorCommand),
    /// Render a scene file or a bare mesh to PNG.
    Render(render::RenderArgs),
    /// Render many objects from many views each, for datasets: images,
    /// camera files, resumable, sharded for Slurm arrays and Kubernetes
    /// Indexed Jobs (docs/BATCH.md).
    Batch(batch::BatchArgs),
    /// The shading models side by side, labelled, on one sheet.
    Compare(pictures::CompareArgs),
    /// The luminance along one image row for each shading model.
    Profile(pictures::ProfileArgs),
    /// Frames orbiting the model, and optionally an animated GIF or PNG.
    Turntable(pictures::TurntableArgs),
    /// Write a scene's surfaces as OBJ meshes and the scene naming them, to
    /// render with lumina or any other renderer.
    Export(export::ExportArgs),
    /// The scene in a window: turn it with the mouse, change the shading
    /// and lighting with keys, save what you see (needs a build with
    /// `--features viewer`).
    View(ViewArgs),
    /// What this lumina can draw with: its CPU kernels, and the GPU
    /// adapters it finds.
    Info,
}

/// A failure that ends the command: printed as `lumina: error: …`.
#[derive(Debug)]
pub enum CliError {
    Message(String),
    /// Standard output was closed by the reader (`lumina … | head`): not
    /// an error of ours, so the command ends quietly.
    BrokenPipe,
}

impl CliError {
    pub(crate) fn msg(text: impl Into<String>) -> Self {
        CliError::Message(text.into())
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Message(m) => f.write_str(m),
            CliError::BrokenPipe => f.write_str("broken pipe"),
        }
    }
}

impl From<io::Error> for CliError {
    fn from(e: io::Error) -> Self {
        if e.kind() == io::ErrorKind::BrokenPipe { CliError::BrokenPipe } else { CliError::msg(e.to_string()) }
    }
}

impl From<crate::color::LiteralError> for CliError {
    fn from(e: crate::color::LiteralError) -> Self {
        CliError::msg(e.to_string())
    }
}

#[cfg(feature = "viewer")]
use view::ViewArgs;
#[cfg(feature = "viewer")]
fn view_cmd(args: ViewArgs) -> Result<(), CliError> {
    view::run(args)
}

/// Without the feature, `lumina view` takes any arguments and says how to
/// build it.
#[cfg(not(feature = "viewer"))]
#[derive(Debug, clap::Args)]
struct ViewArgs {
    #[arg(trailing_var_arg = true, allow_hyphen_values = true, hide = true)]
    rest: Vec<String>,
}
#[cfg(not(feature = "viewer"))]
fn view_cmd(_: ViewArgs) -> Result<(), CliError> {
    Err(CliError::msg(
        "this lumina was built without the viewer: build it with `cargo build --release --features viewer`",
    ))
}

/// `lumina info`.
fn info() -> Result<(), CliError> {
    let mut out = format!("lumina {}\n", env!("CARGO_PKG_VERSION"));
    let kernels = if crate::wide::has_avx512_kernels() {
        "AVX-512 and AVX2"
    } else if crate::wide::has_avx2() {
        "AVX2"
    } else {
        "baseline (no AVX2)"
    };
    out +=
        &format!("cpu: {} threads, {kernels} kernels\n", std::thread::available_parallelism().map_or(1, |n| n.get()));
    #[cfg(feature = "gpu")]
    {
        out += "gpu adapters:\n";
        out += &gpu::adapters();
    }
    #[cfg(not(feature = "gpu"))]
    {
        out += "gpu: not built (cargo build --release --features gpu)\n";
    }
    io::stdout().lock().write_all(out.as_bytes())?;
    Ok(())
}

/// Prints a warning: something the user should know that does not stop the
/// command.
pub(crate) fn warn(msg: impl fmt::Display) {
    eprintln!("lumina: warning: {msg}");
}

/// Set by Ctrl-C (SIGINT), SIGTERM or SIGHUP.
pub(crate) static INTERRUPTED: AtomicBool = AtomicBool::new(false);
/// Set by commands that stop cleanly on Ctrl-C themselves (turntable);
/// otherwise the process ends at once, outside any file write.
pub(crate) static STOPS_ON_INTERRUPT: AtomicBool = AtomicBool::new(false);

/// Exit status of an interrupted command (128 + SIGINT).
pub(crate) const INTERRUPTED_EXIT: u8 = 130;

pub fn main() -> ExitCode {
    // SAFETY: no other thread exists yet.
    #[cfg(feature = "gpu")]
    unsafe {
        crate::gpu::quiet_loader()
    };
    let cli = Cli::parse();
    let _ = ctrlc::set_handler(|| {
        INTERRUPTED.store(true, Ordering::SeqCst);
        if !STOPS_ON_INTERRUPT.load(Ordering::SeqCst) {
            // Wait for a file being written to be complete and in place.
            let _writing = crate::output::WRITE_LOCK.lock();
            eprintln!("lumina: interrupted");
            std::process::exit(i32::from(INTERRUPTED_EXIT));
        }
    });
    let result = match cli.command {
        Command::Color(cmd) => color::run(cmd),
        Command::Render(args) => render::run(args),
        Command::Batch(args) => match batch::run(args) {
            Ok(true) => Ok(()),
            // Some object failed: recorded, and said by the exit code.
            Ok(false) => return ExitCode::from(1),
            Err(e) => Err(e),
        },
        Command::Compare(args) => pictures::compare(args),
        Command::Profile(args) => pictures::profile_cmd(args),
        Command::Turntable(args) => pictures::turntable(args),
        Command::Export(args) => export::run(args),
        Command::View(args) => view_cmd(args),
        Command::Info => info(),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::BrokenPipe) => ExitCode::SUCCESS,
        Err(e) if INTERRUPTED.load(Ordering::SeqCst) => {
            eprintln!("lumina: {e}");
            ExitCode::from(INTERRUPTED_EXIT)
        }
        Err(e) => {
            let _ = io::stdout().flush();
            eprintln!("lumina: error: {e}");
            ExitCode::from(2)
        }
    }
}
