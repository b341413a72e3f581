//! `lumina export SCENE.toml -o DIR`: the scene with each surface object
//! written as an OBJ mesh (its analytic normals as `vn`, its vertex colors
//! where it has them), and the scene file rewritten to name those files,
//! so that `lumina render DIR/scene.toml` draws the same bytes as the
//! original, and any other renderer that reads OBJ can draw it too.
//!
//! The scene file is edited, not regenerated: every other key, comment and
//! value stays as it was written; mesh paths are made absolute, since the
//! new file lives in another folder. Everything is tessellated before the
//! first file is written; each file is written through a temporary name.

use super::CliError;
use super::render::load_scene;
use crate::output::write_file;
use clap::Args;
use std::io::Write;
use std::path::{Path, PathBuf};
use toml_edit::{DocumentMut, Item, Table, value};

#[derive(Debug, Args)]
pub(super) struct ExportArgs {
    /// The scene file (.toml).
    scene: PathBuf,
    /// The folder to write scene.toml and the meshes into (made if absent).
    #[arg(short, long, value_name = "DIR")]
    output: PathBuf,
}

pub(super) fn run(args: ExportArgs) -> Result<(), CliError> {
    if !args.scene.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml")) {
        return Err(CliError::msg(format!("{}: export takes a scene file (.toml)", args.scene.display())));
    }
    let scene = load_scene(&args.scene)?;
    let text = std::fs::read_to_string(&args.scene)
        .map_err(|e| CliError::msg(format!("{}: {}", args.scene.display(), crate::mesh::io_reason(&e))))?;
    let mut doc: DocumentMut = text.parse().map_err(|e| CliError::msg(format!("{}: {e}", args.scene.display())))?;
    let out_scene = args.output.join("scene.toml");
    if same_file(&out_scene, &args.scene) {
        return Err(CliError::msg(format!("{}: would overwrite the scene being exported", out_scene.display())));
    }
    // Every surface tessellated, every path resolved, before anything is
    // written.
    let mut meshes = Vec::new();
    for (i, (object, table)) in scene.objects.iter().zip(object_tables(&mut doc)?).enumerate() {
        match &object.surface {
            Some(surface) => {
                let name = format!("object{}.obj", i + 1);
                let mesh = surface.tessellate().map_err(crate::Error::from)?.mesh;
                table.remove("surface");
                table.insert("mesh", value(name.as_str()));
                meshes.push((args.output.join(name), mesh));
            }
            None => {
                let absolute = std::path::absolute(&object.mesh)
                    .map_err(|e| CliError::msg(format!("{}: {e}", object.mesh.display())))?;
                table.insert("mesh", value(absolute.to_string_lossy().as_ref()));
            }
        }
    }
    std::fs::create_dir_all(&args.output)
        .map_err(|e| CliError::msg(format!("{}: cannot make the folder: {}", args.output.display(), e)))?;
    for (path, mesh) in &meshes {
        let text = crate::mesh::write_obj(mesh);
        write_file(path, "OBJ", |w| w.write_all(text.as_bytes()).map_err(|e| e.to_string()))?;
        println!("{}", path.display());
    }
    let text = doc.to_string();
    write_file(&out_scene, "the scene", |w| w.write_all(text.as_bytes()).map_err(|e| e.to_string()))?;
    println!("{}", out_scene.display());
    Ok(())
}

/// Whether two paths name one existing file.
fn same_file(a: &Path, b: &Path) -> bool {
    matches!((a.canonicalize(), b.canonicalize()), (Ok(x), Ok(y)) if x == y)
}

/// The `[[object]]` tables of the document, in order (as tables of an
/// array, or inline tables in `object = [...]`).
fn object_tables(doc: &mut DocumentMut) -> Result<Vec<&mut dyn toml_edit::TableLike>, CliError> {
    match doc.get_mut("object") {
        Some(Item::ArrayOfTables(tables)) => {
            Ok(tables.iter_mut().map(|t: &mut Table| t as &mut dyn toml_edit::TableLike).collect())
        }
        Some(Item::Value(toml_edit::Value::Array(array))) => Ok(array
            .iter_mut()
            .filter_map(|v| v.as_inline_table_mut().map(|t| t as &mut dyn toml_edit::TableLike))
            .collect()),
        _ => Err(CliError::msg("the scene has no [[object]]")),
    }
}
