//! `lumina batch`: sharding, resuming after SIGKILL, bad entries, and the
//! camera files checked against the images with this file's own math.

mod common;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::Instant;

/// The variables that choose a shard, removed from every run but where a
/// test sets them.
const SHARD_VARS: [&str; 5] = [
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_COUNT",
    "SLURM_ARRAY_TASK_MIN",
    "SLURM_ARRAY_TASK_MAX",
    "JOB_COMPLETION_INDEX",
];

fn command(args: &[&str], env: &[(&str, &str)]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_lumina"));
    c.arg("batch").args(args).stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped());
    for v in SHARD_VARS {
        c.env_remove(v);
    }
    c.envs(env.iter().copied());
    c
}

struct Done {
    code: i32,
    stdout: String,
    stderr: String,
}

fn finish(child: Child) -> Done {
    let out = child.wait_with_output().unwrap();
    Done {
        code: out.status.code().expect("lumina exits, not killed by a signal"),
        stdout: String::from_utf8(out.stdout).unwrap(),
        stderr: String::from_utf8(out.stderr).unwrap(),
    }
}

fn batch(args: &[&str], env: &[(&str, &str)]) -> Done {
    finish(command(args, env).spawn().unwrap())
}

/// An axis-aligned box from `lo` to `hi` as OBJ text, faces outward.
fn box_obj(lo: [f64; 3], hi: [f64; 3]) -> String {
    let mut s = String::new();
    for i in 0..8 {
        let c = |axis: usize| if i >> axis & 1 == 1 { hi[axis] } else { lo[axis] };
        s += &format!("v {} {} {}\n", c(0), c(1), c(2));
    }
    // Corner i has x from bit 0, y from bit 1, z from bit 2; OBJ counts from 1.
    for f in [[1, 3, 4, 2], [5, 6, 8, 7], [1, 2, 6, 5], [3, 7, 8, 4], [1, 5, 7, 3], [2, 4, 8, 6]] {
        s += &format!("f {} {} {} {}\n", f[0], f[1], f[2], f[3]);
    }
    s
}

/// A folder of small meshes and a text manifest of `n` lines naming them.
fn dataset(n: usize) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("sphere.obj"), common::sphere_obj(6, 12)).unwrap();
    let mut lines = Vec::new();
    for i in 0..n {
        if i % 3 == 2 {
            lines.push("sphere.obj".to_string());
        } else {
            let name = format!("box{i}.obj");
            let k = i as f64;
            std::fs::write(dir.path().join(&name), box_obj([-1.0, -0.5 + k * 0.1, 0.0], [1.0 + k * 0.2, 0.7, 1.5]))
                .unwrap();
            lines.push(name);
        }
    }
    std::fs::write(dir.path().join("list.txt"), lines.join("\n") + "\n").unwrap();
    dir
}

/// Every file under `dir` but the status records, by relative path.
fn tree(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else if !p.file_name().unwrap().to_string_lossy().starts_with("status-") {
                out.insert(p.strip_prefix(root).unwrap().to_path_buf(), std::fs::read(&p).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// The records of every status file in `dir`, as JSON.
fn records(dir: &Path) -> Vec<serde_json::Value> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.file_name().unwrap().to_string_lossy().starts_with("status-") {
            for line in std::fs::read_to_string(&p).unwrap().lines() {
                out.push(serde_json::from_str(line).unwrap_or_else(|e| panic!("{}: {line:?}: {e}", p.display())));
            }
        }
    }
    out
}

fn ids_with(records: &[serde_json::Value], status: &str) -> Vec<String> {
    let mut ids: Vec<String> =
        records.iter().filter(|r| r["status"] == status).map(|r| r["id"].as_str().unwrap().to_string()).collect();
    ids.sort();
    ids
}

const SMALL: [&str; 4] = ["--size", "48x40", "--views", "3"];

fn args<'a>(manifest: &'a str, out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![manifest, "-o", out];
    v.extend(SMALL);
    v.extend(extra);
    v
}

