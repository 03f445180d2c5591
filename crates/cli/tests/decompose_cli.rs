//! `finer decompose` and `finer demo` run as a binary: the `finer-decomposition/1` JSON with
//! exactly the SPEC's keys, the SVG and GLB pictures, and bad input (exit 2, one stderr line
//! naming the file and the problem, no output file left behind or clobbered).

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a failure should panic

mod common;

use common::{finer, s, scene_file};

use std::collections::BTreeSet;
use std::path::Path;
use std::process::Output;

use serde_json::Value;

fn stderr_lines(o: &Output) -> Vec<String> {
    String::from_utf8_lossy(&o.stderr)
        .lines()
        .map(str::to_string)
        .collect()
}

/// Exit 2, nothing on stdout, one stderr line containing every needle.
fn assert_bad_input(o: &Output, needles: &[&str]) {
    assert_eq!(
        o.status.code(),
        Some(2),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let lines = stderr_lines(o);
    assert_eq!(lines.len(), 1, "want one stderr line, got {lines:?}");
    assert!(lines[0].starts_with("finer: error: "), "{}", lines[0]);
    for n in needles {
        assert!(lines[0].contains(n), "'{}' lacks '{n}'", lines[0]);
    }
    assert!(o.stdout.is_empty());
}

fn keys(v: &Value) -> BTreeSet<&str> {
    v.as_object()
        .unwrap_or_else(|| panic!("{v} is not an object"))
        .keys()
        .map(String::as_str)
        .collect()
}

fn set<'a>(k: &[&'a str]) -> BTreeSet<&'a str> {
    k.iter().copied().collect()
}

/// Checks a `finer-decomposition/1` document: exactly the SPEC's keys at every level, and
/// consistent values.
fn check_report(v: &Value, dim: u64) {
    assert_eq!(
        keys(v),
        set(&[
            "format",
            "dim",
            "resolution",
            "obstacles",
            "regions",
            "portals",
            "obstacle_graph",
            "free_measure",
            "stats"
        ])
    );
    assert_eq!(v["format"], "finer-decomposition/1");
    assert_eq!(v["dim"], dim);
    assert!(v["resolution"].as_f64().unwrap() > 0.0);
    let obstacles = v["obstacles"].as_array().unwrap();
    for (i, o) in obstacles.iter().enumerate() {
        assert_eq!(keys(o), set(&["id", "name"]));
        assert_eq!(o["id"].as_u64().unwrap(), i as u64 + 1);
        assert!(!o["name"].as_str().unwrap().is_empty());
    }
    let n_obstacles = obstacles.len() as u64;
    let regions = v["regions"].as_array().unwrap();
    assert!(!regions.is_empty());
    let mut total = 0.0;
    let mut labels = BTreeSet::new();
    for (i, r) in regions.iter().enumerate() {
        assert_eq!(
            keys(r),
            set(&[
                "id",
                "label",
                "obstacles",
                "measure",
                "contractible",
                "simplices"
            ])
        );
        assert_eq!(r["id"].as_u64().unwrap(), i as u64);
        assert!(labels.insert(r["label"].as_str().unwrap().to_string()));
        for o in r["obstacles"].as_array().unwrap() {
            let o = o.as_u64().unwrap();
            assert!((1..=n_obstacles).contains(&o));
        }
        assert!(r["contractible"].is_boolean());
        assert!(r["simplices"].as_u64().unwrap() >= 1);
        let m = r["measure"].as_f64().unwrap();
        assert!(m > 0.0);
        total += m;
    }
    let free = v["free_measure"].as_f64().unwrap();
    let rel = if dim == 2 { 1e-9 } else { 1e-6 };
    assert!((total - free).abs() <= rel * free, "{total} vs {free}");
    for (i, p) in v["portals"].as_array().unwrap().iter().enumerate() {
        assert_eq!(keys(p), set(&["id", "regions", "width"]));
        assert_eq!(p["id"].as_u64().unwrap(), i as u64);
        let rs = p["regions"].as_array().unwrap();
        assert_eq!(rs.len(), 2);
        let (a, b) = (rs[0].as_u64().unwrap(), rs[1].as_u64().unwrap());
        assert!(a < b && (b as usize) < regions.len());
        assert!(p["width"].as_f64().unwrap() > 0.0);
    }
    let g = &v["obstacle_graph"];
    assert_eq!(keys(g), set(&["edges", "triangles"]));
    for e in g["edges"].as_array().unwrap() {
        assert_eq!(e.as_array().unwrap().len(), 2);
    }
    for t in g["triangles"].as_array().unwrap() {
        assert_eq!(t.as_array().unwrap().len(), 3);
    }
    assert_eq!(keys(&v["stats"]), set(&["seconds", "points", "simplices"]));
    assert!(v["stats"]["seconds"].as_f64().unwrap() >= 0.0);
    assert!(v["stats"]["points"].as_u64().unwrap() >= 3);
    let simplices = v["stats"]["simplices"].as_u64().unwrap();
    let free_cells: u64 = regions
        .iter()
        .map(|r| r["simplices"].as_u64().unwrap())
        .sum();
    assert!(free_cells <= simplices);
}

