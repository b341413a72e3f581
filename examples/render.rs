//! Renders a mesh from code: a camera, a light, the image kept in memory,
//! then written.
//!
//!     cargo run --release --example render -- examples/bunny.obj /tmp/bunny.png

use lumina::glam::DVec3;
use lumina::scene::{Scene, SceneLight};
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [mesh, out] = args.as_slice() else {
        eprintln!("usage: render MESH OUT.png");
        return ExitCode::from(2);
    };
    match render(mesh, out) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("render: {e}");
            ExitCode::from(2)
        }
    }
}

fn render(mesh: &str, out: &str) -> Result<(), lumina::Error> {
    // The auto camera frames the mesh; a key light from the upper left.
    let mut scene = Scene::for_mesh(mesh);
    (scene.image.width, scene.image.height, scene.image.samples) = (800, 600, 2);
    scene.lights.push(SceneLight::directional(DVec3::new(-1.0, -1.0, -1.0)).expect("a direction"));
    let meshes = scene.load_meshes(&mut Vec::new())?;
    let image = lumina::Frame::new(&scene, &meshes)?.render()?;
    let lit = image.rgb.chunks(3).filter(|p| p.iter().any(|&c| c > 0)).count();
    println!("{}×{} pixels, {lit} of them lit", image.width, image.height);
    lumina::output::write_png(out.as_ref(), &image)
}
