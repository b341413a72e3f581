//! Writing files: PNG (8-bit RGB), the extra outputs' formats
//! ([`formats`]), and any file through a temporary file in the same
//! folder, renamed into place, so a failed or interrupted write never
//! leaves a partial file under the output's name.

pub mod formats;

use crate::Error;
use crate::framebuffer::Image;
use crate::mesh::io_reason;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The temporary name beside `path` that a write goes through.
pub fn temporary_path(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// Held while a file is being written under its temporary name: an
/// interrupt handler takes it before ending the process, so it ends either
/// before a write begins or after the finished file is in place.
pub static WRITE_LOCK: Mutex<()> = Mutex::new(());

/// Encodes `image` as PNG to `path`, atomically.
pub fn write_png(path: &Path, image: &Image) -> Result<(), Error> {
    write_file(path, "PNG", |w| encode(w, image).map_err(|e| e.to_string()))
}

/// Writes `path` atomically: `write` fills a temporary file beside it,
/// which is synced and renamed into place, or removed if anything fails.
/// `what` names the content in messages ("cannot write PNG: …").
pub fn write_file(
    path: &Path,
    what: &str,
    write: impl FnOnce(&mut BufWriter<File>) -> Result<(), String>,
) -> Result<(), Error> {
    let _writing = WRITE_LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = temporary_path(path);
    let fail = |what: &str, e: String| Error::Output(format!("{}: {what}: {e}", path.display()));
    let result = (|| {
        let file = File::create(&tmp).map_err(|e| fail("cannot create", io_reason(&e)))?;
        let mut writer = BufWriter::new(file);
        write(&mut writer).map_err(|e| fail(&format!("cannot write {what}"), e))?;
        let file = writer.into_inner().map_err(|e| fail("cannot write", io_reason(e.error())))?;
        file.sync_all().map_err(|e| fail("cannot write", io_reason(&e)))?;
        std::fs::rename(&tmp, path).map_err(|e| fail("cannot rename the finished file into place", io_reason(&e)))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// PNG bytes of `image`. Fast compression: the images are renders, and the
/// encoder must not dominate the time of a render.
pub fn encode(w: impl Write, image: &Image) -> Result<(), png::EncodingError> {
    let mut encoder = png::Encoder::new(w, image.width, image.height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Fast);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&image.rgb)?;
    writer.finish()
}