/// Four shards run at once, each chosen its own way, give the unsharded
/// run's files byte for byte, each object drawn by one of them.
#[test]
fn four_concurrent_shards_make_one_run() {
    let data = dataset(10);
    let manifest = data.path().join("list.txt");
    let manifest = manifest.to_str().unwrap();
    let whole = data.path().join("whole");
    let run = batch(&args(manifest, whole.to_str().unwrap(), &[]), &[]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stdout.contains("10 ok, 0 skipped, 0 failed"), "{}", run.stdout);
    let reference = tree(&whole);
    assert_eq!(reference.keys().filter(|p| p.ends_with("meta.json")).count(), 10);
    assert!(reference.contains_key(Path::new("000004/002.png")));

    type Way = Box<dyn Fn(usize) -> (Vec<String>, Vec<(String, String)>)>;
    let ways: Vec<(&str, Way)> = vec![
        ("flag", Box::new(|i| (vec!["--shard".into(), format!("{i}/4")], vec![]))),
        (
            "slurm count",
            Box::new(|i| {
                (
                    vec![],
                    vec![("SLURM_ARRAY_TASK_ID".into(), i.to_string()), ("SLURM_ARRAY_TASK_COUNT".into(), "4".into())],
                )
            }),
        ),
        (
            "slurm min max",
            Box::new(|i| {
                let vars = [("SLURM_ARRAY_TASK_ID", (i + 1).to_string()), ("SLURM_ARRAY_TASK_MIN", "1".into())];
                let mut v: Vec<(String, String)> = vars.iter().map(|(k, v)| (k.to_string(), v.clone())).collect();
                v.push(("SLURM_ARRAY_TASK_MAX".into(), "4".into()));
                (vec![], v)
            }),
        ),
        (
            "kubernetes",
            Box::new(|i| {
                (vec!["--shard-count".into(), "4".into()], vec![("JOB_COMPLETION_INDEX".into(), i.to_string())])
            }),
        ),
    ];
    for (name, way) in ways {
        let out = data.path().join(name.replace(' ', "-"));
        let out_s = out.to_str().unwrap();
        let children: Vec<Child> = (0..4)
            .map(|i| {
                let (flags, env) = way(i);
                let mut a = args(manifest, out_s, &[]);
                a.extend(flags.iter().map(String::as_str));
                let env: Vec<(&str, &str)> = env.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect();
                command(&a, &env).spawn().unwrap()
            })
            .collect();
        for (i, child) in children.into_iter().enumerate() {
            let done = finish(child);
            assert_eq!(done.code, 0, "{name} shard {i}: {}", done.stderr);
            assert!(done.stdout.contains(&format!("shard {i} of 4")), "{name}: {}", done.stdout);
        }
        assert!(tree(&out) == reference, "{name}: the shards' files differ from the unsharded run's");
        let recs = records(&out);
        assert_eq!(recs.len(), 10, "{name}: {recs:?}");
        let ok = ids_with(&recs, "ok");
        assert_eq!(ok.len(), 10, "{name}: {ok:?}");
        assert_eq!(ok.iter().collect::<BTreeSet<_>>().len(), 10, "{name}: an object drawn twice: {ok:?}");
        for i in 0..4 {
            assert!(out.join(format!("status-{i}-of-4.jsonl")).is_file(), "{name}");
        }
    }
}

