//! `lumina color convert`, `mix`, `complement` and `ramp`.

use super::{CliError, warn};
use crate::color::{HueMethod, Model, Rgb, complement, mix, parse_components, parse_literal};
use clap::{Args, Subcommand};
use std::io::{self, BufRead, Write};

/// How far a converted color may stray outside the RGB cube before it is
/// reported: rounding in the CIE matrices moves the cube's faces by ~1e-15.
const GAMUT_EPS: f64 = 1e-9;

#[derive(Debug, Subcommand)]
pub(super) enum ColorCommand {
    /// Convert colors from one model to another. With no numbers, reads
    /// standard input: one color per line, three numbers separated by
    /// spaces or commas; blank lines and lines starting with '#' are skipped.
    Convert(ConvertArgs),
    /// Interpolate between two colors in a model.
    Mix(MixArgs),
    /// The complementary color: 1 - c in rgb and cmy, the hue turned by
    /// 180 degrees in hsv, hls and oklch.
    Complement(ComplementArgs),
    /// One gradient strip per model (and per hue method for hsv, hls and
    /// oklch) from C1 to C2, labelled, as a PNG.
    Ramp(RampArgs),
    /// A color model drawn as a solid: the RGB or CMY cube, the HSV
    /// hexcone, the HLS double hexcone, each point in its own color.
    Solid(SolidArgs),
    /// A chart of spectra over 360-830 nm, each with a swatch of its color.
    Spectrum(SpectrumArgs),
}

