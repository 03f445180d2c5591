//! `finer classify`, `finer classes` and `finer exists` run as a binary: the `finer-classes/1`
//! JSON with exactly the SPEC's keys (section 5), class lists whose paths classify back into
//! their own classes, existence answers with exit codes 0 / 1 and a certificate, pictures, and
//! bad input (exit 2, one stderr line naming the file, the object and the problem, no output
//! file left behind).

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a failure should panic

mod common;

use common::{finer, s, scene_file};

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::{Value, json};

fn stdout_json(o: &Output) -> Value {
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not JSON ({e}): {}\nstderr: {}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        )
    })
}

fn assert_ok(o: &Output) {
    assert_eq!(
        o.status.code(),
        Some(0),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Exit 2, nothing on stdout, one stderr line containing every needle.
fn assert_bad_input(o: &Output, needles: &[&str]) {
    assert_eq!(
        o.status.code(),
        Some(2),
        "stdout: {}\nstderr: {}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    let text = String::from_utf8_lossy(&o.stderr);
    let lines: Vec<&str> = text.lines().collect();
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

/// `c` or `h`/`z` followed by 16 lowercase hex digits.
fn is_key(text: &str, prefixes: &[char]) -> bool {
    let mut chars = text.chars();
    chars.next().is_some_and(|c| prefixes.contains(&c))
        && text.len() == 17
        && chars.all(|c| c.is_ascii_digit() || ('a'..='f').contains(&c))
}

fn write_paths(dir: &Path, name: &str, paths: &[(&str, Vec<Vec<f64>>)]) -> PathBuf {
    let doc = json!({
        "format": "finer-paths/1",
        "paths": paths.iter().map(|(n, w)| json!({"name": n, "waypoints": w})).collect::<Vec<_>>(),
    });
    let file = dir.join(name);
    std::fs::write(&file, serde_json::to_string_pretty(&doc).unwrap()).unwrap();
    file
}

/// Checks a `finer-classes/1` document against SPEC section 5 and returns, per path name, its
/// `(class, homotopy)`.
fn check_classes_report(v: &Value, names: &[&str]) -> Vec<(String, String)> {
    assert_eq!(keys(v), set(&["format", "paths", "classes"]));
    assert_eq!(v["format"], "finer-classes/1");
    let paths = v["paths"].as_array().unwrap();
    assert_eq!(paths.len(), names.len());
    let mut out = Vec::new();
    for (p, name) in paths.iter().zip(names) {
        assert_eq!(keys(p), set(&["name", "class", "homotopy", "word"]));
        assert_eq!(p["name"], *name, "paths keep input order");
        let class = p["class"].as_str().unwrap();
        let homotopy = p["homotopy"].as_str().unwrap();
        assert!(is_key(class, &['c']), "{class}");
        assert!(is_key(homotopy, &['h', 'z']), "{homotopy}");
        let word = p["word"].as_array().unwrap();
        assert!(!word.is_empty());
        assert!(word.iter().all(Value::is_string));
        out.push((class.to_string(), homotopy.to_string()));
    }
    // Classes: distinct keys, each with the homotopy of its paths; every path in exactly the
    // class with its key.
    let classes = v["classes"].as_array().unwrap();
    let mut seen = BTreeSet::new();
    let mut listed = Vec::new();
    for c in classes {
        assert_eq!(keys(c), set(&["class", "homotopy", "paths"]));
        let key = c["class"].as_str().unwrap();
        assert!(seen.insert(key.to_string()), "class {key} listed twice");
        for n in c["paths"].as_array().unwrap() {
            let n = n.as_str().unwrap();
            let i = names.iter().position(|x| *x == n).unwrap();
            assert_eq!(out[i].0, key, "path {n} listed under another class");
            assert_eq!(out[i].1, c["homotopy"].as_str().unwrap());
            listed.push(n.to_string());
        }
    }
    listed.sort();
    let mut all: Vec<String> = names.iter().map(|n| n.to_string()).collect();
    all.sort();
    assert_eq!(listed, all, "every path in exactly one class");
    let distinct: BTreeSet<&str> = out.iter().map(|x| x.0.as_str()).collect();
    assert_eq!(distinct.len(), classes.len());
    out
}

#[test]
fn classify_2d_box_room() {
    let dir = tempfile::tempdir().unwrap();
    let (st, g) = (vec![1.2, 3.1], vec![8.7, 2.9]);
    let paths = write_paths(
        dir.path(),
        "p.paths.json",
        &[
            (
                "below",
                vec![st.clone(), vec![3.0, 1.0], vec![7.0, 1.2], g.clone()],
            ),
            (
                "above",
                vec![st.clone(), vec![3.0, 5.0], vec![7.0, 4.8], g.clone()],
            ),
            (
                "below-too",
                vec![
                    st.clone(),
                    vec![2.0, 0.5],
                    vec![5.0, 1.6],
                    vec![8.0, 0.7],
                    g.clone(),
                ],
            ),
            (
                "around-twice",
                vec![
                    st.clone(),
                    vec![3.0, 1.0],
                    vec![7.0, 1.0],
                    vec![7.0, 5.0],
                    vec![3.0, 5.0],
                    vec![3.0, 1.0],
                    vec![7.0, 1.2],
                    g.clone(),
                ],
            ),
        ],
    );
    let o = finer(&["classify", &scene_file("box-room-2d"), s(&paths)]);
    assert_ok(&o);
    let names = ["below", "above", "below-too", "around-twice"];
    let r = check_classes_report(&stdout_json(&o), &names);
    assert_eq!(r[0], r[2], "two paths below the box: one class");
    assert_ne!(r[0].0, r[1].0);
    assert_ne!(r[0].1, r[1].1, "2D: below and above are not homotopic");
    assert_ne!(r[0].0, r[3].0);
    assert_ne!(
        r[0].1, r[3].1,
        "a loop around the box changes the homotopy class"
    );
    // --json writes the same document to a file and nothing to stdout.
    let out = dir.path().join("c.json");
    let o2 = finer(&[
        "classify",
        &scene_file("box-room-2d"),
        s(&paths),
        "--json",
        s(&out),
    ]);
    assert_ok(&o2);
    assert!(o2.stdout.is_empty());
    let from_file: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(from_file, stdout_json(&o));
}

#[test]
fn classify_3d_box_room_three_classes_one_homotopy() {
    let dir = tempfile::tempdir().unwrap();
    let (st, g) = (vec![1.2, 3.1, 0.9], vec![8.7, 2.9, 1.1]);
    let around = |y: f64, z: f64| vec![st.clone(), vec![3.5, y, z], vec![6.7, y, z], g.clone()];
    let paths = write_paths(
        dir.path(),
        "p.paths.json",
        &[
            ("left", around(1.0, 0.9)),
            ("right", around(5.0, 0.9)),
            ("over", around(3.0, 2.8)),
        ],
    );
    let o = finer(&["classify", &scene_file("box-room-3d"), s(&paths)]);
    assert_ok(&o);
    let v = stdout_json(&o);
    let r = check_classes_report(&v, &["left", "right", "over"]);
    let classes: BTreeSet<&str> = r.iter().map(|x| x.0.as_str()).collect();
    let homotopy: BTreeSet<&str> = r.iter().map(|x| x.1.as_str()).collect();
    assert_eq!(classes.len(), 3, "left, right, over");
    assert_eq!(homotopy.len(), 1, "all homotopic");
}

/// Parses `finer classes` output, checks its shape and returns the classes.
fn check_class_list(v: &Value, query: &str) -> Vec<Value> {
    assert_eq!(
        keys(v),
        set(&[
            "format",
            "query",
            "start",
            "goal",
            "homotopy_classes",
            "classes"
        ])
    );
    assert_eq!(v["format"], "finer-class-list/1");
    assert_eq!(v["query"], query);
    let classes = v["classes"].as_array().unwrap().clone();
    let mut last = 0.0;
    let mut h = BTreeSet::new();
    let mut c = BTreeSet::new();
    for e in &classes {
        assert_eq!(
            keys(e),
            set(&["class", "homotopy", "length", "waypoints", "word"])
        );
        let w = e["waypoints"].as_array().unwrap();
        assert_eq!(w.first().unwrap(), &v["start"]);
        assert_eq!(w.last().unwrap(), &v["goal"]);
        let len = e["length"].as_f64().unwrap();
        assert!(len >= last - 1e-9, "classes come shortest first");
        last = len;
        assert!(
            c.insert(e["class"].as_str().unwrap().to_string()),
            "distinct classes"
        );
        h.insert(e["homotopy"].as_str().unwrap().to_string());
    }
    assert_eq!(v["homotopy_classes"].as_u64().unwrap() as usize, h.len());
    classes
}

/// The listed paths, classified again, fall into exactly the listed classes.
fn classify_back(scene: &str, classes: &[Value]) {
    let dir = tempfile::tempdir().unwrap();
    let names: Vec<String> = (0..classes.len()).map(|i| format!("class-{i}")).collect();
    let paths: Vec<(&str, Vec<Vec<f64>>)> = classes
        .iter()
        .zip(&names)
        .map(|(c, n)| {
            (
                n.as_str(),
                serde_json::from_value(c["waypoints"].clone()).unwrap(),
            )
        })
        .collect();
    let file = write_paths(dir.path(), "back.paths.json", &paths);
    let o = finer(&["classify", scene, s(&file)]);
    assert_ok(&o);
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let r = check_classes_report(&stdout_json(&o), &names);
    for (c, (class, homotopy)) in classes.iter().zip(&r) {
        assert_eq!(c["class"].as_str().unwrap(), class);
        assert_eq!(c["homotopy"].as_str().unwrap(), homotopy);
    }
}

#[test]
fn classes_3d_box_room() {
    let scene = scene_file("box-room-3d");
    let o = finer(&["classes", &scene, "-k", "3"]);
    assert_ok(&o);
    let v = stdout_json(&o);
    let classes = check_class_list(&v, "across");
    assert_eq!(classes.len(), 3);
    assert_eq!(v["homotopy_classes"], 1, "box on the floor: no hole");
    classify_back(&scene, &classes);
    // One class per homotopy class: only one is left.
    let o = finer(&["classes", &scene, "-k", "3", "--distinct-homotopy"]);
    assert_ok(&o);
    assert_eq!(check_class_list(&stdout_json(&o), "across").len(), 1);
}

#[test]
fn classes_2d_with_query_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file("random-polygons-2d");
    let text: Value = serde_json::from_str(&std::fs::read_to_string(&scene).unwrap()).unwrap();
    let query = text["queries"].as_array().unwrap().last().unwrap()["name"]
        .as_str()
        .unwrap()
        .to_string();
    let svg = dir.path().join("classes.svg");
    let o = finer(&[
        "classes",
        &scene,
        "--query",
        &query,
        "-k",
        "4",
        "--svg",
        s(&svg),
    ]);
    assert_ok(&o);
    let v = stdout_json(&o);
    let classes = check_class_list(&v, &query);
    assert_eq!(classes.len(), 4);
    // 2D: classes are homotopy classes (Lemma `lemma:point_finer`).
    assert_eq!(v["homotopy_classes"], 4);
    classify_back(&scene, &classes);
    // The picture: one coloured line per class, each in its own colour.
    let text = std::fs::read_to_string(&svg).unwrap();
    let strokes = path_strokes(&text, "2.80");
    assert_eq!(strokes.len(), 4, "{strokes:?}");
    assert_eq!(strokes.iter().collect::<BTreeSet<_>>().len(), 4);
}

/// The `stroke` of every `<polyline>` with this `stroke-width`, after checking the SVG is well
/// formed with an `<svg>` root.
fn path_strokes(text: &str, width: &str) -> Vec<String> {
    let mut reader = quick_xml::Reader::from_str(text);
    let mut depth = 0i64;
    let mut root = None;
    let mut out = Vec::new();
    loop {
        match reader.read_event().unwrap() {
            quick_xml::events::Event::Start(e) => {
                if depth == 0 {
                    root = Some(String::from_utf8_lossy(e.name().as_ref()).into_owned());
                }
                depth += 1;
            }
            quick_xml::events::Event::End(_) => depth -= 1,
            quick_xml::events::Event::Empty(e) if e.name().as_ref() == b"polyline" => {
                let attr = |name: &[u8]| {
                    e.attributes()
                        .flatten()
                        .find(|a| a.key.as_ref() == name)
                        .map(|a| String::from_utf8_lossy(&a.value).into_owned())
                };
                if attr(b"stroke-width").as_deref() == Some(width) {
                    out.push(attr(b"stroke").unwrap());
                }
            }
            quick_xml::events::Event::Eof => break,
            _ => {}
        }
        assert!(depth >= 0);
    }
    assert_eq!(depth, 0, "unclosed elements");
    assert_eq!(root.as_deref(), Some("svg"));
    out
}

/// A room split by a wall with one gap of width 0.3, for a disc of `radius`.
fn gap_scene(dir: &Path, radius: f64) -> PathBuf {
    let doc = json!({
        "format": "finer-scene/1", "dim": 2,
        "bounds": {"min": [0, 0], "max": [10, 6]},
        "obstacles": [
            {"name": "low", "box": {"min": [4, 0], "max": [5, 2.9]}},
            {"name": "high", "box": {"min": [4, 3.2], "max": [5, 6]}}
        ],
        "robot": {"kind": "disc", "radius": radius},
        "queries": [
            {"name": "through", "start": [1, 3], "goal": [9, 3]},
            {"name": "same-side", "start": [1, 1], "goal": [3, 5]}
        ]
    });
    let file = dir.join(format!("gap-{radius}.scene.json"));
    std::fs::write(&file, doc.to_string()).unwrap();
    file
}

#[test]
fn exists_exit_codes_and_certificate() {
    let dir = tempfile::tempdir().unwrap();
    // The bundled ball cannot pass the 0.15 gap but can go around: a path exists.
    let o = finer(&["exists", &scene_file("three-boxes-3d")]);
    assert_ok(&o);
    let v = stdout_json(&o);
    assert_eq!(v["format"], "finer-existence/1");
    assert_eq!(v["exists"], true);
    assert_eq!(v["cut"], json!([]));

    // Radius 0.2 against a 0.3 gap: no path, exit 1, the cut on stdout and in the picture.
    let scene = gap_scene(dir.path(), 0.2);
    let svg = dir.path().join("cut.svg");
    let o = finer(&["exists", s(&scene), "--svg", s(&svg)]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(o.stderr.is_empty());
    let v = stdout_json(&o);
    assert_eq!(v["exists"], false);
    assert_eq!(v["query"], "through");
    let cut = v["cut"].as_array().unwrap();
    assert!(!cut.is_empty());
    for c in cut {
        assert!(c["width"].as_f64().unwrap() < 0.4, "{c}");
    }
    // `finer classes` on the same scene: no class, exit 1, the empty list on stdout.
    let o = finer(&["classes", s(&scene)]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(stdout_json(&o)["classes"], json!([]));
    let text = std::fs::read_to_string(&svg).unwrap();
    let red = path_strokes(&text, "5.00");
    assert!(red.iter().filter(|c| *c == "#e61414").count() >= cut.len());

    // The same scene's other query stays on one side: exit 0.
    let o = finer(&["exists", s(&scene), "--query", "same-side"]);
    assert_ok(&o);
    assert_eq!(stdout_json(&o)["exists"], true);
    // A thinner disc passes the gap.
    let o = finer(&["exists", s(&gap_scene(dir.path(), 0.1))]);
    assert_ok(&o);
    assert_eq!(stdout_json(&o)["exists"], true);
    // With --json, the answer goes to the file and the exit code still says "no".
    let out = dir.path().join("e.json");
    let o = finer(&["exists", s(&scene), "--json", s(&out)]);
    assert_eq!(o.status.code(), Some(1));
    assert!(o.stdout.is_empty());
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["exists"], false);
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file("box-room-2d");
    let out = dir.path().join("out.json");
    let outs = s(&out).to_string();

    // A paths file that does not exist.
    let missing = dir.path().join("missing.paths.json");
    let o = finer(&["classify", &scene, s(&missing), "--json", &outs]);
    assert_bad_input(&o, &["missing.paths.json"]);

    // JSON syntax: line and column.
    let broken = dir.path().join("broken.paths.json");
    std::fs::write(&broken, "{\"format\": \"finer-paths/1\",\n \"paths\": [,]}").unwrap();
    let o = finer(&["classify", &scene, s(&broken), "--json", &outs]);
    assert_bad_input(&o, &["broken.paths.json:2:12:"]);

    // A waypoint of the wrong length names the path.
    let wrong = write_paths(
        dir.path(),
        "wrong.paths.json",
        &[("short", vec![vec![1.0]])],
    );
    let o = finer(&["classify", &scene, s(&wrong), "--json", &outs]);
    assert_bad_input(&o, &["wrong.paths.json", "path \"short\"", "waypoint 0"]);

    // A path through the box names the path, the segment and the obstacle.
    let through = write_paths(
        dir.path(),
        "through.paths.json",
        &[
            ("fine", vec![vec![1.2, 3.1], vec![1.5, 0.5]]),
            ("through", vec![vec![1.2, 3.1], vec![8.7, 2.9]]),
        ],
    );
    let o = finer(&["classify", &scene, s(&through), "--json", &outs]);
    assert_bad_input(
        &o,
        &[
            "through.paths.json",
            "path \"through\"",
            "segment 0",
            "\"box\"",
        ],
    );

    // A waypoint outside the workspace.
    let outside = write_paths(
        dir.path(),
        "outside.paths.json",
        &[("far", vec![vec![1.0, 1.0], vec![50.0, 1.0]])],
    );
    let o = finer(&["classify", &scene, s(&outside), "--json", &outs]);
    assert_bad_input(&o, &["outside.paths.json", "path \"far\"", "waypoint 1"]);

    // Unknown query, for classes and exists.
    for cmd in ["classes", "exists"] {
        let o = finer(&[cmd, &scene, "--query", "nope", "--json", &outs]);
        assert_bad_input(&o, &["box-room-2d.scene.json", "no query named \"nope\""]);
    }

    // --svg of a 3D scene: refused, and neither the picture nor the JSON is written.
    let svg = dir.path().join("x.svg");
    for cmd in ["classes", "exists"] {
        let o = finer(&[
            cmd,
            &scene_file("box-room-3d"),
            "--svg",
            s(&svg),
            "--json",
            &outs,
        ]);
        assert_bad_input(&o, &["box-room-3d.scene.json", "2D"]);
        assert!(!svg.exists());
    }

    // A scene that does not parse: the scene file with line and column (`FILE:LINE:COLUMN`).
    let bad_scene = dir.path().join("bad.scene.json");
    std::fs::write(&bad_scene, "{\"format\": \"finer-scene/1\",\n\"dim\": 2,,}").unwrap();
    for args in [
        vec!["classify", s(&bad_scene), s(&wrong)],
        vec!["classes", s(&bad_scene)],
        vec!["exists", s(&bad_scene)],
    ] {
        let mut a = args.clone();
        a.extend(["--json", &outs]);
        let o = finer(&a);
        assert_bad_input(&o, &["bad.scene.json:2:"]);
    }

    // Usage: a missing argument.
    let o = finer(&["classify", &scene]);
    assert_eq!(o.status.code(), Some(2));

    assert!(
        !out.exists(),
        "no output file is left behind after bad input"
    );
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.ends_with(".paths.json") && !n.ends_with(".scene.json"))
        .collect();
    assert!(left.is_empty(), "stray files: {left:?}");
}