/// A rerun skips what is complete and writes the same bytes; other
/// settings draw the objects again.
#[test]
fn reruns_skip_complete_objects() {
    let data = dataset(3);
    let manifest = data.path().join("list.txt");
    let out = data.path().join("out");
    let (m, o) = (manifest.to_str().unwrap(), out.to_str().unwrap());
    // One worker: the two stages must not wait on each other for it.
    assert_eq!(batch(&args(m, o, &["--threads", "1"]), &[]).code, 0);
    let first = tree(&out);
    let again = batch(&args(m, o, &[]), &[]);
    assert_eq!(again.code, 0, "{}", again.stderr);
    assert!(again.stdout.contains("0 ok, 3 skipped, 0 failed"), "{}", again.stdout);
    assert!(tree(&out) == first);
    // A missing view makes the object incomplete.
    std::fs::remove_file(out.join("000001/001.png")).unwrap();
    let fixed = batch(&args(m, o, &[]), &[]);
    assert!(fixed.stdout.contains("1 ok, 2 skipped"), "{}", fixed.stdout);
    assert!(tree(&out) == first);
    let more = batch(&[m, "-o", o, "--size", "48x40", "--views", "2"], &[]);
    assert!(more.stdout.contains("3 ok, 0 skipped"), "{}", more.stdout);
    assert!(!out.join("000000/002.png").exists() || tree(&out) != first);
}

/// A small xorshift generator for the kill moments, seeded from the clock
/// (the seed is printed on failure).
fn xorshift(state: &mut u64) -> f64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

/// SIGKILL at random moments, then a rerun: the same bytes as an
/// uninterrupted run, no file half-written, and the objects finished before
/// the kill not drawn again.
#[test]
fn killed_runs_resume_to_the_same_bytes() {
    let data = dataset(8);
    let manifest = data.path().join("list.txt");
    let m = manifest.to_str().unwrap();
    let extra = ["--outputs", "color,depth", "--views", "4", "--size", "64x48"];
    let whole = data.path().join("whole");
    let t0 = Instant::now();
    let run = batch(&[&[m, "-o", whole.to_str().unwrap()][..], &extra].concat(), &[]);
    let full = t0.elapsed();
    assert_eq!(run.code, 0, "{}", run.stderr);
    let reference = tree(&whole);
    let mut seed = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().as_nanos() as u64 | 1;
    let first_seed = seed;
    let mut partial_rounds = 0;
    for round in 0..6 {
        let out = data.path().join(format!("round{round}"));
        let o = out.to_str().unwrap();
        let a = [&[m, "-o", o][..], &extra].concat();
        let at = full.mul_f64(0.05 + 0.9 * xorshift(&mut seed));
        let context = format!("round {round}, killed after {at:?} of {full:?} (seed {first_seed})");
        let mut child = command(&a, &[]).spawn().unwrap();
        std::thread::sleep(at);
        let _ = child.kill();
        let _ = child.wait();
        // Whatever is under its own name is whole: the reference's bytes.
        let left = if out.exists() { tree(&out) } else { BTreeMap::new() };
        for (path, bytes) in &left {
            let name = path.file_name().unwrap().to_string_lossy();
            if name.starts_with('.') && name.ends_with(".tmp") {
                continue;
            }
            assert!(reference.get(path) == Some(bytes), "{context}: {} is not the uninterrupted run's", path.display());
        }
        let finished: Vec<String> = left
            .keys()
            .filter(|p| p.ends_with("meta.json"))
            .map(|p| p.parent().unwrap().to_string_lossy().into_owned())
            .collect();
        if !finished.is_empty() && finished.len() < 8 {
            partial_rounds += 1;
        }
        let before = if out.exists() { records(&out).len() } else { 0 };
        let rerun = batch(&a, &[]);
        assert_eq!(rerun.code, 0, "{context}: {}", rerun.stderr);
        let after = tree(&out);
        assert!(after == reference, "{context}: the resumed run's files differ");
        let new = records(&out).split_off(before);
        let mut skipped = ids_with(&new, "skipped");
        skipped.sort();
        let mut finished = finished;
        finished.sort();
        assert_eq!(skipped, finished, "{context}: the rerun must skip exactly the finished objects");
        assert_eq!(ids_with(&new, "ok").len() + skipped.len(), 8, "{context}: {new:?}");
    }
    eprintln!("{partial_rounds} of 6 rounds were killed between objects' completions");
    assert!(partial_rounds > 0, "no kill landed while some objects were finished and others not (seed {first_seed})");
}