fn without_seconds(mut v: Value) -> Value {
    v["stats"].as_object_mut().unwrap().remove("seconds");
    v
}

#[test]
fn decompose_prints_the_decomposition_json() {
    for (name, dim) in [("box-room-2d", 2), ("maze-2d", 2), ("box-room-3d", 3)] {
        let o = finer(&["decompose", &scene_file(name)]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(o.stderr.is_empty());
        let v: Value = serde_json::from_slice(&o.stdout).unwrap();
        check_report(&v, dim);
    }
    // --resolution is used.
    let o = finer(&[
        "decompose",
        &scene_file("box-room-2d"),
        "--resolution",
        "0.25",
    ]);
    assert!(o.status.success());
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["resolution"], 0.25);
}

#[test]
fn json_svg_and_glb_files_are_written() {
    let dir = tempfile::tempdir().unwrap();
    // 2D: --json and --svg.
    let json = dir.path().join("out.json");
    let svg = dir.path().join("out.svg");
    let scene = scene_file("box-room-2d");
    let o = finer(&["decompose", &scene, "--json", s(&json), "--svg", s(&svg)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(o.stdout.is_empty(), "with --json nothing goes to stdout");
    let from_file: Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    check_report(&from_file, 2);
    let printed: Value = serde_json::from_slice(&finer(&["decompose", &scene]).stdout).unwrap();
    assert_eq!(without_seconds(from_file), without_seconds(printed));
    check_svg(&std::fs::read_to_string(&svg).unwrap());
    // The outputs get ordinary permissions, like a file the user creates.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let plain = dir.path().join("plain");
        std::fs::write(&plain, b"x").unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&svg), mode(&plain));
        assert_eq!(mode(&json), mode(&plain));
    }
    // 3D: --glb.
    let glb = dir.path().join("out.glb");
    let o = finer(&["decompose", &scene_file("box-room-3d"), "--glb", s(&glb)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    check_report(&serde_json::from_slice(&o.stdout).unwrap(), 3);
    check_glb(&std::fs::read(&glb).unwrap());
}

/// The SVG is well-formed XML with an `<svg>` root holding polygons.
fn check_svg(text: &str) {
    assert!(text.starts_with("<svg"), "{}", &text[..text.len().min(80)]);
    let mut reader = quick_xml::Reader::from_str(text);
    let mut depth = 0i64;
    let mut root = None;
    let mut polygons = 0;
    loop {
        match reader.read_event().unwrap() {
            quick_xml::events::Event::Start(e) => {
                if depth == 0 {
                    root = Some(String::from_utf8_lossy(e.name().as_ref()).into_owned());
                }
                depth += 1;
            }
            quick_xml::events::Event::End(_) => depth -= 1,
            quick_xml::events::Event::Empty(e) if e.name().as_ref() == b"polygon" => {
                polygons += 1;
            }
            quick_xml::events::Event::Eof => break,
            _ => {}
        }
        assert!(depth >= 0);
    }
    assert_eq!(depth, 0, "unclosed elements");
    assert_eq!(root.as_deref(), Some("svg"));
    assert!(polygons > 10);
}

fn u32_at(b: &[u8], at: usize) -> usize {
    u32::from_le_bytes(b[at..at + 4].try_into().unwrap()) as usize
}

/// A glTF 2.0 binary: magic, version, total length; a JSON chunk that parses and a BIN chunk
/// with the declared lengths; every buffer view inside the buffer and every accessor inside
/// its view.
fn check_glb(b: &[u8]) {
    assert_eq!(&b[..4], b"glTF");
    assert_eq!(u32_at(b, 4), 2);
    assert_eq!(u32_at(b, 8), b.len());
    let json_len = u32_at(b, 12);
    assert_eq!(&b[16..20], b"JSON");
    assert_eq!(json_len % 4, 0);
    let doc: Value = serde_json::from_slice(&b[20..20 + json_len]).unwrap();
    let bin_at = 20 + json_len;
    let bin_len = u32_at(b, bin_at);
    assert_eq!(&b[bin_at + 4..bin_at + 8], b"BIN\0");
    assert_eq!(bin_at + 8 + bin_len, b.len());
    assert_eq!(doc["asset"]["version"], "2.0");
    assert_eq!(
        doc["buffers"][0]["byteLength"].as_u64().unwrap() as usize,
        bin_len
    );
    let views = doc["bufferViews"].as_array().unwrap();
    for v in views {
        let end = v["byteOffset"].as_u64().unwrap() + v["byteLength"].as_u64().unwrap();
        assert!(end as usize <= bin_len);
    }
    let accessors = doc["accessors"].as_array().unwrap();
    for a in accessors {
        let view = &views[a["bufferView"].as_u64().unwrap() as usize];
        let per = match (
            a["componentType"].as_u64().unwrap(),
            a["type"].as_str().unwrap(),
        ) {
            (5126, "VEC3") => 12,
            (5125, "SCALAR") => 4,
            other => panic!("unexpected accessor {other:?}"),
        };
        assert_eq!(
            a["count"].as_u64().unwrap() as usize * per,
            view["byteLength"].as_u64().unwrap() as usize
        );
    }
    let meshes = doc["meshes"].as_array().unwrap();
    let primitives = meshes[0]["primitives"].as_array().unwrap();
    assert!(primitives.len() >= 3, "obstacles, portals and regions");
    // Indices refer to existing positions of the primitive's own POSITION accessor; a
    // primitive without indices (the demo's path line strips, mode 3) draws its positions in
    // order, so it needs at least two.
    for p in primitives {
        let pos = &accessors[p["attributes"]["POSITION"].as_u64().unwrap() as usize];
        assert_eq!(pos["type"], "VEC3");
        let positions = pos["count"].as_u64().unwrap() as usize;
        let Some(indices) = p["indices"].as_u64() else {
            assert_eq!(p["mode"], 3, "only line strips come without indices: {p}");
            assert!(positions >= 2);
            continue;
        };
        let a = &accessors[indices as usize];
        let v = &views[a["bufferView"].as_u64().unwrap() as usize];
        let off = 20 + json_len + 8 + v["byteOffset"].as_u64().unwrap() as usize;
        for k in 0..a["count"].as_u64().unwrap() as usize {
            assert!(u32_at(b, off + 4 * k) < positions);
        }
    }
}

#[test]
fn pictures_of_the_wrong_kind_are_refused_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x");
    let json = dir.path().join("x.json");
    let o = finer(&[
        "decompose",
        &scene_file("box-room-3d"),
        "--svg",
        s(&out),
        "--json",
        s(&json),
    ]);
    assert_bad_input(&o, &["box-room-3d.scene.json", "--svg", "2D"]);
    let o = finer(&[
        "decompose",
        &scene_file("box-room-2d"),
        "--svg",
        s(&dir.path().join("y.svg")),
        "--glb",
        s(&out),
    ]);
    assert_bad_input(&o, &["box-room-2d.scene.json", "--glb", "3D"]);
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert!(left.is_empty(), "files left behind: {left:?}");
}