#[derive(Debug, Args)]
pub(super) struct SpectrumArgs {
    /// Spectra: a named illuminant (D65, D50, A, E, F2, F7, F11), a
    /// blackbody (2856K), or a CSV file of two columns (nm, value).
    #[arg(value_name = "SPECTRUM")]
    spectra: Vec<String>,
    /// The chart to write: .svg or .png.
    #[arg(short, long, value_name = "OUT.svg|png")]
    output: std::path::PathBuf,
    /// Also plot the CIE 1931 observer's x̄, ȳ, z̄.
    #[arg(long)]
    observer: bool,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub(super) enum SolidArg {
    Rgb,
    Cmy,
    Hsv,
    Hls,
}

#[derive(Debug, Args)]
pub(super) struct SolidArgs {
    /// The model: rgb, cmy, hsv or hls.
    #[arg(value_enum)]
    model: SolidArg,
    /// The PNG to write.
    #[arg(short, long, value_name = "OUT.png")]
    output: std::path::PathBuf,
    /// The image size.
    #[arg(long, value_name = "WxH", value_parser = super::render::parse_size, default_value = "600x600")]
    size: (u32, u32),
    /// The camera's angle around the vertical axis, in degrees.
    #[arg(long, value_name = "DEG", default_value_t = 35.0, allow_negative_numbers = true)]
    azimuth: f64,
    /// The camera's angle above the horizontal, in degrees (-90..=90).
    #[arg(long, value_name = "DEG", default_value_t = 25.0, allow_negative_numbers = true)]
    elevation: f64,
    /// Cut a quarter away so that the inside shows.
    #[arg(long)]
    cut: bool,
    /// Light the solid (by default each point shows its color as it is).
    #[arg(long)]
    lit: bool,
}

#[derive(Debug, Args)]
pub(super) struct RampArgs {
    /// First color: MODEL:a,b,c or #rrggbb.
    c1: String,
    /// Second color.
    c2: String,
    /// The PNG to write.
    #[arg(short, long, value_name = "OUT.png")]
    output: std::path::PathBuf,
    /// Width of each strip in pixels.
    #[arg(long, value_name = "W", default_value_t = 512, value_parser = clap::value_parser!(u32).range(2..=8192))]
    width: u32,
    /// Only this hue method for the polar models (default: all four).
    #[arg(long, value_name = "METHOD")]
    hue: Option<HueMethod>,
}

#[derive(Debug, Args)]
pub(super) struct ConvertArgs {
    /// Model of the input: rgb cmy yiq hsv hls linear xyz lab oklab oklch.
    #[arg(long, value_name = "M")]
    from: Model,
    /// Model of the output.
    #[arg(long, value_name = "M")]
    to: Model,
    /// Clamp results outside the RGB cube instead of warning.
    #[arg(long)]
    clamp: bool,
    /// The three components of one color.
    #[arg(value_name = "A B C", allow_negative_numbers = true, num_args = 0..)]
    components: Vec<String>,
}

#[derive(Debug, Args)]
pub(super) struct MixArgs {
    /// The model to interpolate in.
    #[arg(long, value_name = "M")]
    space: Model,
    /// Where between the colors: 0 is C1, 1 is C2.
    #[arg(long = "t", value_name = "T", allow_negative_numbers = true)]
    t: Option<String>,
    /// The way round the hue circle, for hsv, hls and oklch.
    #[arg(long, value_name = "METHOD", default_value = "shorter")]
    hue: HueMethod,
    /// Print N evenly spaced steps from C1 to C2 (N >= 2); --t is ignored.
    #[arg(long, value_name = "N")]
    steps: Option<usize>,
    /// Clamp results outside the RGB cube instead of warning.
    #[arg(long)]
    clamp: bool,
    /// First color: MODEL:a,b,c (e.g. hsv:120,1,1) or #rrggbb.
    c1: String,
    /// Second color.
    c2: String,
}

#[derive(Debug, Args)]
pub(super) struct ComplementArgs {
    /// The model to take the complement in: rgb, cmy, hsv, hls or oklch
    /// (default: the model the color is written in; rgb for #rrggbb).
    #[arg(long = "in", value_name = "MODEL")]
    model: Option<Model>,
    /// Clamp a result outside the RGB cube instead of warning.
    #[arg(long)]
    clamp: bool,
    /// The color: MODEL:a,b,c (e.g. hsv:30,0.5,0.8) or #rrggbb.
    color: String,
}

pub(super) fn run(cmd: ColorCommand) -> Result<(), CliError> {
    match cmd {
        ColorCommand::Convert(args) => convert(args),
        ColorCommand::Mix(args) => mix_cmd(args),
        ColorCommand::Complement(args) => complement_cmd(args),
        ColorCommand::Solid(args) => solid(args),
        ColorCommand::Spectrum(args) => spectrum_chart(args),
        ColorCommand::Ramp(args) => ramp(args),
    }
}

fn convert(args: ConvertArgs) -> Result<(), CliError> {
    // Every input is parsed and checked before anything is printed, so a bad
    // line never leaves half an answer behind.
    let colors: Vec<(String, [f64; 3])> = if args.components.is_empty() {
        read_stdin_colors(args.from)?
    } else {
        let c = parse_components(&args.components.join(" "), args.from)
            .map_err(|e| CliError::msg(format!("command line: {e}")))?;
        vec![("the command-line color".to_string(), c)]
    };
    let mut out = io::stdout().lock();
    for (label, c) in colors {
        let rgb = gamut(args.from.to_rgb(c), args.clamp, &label);
        writeln!(out, "{}", format_triple(args.to.from_rgb(rgb)))?;
    }
    Ok(())
}

/// Reads colors from standard input, labelled with their line numbers.
fn read_stdin_colors(model: Model) -> Result<Vec<(String, [f64; 3])>, CliError> {
    let mut colors = Vec::new();
    for (i, line) in io::stdin().lock().lines().enumerate() {
        let line_no = i + 1;
        let line = line.map_err(|e| CliError::msg(format!("standard input line {line_no}: {e}")))?;
        let text = line.trim();
        if text.is_empty() || text.starts_with('#') {
            continue;
        }
        let c =
            parse_components(text, model).map_err(|e| CliError::msg(format!("standard input line {line_no}: {e}")))?;
        colors.push((format!("standard input line {line_no}"), c));
    }
    Ok(colors)
}

/// A color outside the RGB cube is kept as computed and reported, or
/// clamped when asked: never a silent clamp.
fn gamut(rgb: Rgb, clamp: bool, label: &str) -> Rgb {
    if rgb.in_gamut(GAMUT_EPS) {
        return rgb;
    }
    if clamp {
        return rgb.clamped();
    }
    warn(format_args!(
        "{label}: outside the RGB cube (rgb {}), printed as computed (--clamp clamps it)",
        format_triple(rgb.to_array())
    ));
    rgb
}

fn mix_cmd(args: MixArgs) -> Result<(), CliError> {
    let c1 = parse_literal(&args.c1)?.to_rgb();
    let c2 = parse_literal(&args.c2)?.to_rgb();
    let ts: Vec<f64> = match (args.steps, &args.t) {
        (Some(n), _) if n < 2 => {
            return Err(CliError::msg(format!("--steps must be at least 2, got {n}")));
        }
        (Some(n), _) => (0..n).map(|i| i as f64 / (n - 1) as f64).collect(),
        (None, Some(t)) => vec![parse_t(t)?],
        (None, None) => return Err(CliError::msg("give --t T or --steps N".to_string())),
    };
    let mut out = io::stdout().lock();
    for t in ts {
        let coords = mix(c1, c2, t, args.space, args.hue);
        let label = format!("t = {t}");
        let raw = args.space.to_rgb(coords);
        let rgb = gamut(raw, args.clamp, &label);
        // A clamped result is another color: print it in the model too.
        let coords = if rgb == raw { coords } else { args.space.from_rgb(rgb) };
        writeln!(out, "{} {}", args.space, format_triple(coords))?;
        writeln!(out, "rgb {}", format_triple(rgb.to_array()))?;
    }
    Ok(())
}

fn complement_cmd(args: ComplementArgs) -> Result<(), CliError> {
    let literal = parse_literal(&args.color)?;
    let model = args.model.unwrap_or(literal.model);
    let coords = if model == literal.model { literal.coords } else { model.from_rgb(literal.to_rgb()) };
    let turned = complement(coords, model).map_err(|e| CliError::msg(e.to_string()))?;
    let raw = model.to_rgb(turned);
    let rgb = gamut(raw, args.clamp, "the complement");
    let turned = if rgb == raw { turned } else { model.from_rgb(rgb) };
    let mut out = io::stdout().lock();
    writeln!(out, "{model} {}", format_triple(turned))?;
    writeln!(out, "rgb {}", format_triple(rgb.to_array()))?;
    Ok(())
}

fn parse_t(text: &str) -> Result<f64, CliError> {
    let t: f64 = text.parse().map_err(|_| CliError::msg(format!("--t: '{text}' is not a number")))?;
    if !(0.0..=1.0).contains(&t) {
        return Err(CliError::msg(format!("--t: {text} is outside 0..1")));
    }
    Ok(t)
}

/// Shortest round-trip formatting, one space apart; -0 prints as 0.
fn format_triple(c: [f64; 3]) -> String {
    c.map(|x| format!("{}", x + 0.0)).join(" ")
}

fn solid(args: SolidArgs) -> Result<(), CliError> {
    use crate::pictures::solid::{Solid, View, scene};
    let folder = args.output.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    if !folder.is_dir() {
        return Err(CliError::msg(format!("{}: the output folder does not exist", args.output.display())));
    }
    if !(-90.0..=90.0).contains(&args.elevation) || !args.azimuth.is_finite() {
        return Err(CliError::msg(format!(
            "--elevation must be in -90..=90 and --azimuth finite, got {} and {}",
            args.elevation, args.azimuth
        )));
    }
    let solid = match args.model {
        SolidArg::Rgb => Solid::Rgb,
        SolidArg::Cmy => Solid::Cmy,
        SolidArg::Hsv => Solid::Hsv,
        SolidArg::Hls => Solid::Hls,
    };
    let view = View { size: args.size, azimuth: args.azimuth, elevation: args.elevation, cut: args.cut, lit: args.lit };
    let (scene, meshes) = scene(solid, view);
    let image = crate::frame::Frame::new(&scene, &meshes)?.render()?;
    crate::output::write_png(&args.output, &image)?;
    Ok(())
}

fn spectrum_chart(args: SpectrumArgs) -> Result<(), CliError> {
    use crate::color::spectrum::Spectrum;
    let svg = match args.output.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("svg") => true,
        Some("png") => false,
        _ => return Err(CliError::msg(format!("{}: the chart must be .svg or .png", args.output.display()))),
    };
    let folder = args.output.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    if !folder.is_dir() {
        return Err(CliError::msg(format!("{}: the output folder does not exist", args.output.display())));
    }
    if args.spectra.is_empty() && !args.observer {
        return Err(CliError::msg("give at least one spectrum, or --observer"));
    }
    let mut spectra = Vec::new();
    for arg in &args.spectra {
        let s = if let Some(s) = Spectrum::illuminant(arg) {
            s
        } else if let Some(k) = arg.strip_suffix(['K', 'k']).and_then(|k| k.parse::<f64>().ok()) {
            if !(k.is_finite() && k > 0.0) {
                return Err(CliError::msg(format!("'{arg}': a blackbody needs a temperature > 0 K")));
            }
            Spectrum::Blackbody(k)
        } else if arg.to_ascii_lowercase().ends_with(".csv") {
            crate::scene::read_spectrum_csv(std::path::Path::new(arg)).map_err(CliError::msg)?
        } else {
            return Err(CliError::msg(format!(
                "'{arg}' is not a spectrum: give a named illuminant ({}), a blackbody (2856K) or a .csv file",
                Spectrum::ILLUMINANTS.join(", ")
            )));
        };
        spectra.push((arg.clone(), s));
    }
    let chart = crate::pictures::spectra::chart(&spectra, args.observer);
    if svg {
        let text = chart.to_svg();
        crate::output::write_file(&args.output, "SVG", |w| w.write_all(text.as_bytes()).map_err(|e| e.to_string()))?;
    } else {
        crate::output::write_png(&args.output, &chart.to_image())?;
    }
    Ok(())
}

fn ramp(args: RampArgs) -> Result<(), CliError> {
    let c1 = parse_literal(&args.c1)?.to_rgb();
    let c2 = parse_literal(&args.c2)?.to_rgb();
    let folder = args.output.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    if !folder.is_dir() {
        return Err(CliError::msg(format!("{}: the output folder does not exist", args.output.display())));
    }
    let hues = match args.hue {
        Some(h) => vec![h],
        None => HueMethod::ALL.to_vec(),
    };
    let strips = crate::pictures::ramp::strips(c1, c2, args.width, &hues);
    let title = format!("{} to {}, interpolated in each model", args.c1, args.c2);
    let image = crate::pictures::ramp::draw(&strips, &title).into_image();
    crate::output::write_png(&args.output, &image).map_err(|e| CliError::msg(e.to_string()))
}