/// Missing, corrupt and too large entries are recorded and skipped; every
/// good object is complete, and the exit code is 1.
#[test]
fn bad_entries_are_recorded_and_skipped() {
    let dir = common::folder(&[
        ("good.obj", &box_obj([0.0; 3], [1.0, 2.0, 0.5])),
        (
            "corrupt.ply",
            "ply\nformat binary_little_endian 1.0\nelement vertex 99999\nproperty float x\nend_header\n\x01\x02",
        ),
        ("huge.obj", &common::sphere_obj(12, 24)),
        ("empty.obj", "# nothing\n"),
    ]);
    let lines = [
        r#"{"id": "good", "path": "good.obj"}"#,
        r#"{"id": "missing", "path": "nowhere.obj"}"#,
        r#"{"id": "corrupt", "path": "corrupt.ply"}"#,
        r#"{"id": "huge", "path": "huge.obj"}"#,
        r#"{"id": "empty", "path": "empty.obj"}"#,
        r#"{"id": "bad-scene", "path": "good.obj", "scene": {"image": {"samples": 99}}}"#,
        r#"{"id": "red", "path": "good.obj", "scene": {"image": {"background": [1, 0, 0]}, "material": {"diffuse": [0, 1, 0]}}}"#,
    ];
    std::fs::write(dir.path().join("m.jsonl"), lines.join("\n")).unwrap();
    let m = dir.path().join("m.jsonl");
    let out = dir.path().join("out");
    let run = batch(&args(m.to_str().unwrap(), out.to_str().unwrap(), &["--max-triangles", "200"]), &[]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(!run.stderr.contains("panicked"), "{}", run.stderr);
    assert!(run.stdout.contains("2 ok, 0 skipped, 5 failed"), "{}", run.stdout);
    for good in ["good", "red"] {
        assert!(out.join(good).join("meta.json").is_file(), "{good}");
    }
    let recs = records(&out);
    let reason = |id: &str| {
        let r = recs.iter().find(|r| r["id"] == id).unwrap_or_else(|| panic!("no record of {id}"));
        assert_eq!(r["status"], "failed", "{r}");
        assert!(!out.join(id).exists(), "{id}: a failed object leaves no folder");
        r["reason"].as_str().unwrap().to_string()
    };
    assert!(reason("missing").contains("nowhere.obj"), "{}", reason("missing"));
    assert!(reason("corrupt").contains("corrupt.ply"), "{}", reason("corrupt"));
    assert!(reason("huge").contains("more than --max-triangles 200"), "{}", reason("huge"));
    assert!(reason("empty").contains("no triangles"), "{}", reason("empty"));
    assert!(reason("bad-scene").contains("samples"), "{}", reason("bad-scene"));
    // The line's scene took: a red background.
    let (_, _, rgb) = common::read_png(&out.join("red/000.png"));
    assert_eq!(&rgb[..3], &[255, 0, 0]);
    let r = recs.iter().find(|r| r["id"] == "good").unwrap();
    assert_eq!((r["status"].as_str(), r["views"].as_u64(), r["reason"].is_null()), (Some("ok"), Some(3), true));
    assert!(r["seconds"].as_f64().is_some() && r["source"] == "good.obj");
    // Each object with too little time fails on its own.
    let slow = batch(&args(m.to_str().unwrap(), dir.path().join("t").to_str().unwrap(), &["--timeout-s", "1e-9"]), &[]);
    assert_eq!(slow.code, 1);
    assert!(ids_with(&records(&dir.path().join("t")), "ok").is_empty());
    assert!(records(&dir.path().join("t")).iter().any(|r| r["reason"].as_str().unwrap().contains("timed out")));
}

/// Bad arguments and manifests stop the batch with exit code 2 and say
/// where.
#[test]
fn bad_arguments_exit_2() {
    let dir = common::folder(&[
        ("a.obj", &box_obj([0.0; 3], [1.0; 3])),
        ("m.jsonl", "{\"path\": \"a.obj\"}\n{\"path\": \"a.obj\",}\n"),
        ("dup.jsonl", "{\"id\": \"x\", \"path\": \"a.obj\"}\n\n{\"id\": \"x\", \"path\": \"a.obj\"}\n"),
        ("ok.txt", "a.obj\n"),
        ("rig.json", "{\"views\": [{\"azimuth\": 10}, {\"position\": [1, 2]}]}"),
    ]);
    let p = |n: &str| dir.path().join(n).to_string_lossy().into_owned();
    let out = p("out");
    type Case<'a> = (Vec<String>, Vec<(&'a str, &'a str)>, String);
    let cases: Vec<Case> = vec![
        (vec![p("m.jsonl")], vec![], format!("{}:2: not a JSON object", p("m.jsonl"))),
        (vec![p("dup.jsonl")], vec![], format!("{}:3: the id 'x' was given already on line 1", p("dup.jsonl"))),
        (vec![p("none.txt")], vec![], "cannot read the manifest".into()),
        (vec![p("ok.txt"), "--shard".into(), "4/4".into()], vec![], "shard 4 of 4 does not exist".into()),
        (vec![p("ok.txt")], vec![("JOB_COMPLETION_INDEX", "1")], "give --shard-count".into()),
        (vec![p("ok.txt")], vec![("SLURM_ARRAY_TASK_ID", "1")], "SLURM_ARRAY_TASK_COUNT".into()),
        (
            vec![p("ok.txt"), "--outputs".into(), "depth".into(), "--outputs-format".into(), "gif".into()],
            vec![],
            "--outputs-format".into(),
        ),
        (
            vec![p("ok.txt"), "--rig".into(), p("rig.json")],
            vec![],
            "view 1: \"position\" must be three finite numbers".into(),
        ),
        (vec![p("ok.txt"), "--elevations".into(), "95".into()], vec![], "-90..=90".into()),
        (vec![p("ok.txt"), "--timeout-s".into(), "0".into()], vec![], "--timeout-s".into()),
    ];
    for (mut a, env, needle) in cases {
        a.extend(["-o".to_string(), out.clone()]);
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        let run = batch(&a, &env);
        assert_eq!(run.code, 2, "{a:?}: {}", run.stderr);
        assert!(run.stderr.contains(&needle), "want {needle:?} in {}", run.stderr);
        assert!(!run.stderr.contains("panicked"), "{}", run.stderr);
        assert!(run.stdout.is_empty());
    }
    assert!(!Path::new(&out).exists(), "nothing is written before the arguments are checked");
}

type M3 = [[f64; 3]; 3];

fn mat3(v: &serde_json::Value) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| v[i][j].as_f64().unwrap()))
}