#[test]
fn bad_scenes_and_options_give_one_line_and_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let syntax = write(
        "syntax.scene.json",
        "{\"format\": \"finer-scene/1\",\n \"dim\": 2,\n \"bounds\": {\"min\": [0, 0] \"max\": [1, 1]}}",
    );
    let overlap = write(
        "overlap.scene.json",
        r#"{"format": "finer-scene/1", "dim": 2, "bounds": {"min": [0, 0], "max": [10, 6]},
            "obstacles": [{"name": "left", "box": {"min": [1, 1], "max": [3, 3]}},
                          {"name": "right", "box": {"min": [2, 2], "max": [4, 4]}}]}"#,
    );
    let huge = write(
        "huge.scene.json",
        r#"{"format": "finer-scene/1", "dim": 2, "bounds": {"min": [0, 0], "max": [10, 6]},
            "obstacles": [{"name": "tall", "box": {"min": [1, 1], "max": [3, 1e999]}}]}"#,
    );
    let missing = dir.path().join("missing.scene.json");
    // An output file that exists before a failed run must keep its contents.
    let json = write("keep.json", "old");
    let svg = dir.path().join("new.svg");
    let good = scene_file("box-room-2d");
    let cases: Vec<(Vec<String>, Vec<&str>)> = vec![
        (
            vec![s(&missing).into()],
            vec!["missing.scene.json", "cannot read"],
        ),
        (
            vec![s(&syntax).into()],
            vec!["syntax.scene.json:3:", "expected"],
        ),
        (
            vec![s(&overlap).into()],
            vec!["overlap.scene.json", "\"left\"", "\"right\"", "overlap"],
        ),
        (
            vec![s(&huge).into()],
            vec!["huge.scene.json", "\"tall\"", "finite"],
        ),
        (
            vec![good.clone(), "--resolution".into(), "0".into()],
            vec!["box-room-2d.scene.json", "resolution 0"],
        ),
        (
            vec![good.clone(), "--resolution".into(), "-1".into()],
            vec!["box-room-2d.scene.json", "resolution -1"],
        ),
        (
            vec![good.clone(), "--resolution".into(), "nan".into()],
            vec!["box-room-2d.scene.json", "resolution NaN"],
        ),
        (
            vec![good.clone(), "--resolution".into(), "abc".into()],
            vec!["'abc'", "--resolution"],
        ),
        (
            vec![good.clone(), "--resolution".into(), "1e-9".into()],
            vec!["box-room-2d.scene.json", "coarser"],
        ),
        (vec![good.clone(), "--bogus".into()], vec!["--bogus"]),
    ];
    // A missing argument names it.
    assert_bad_input(&finer(&["decompose"]), &["required", "<SCENE>"]);
    for (args, needles) in cases {
        let mut all = vec!["decompose".to_string()];
        all.extend(args.iter().cloned());
        all.extend([
            "--json".into(),
            s(&json).into(),
            "--svg".into(),
            s(&svg).into(),
        ]);
        let refs: Vec<&str> = all.iter().map(String::as_str).collect();
        let o = finer(&refs);
        assert_bad_input(&o, &needles);
        assert_eq!(std::fs::read_to_string(&json).unwrap(), "old", "{args:?}");
        assert!(!svg.exists(), "{args:?} left {svg:?}");
    }
    // Nothing else appeared in the directory (no temporary files either).
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        vec![
            "huge.scene.json",
            "keep.json",
            "overlap.scene.json",
            "syntax.scene.json"
        ]
    );
}

#[test]
fn demo_writes_a_summary_and_one_picture_per_bundled_scene() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("demo");
    let o = finer(&["demo", "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    let scenes = [
        ("box-room-3d", "glb"),
        ("box-room-2d", "svg"),
        ("two-pillars-3d", "glb"),
        ("three-boxes-3d", "glb"),
        ("random-polygons-2d", "svg"),
        ("maze-2d", "svg"),
    ];
    for (name, ext) in scenes {
        assert!(
            summary.contains(&format!("| {name} |")),
            "summary lacks {name}"
        );
        let picture = std::fs::read(out.join(format!("{name}.{ext}"))).unwrap();
        if ext == "svg" {
            check_svg(&String::from_utf8(picture).unwrap());
        } else {
            check_glb(&picture);
        }
        let report: Value = serde_json::from_slice(
            &std::fs::read(out.join(format!("{name}.decomposition.json"))).unwrap(),
        )
        .unwrap();
        check_report(&report, if ext == "svg" { 2 } else { 3 });
    }
    // Besides one picture per scene, the demo draws each 2D query's classes
    // (`NAME-QUERY-classes.svg`); nothing else.
    let mut pictures = 0;
    for e in std::fs::read_dir(&out).unwrap() {
        let n = e.unwrap().file_name().to_string_lossy().into_owned();
        if !(n.ends_with(".svg") || n.ends_with(".glb")) {
            continue;
        }
        if n.ends_with("-classes.svg") {
            assert!(
                scenes
                    .iter()
                    .any(|(name, _)| n.starts_with(&format!("{name}-"))),
                "{n}"
            );
            check_svg(&std::fs::read_to_string(out.join(&n)).unwrap());
        } else {
            pictures += 1;
        }
    }
    assert_eq!(pictures, scenes.len());
}