/// The bounding box of the pixels that are not the background (the top
/// left pixel's color): with supersampling, every pixel some sample of the
/// object covers.
fn silhouette(png: &Path) -> [f64; 4] {
    let (w, _, rgb) = common::read_png(png);
    let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
    let background = rgb[..3].to_vec();
    for (i, p) in rgb.chunks(3).enumerate() {
        if p != background {
            let (x, y) = ((i % w as usize) as f64, (i / w as usize) as f64);
            lo = [lo[0].min(x), lo[1].min(y)];
            hi = [hi[0].max(x), hi[1].max(y)];
        }
    }
    assert!(lo[0] <= hi[0], "{}: no silhouette", png.display());
    [lo[0], lo[1], hi[0], hi[1]]
}

/// The box's corners projected with K and R|t (cameras.json), and with the
/// camera-to-world matrices and intrinsics of transforms.json, land on each
/// image's silhouette's bounding box within a pixel.
#[test]
fn camera_files_project_the_box_onto_its_silhouette() {
    let (lo, hi) = ([0.3, -1.2, 2.0], [2.1, 0.4, 2.9]);
    let dir = common::folder(&[
        ("box.obj", &box_obj(lo, hi)),
        (
            "rig.json",
            r#"[{"position": [5, 1, 6], "target": [1, -0.5, 2.5]}, {"direction": [0, 1, 0.001]}, {"azimuth": 200, "elevation": -40, "distance": 1.3, "up": [0, 1, 0.2]}]"#,
        ),
        ("m.jsonl", r#"{"path": "box.obj", "scene": {"image": {"background": [0.5, 0.5, 0.5]}}}"#),
    ]);
    let m = dir.path().join("m.jsonl");
    let corners: Vec<[f64; 3]> =
        (0..8).map(|i| std::array::from_fn(|a| if i >> a & 1 == 1 { hi[a] } else { lo[a] })).collect();
    let rigs: [&[&str]; 3] = [
        &["--rig", "sphere", "--views", "7", "--seed", "3", "--size", "96x64", "--samples", "4"],
        &["--rig", "orbit", "--elevations", "-20,45", "--views", "5", "--size", "64x96", "--samples", "4"],
        &["--rig", "PLACEHOLDER", "--size", "80x80", "--samples", "3", "--lights", "world"],
    ];
    let rig = dir.path().join("rig.json");
    for (n, extra) in rigs.iter().enumerate() {
        let out = dir.path().join(format!("out{n}"));
        let mut a = vec![m.to_str().unwrap(), "-o", out.to_str().unwrap()];
        a.extend(extra.iter().map(|s| if *s == "PLACEHOLDER" { rig.to_str().unwrap() } else { s }));
        let run = batch(&a, &[]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        let obj = out.join("000000");
        let cams: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(obj.join("cameras.json")).unwrap()).unwrap();
        let nerf: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(obj.join("transforms.json")).unwrap()).unwrap();
        let views = cams["views"].as_array().unwrap();
        assert!(views.len() >= 3);
        assert_eq!(nerf["frames"].as_array().unwrap().len(), views.len());
        let (w, h) = (cams["width"].as_f64().unwrap(), cams["height"].as_f64().unwrap());
        for (k, v) in views.iter().enumerate() {
            let file = v["file"].as_str().unwrap();
            let sil = silhouette(&obj.join(file));
            let (kk, r) = (mat3(&v["K"]), mat3(&v["R"]));
            let t: Vec<f64> = v["t"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
            // OpenCV: pixel = K (R X + t).
            let cv: Vec<[f64; 2]> = corners
                .iter()
                .map(|x| {
                    let c: [f64; 3] = std::array::from_fn(|i| (0..3).map(|j| r[i][j] * x[j]).sum::<f64>() + t[i]);
                    assert!(c[2] > 0.0, "view {k}: a corner behind the camera");
                    let p: [f64; 3] = std::array::from_fn(|i| (0..3).map(|j| kk[i][j] * c[j]).sum());
                    [p[0] / p[2], p[1] / p[2]]
                })
                .collect();
            // NeRF: camera to world, x right, y up, looking down -z; cx, cy
            // from the image's corner.
            let frame = &nerf["frames"][k];
            assert_eq!(frame["file_path"], file);
            let tm: [[f64; 4]; 4] =
                std::array::from_fn(|i| std::array::from_fn(|j| frame["transform_matrix"][i][j].as_f64().unwrap()));
            let (f, cx, cy) =
                (nerf["fl_x"].as_f64().unwrap(), nerf["cx"].as_f64().unwrap(), nerf["cy"].as_f64().unwrap());
            assert!((2.0 * (w / 2.0 / f).atan() - nerf["camera_angle_x"].as_f64().unwrap()).abs() < 1e-12);
            let ngp: Vec<[f64; 2]> = corners
                .iter()
                .map(|x| {
                    let d: [f64; 3] = std::array::from_fn(|i| x[i] - tm[i][3]);
                    // The rotation's transpose takes world to camera.
                    let c: [f64; 3] = std::array::from_fn(|j| (0..3).map(|i| tm[i][j] * d[i]).sum());
                    [cx + f * c[0] / -c[2] - 0.5, cy - f * c[1] / -c[2] - 0.5]
                })
                .collect();
            for (name, pts) in [("cameras.json", cv), ("transforms.json", ngp)] {
                let bbox = [
                    pts.iter().map(|p| p[0]).fold(f64::MAX, f64::min),
                    pts.iter().map(|p| p[1]).fold(f64::MAX, f64::min),
                    pts.iter().map(|p| p[0]).fold(f64::MIN, f64::max),
                    pts.iter().map(|p| p[1]).fold(f64::MIN, f64::max),
                ];
                assert!(
                    bbox[0] > 0.0 && bbox[1] > 0.0 && bbox[2] < w - 1.0 && bbox[3] < h - 1.0,
                    "{name} view {k}: {bbox:?}"
                );
                for i in 0..4 {
                    assert!(
                        (bbox[i] - sil[i]).abs() <= 1.0,
                        "rig {n} {name} view {k}: projected {bbox:?}, silhouette {sil:?}"
                    );
                }
            }
        }
    }
}

/// Lights fixed to the world leave the box's far side in the dark; lights
/// fixed to the camera light whatever it sees.
#[test]
fn lights_follow_the_camera_or_stay() {
    let dir = common::folder(&[("box.obj", &box_obj([-1.0; 3], [1.0; 3])), ("m.txt", "box.obj\n")]);
    let m = dir.path().join("m.txt");
    let mean = |lights: &str| {
        let out = dir.path().join(lights);
        let a =
            [m.to_str().unwrap(), "-o", out.to_str().unwrap(), "--views", "2", "--elevations", "0", "--size", "32x32"];
        let run = batch(&[&a[..], &["--lights", lights]].concat(), &[]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        // View 1 looks from behind (azimuth 180).
        let (_, _, rgb) = common::read_png(&out.join("000000/001.png"));
        rgb.iter().map(|&c| f64::from(c)).sum::<f64>() / rgb.len() as f64
    };
    let (camera, world) = (mean("camera"), mean("world"));
    assert!(camera > 2.0 * world, "camera {camera}, world {world}");
}

/// SIGTERM (a scheduler's preemption) ends the batch after the file being
/// written, with exit code 130: every file under its own name is whole, no
/// temporary file is left, the object being drawn has no `meta.json`, and
/// a rerun completes the same bytes.
#[cfg(target_os = "linux")]
#[test]
fn sigterm_stops_after_the_current_file() {
    let data = dataset(6);
    let manifest = data.path().join("list.txt");
    let m = manifest.to_str().unwrap();
    let extra = ["--views", "6", "--size", "64x48"];
    let whole = data.path().join("whole");
    let t0 = Instant::now();
    assert_eq!(batch(&[&[m, "-o", whole.to_str().unwrap()][..], &extra].concat(), &[]).code, 0);
    let full = t0.elapsed();
    let reference = tree(&whole);
    let mut stopped = 0;
    for (round, share) in [0.3, 0.5, 0.7].into_iter().enumerate() {
        let out = data.path().join(format!("term{round}"));
        let a = [&[m, "-o", out.to_str().unwrap()][..], &extra].concat();
        let child = command(&a, &[]).spawn().unwrap();
        std::thread::sleep(full.mul_f64(share));
        // SAFETY: kill(2) on the child this test started and has not reaped.
        unsafe { libc::kill(child.id() as i32, libc::SIGTERM) };
        let out_put = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out_put.stderr);
        match out_put.status.code() {
            Some(0) => continue, // it finished first
            Some(130) => stopped += 1,
            other => panic!("round {round}: exit {other:?}: {stderr}"),
        }
        assert!(stderr.contains("interrupted"), "{stderr}");
        let left = tree(&out);
        for (path, bytes) in &left {
            assert!(!path.to_string_lossy().ends_with(".tmp"), "round {round}: {} left", path.display());
            assert!(reference.get(path) == Some(bytes), "round {round}: {} is not whole", path.display());
        }
        let rerun = batch(&a, &[]);
        assert_eq!(rerun.code, 0, "{}", rerun.stderr);
        assert!(tree(&out) == reference, "round {round}: the rerun's files differ");
    }
    assert!(stopped > 0, "every run finished before its SIGTERM");
}
