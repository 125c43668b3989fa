//! `qcar map`: the demo meets the done-when bound, import/export round-trip a pass, `show`
//! draws the profile plot, `serve` answers over 127.0.0.1.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Command, Output, Stdio};
use std::time::Duration;

fn qcar(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_qcar"))
        .args(args)
        .output()
        .unwrap()
}

fn text(output: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    )
}

#[test]
fn the_demo_halves_the_error_of_one_pass_through_the_server() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    // A shorter road than the README's run (400 m), through a server on 127.0.0.1.
    let output = qcar(&[
        "map",
        "demo",
        "--serve",
        "--length",
        "400",
        "--plot",
        "100",
        "110",
        "--output-dir",
        out,
    ]);
    let log = text(&output);
    assert!(output.status.success(), "{log}");
    assert!(
        log.contains("at most half the error of one pass (shape RMS): yes"),
        "{log}"
    );
    assert_eq!(log.matches(" aligned ").count(), 9, "{log}");
    for name in [
        "map.csv",
        "truth.csv",
        "map_demo.png",
        "map_demo.svg",
        "map_demo_shape.png",
        "map.sqlite",
    ] {
        assert!(dir.path().join(name).exists(), "{name} missing: {log}");
    }
    let png = std::fs::read(dir.path().join("map_demo.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let svg = std::fs::read_to_string(dir.path().join("map_demo.svg")).unwrap();
    for label in [
        "true road",
        "map + 2 sigma",
        "map - 2 sigma",
        "road height (mm)",
    ] {
        assert!(svg.contains(label), "{label} not in the SVG");
    }
    // The file the server filled opens as a map: show and export read it.
    let db = dir.path().join("map.sqlite");
    let db = db.to_str().unwrap();
    let figure = dir.path().join("show.png");
    let output = qcar(&[
        "map",
        "show",
        "--db",
        db,
        "--road",
        "iso-c",
        "--from",
        "50",
        "--to",
        "60",
        "--truth",
        dir.path().join("truth.csv").to_str().unwrap(),
        "--output",
        figure.to_str().unwrap(),
    ]);
    let log = text(&output);
    assert!(output.status.success(), "{log}");
    assert!(log.contains("10 passes stored"), "{log}");
    assert!(
        log.contains("201 cells of 0.05 m from 50.00 m to 60.00 m"),
        "{log}"
    );
    assert!(figure.exists());
}

#[test]
fn import_and_export_round_trip_a_pass() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("pass.csv");
    let mut body = String::from("position_m,height_m,sigma_m\n");
    for i in 0..=400 {
        let x = i as f64 * 0.05;
        body.push_str(&format!("{x},{},0.004\n", 0.01 * (x * 1.3).sin()));
    }
    std::fs::write(&csv, body).unwrap();
    let db = dir.path().join("m.sqlite");
    let db = db.to_str().unwrap();
    let output = qcar(&[
        "map",
        "import",
        "--db",
        db,
        "--road",
        "r1",
        csv.to_str().unwrap(),
    ]);
    let log = text(&output);
    assert!(output.status.success(), "{log}");
    assert!(
        log.contains("pass 1 reference, offset 0.000 m, confidence none, 401 cells fused"),
        "{log}"
    );
    let exported = dir.path().join("out.csv");
    let output = qcar(&[
        "map",
        "export",
        "--db",
        db,
        "--road",
        "r1",
        "--output",
        exported.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", text(&output));
    let rows: Vec<String> = std::fs::read_to_string(&exported)
        .unwrap()
        .lines()
        .map(str::to_owned)
        .collect();
    assert_eq!(rows[0], "position_m,height_m,sigma_m,passes");
    assert_eq!(rows.len(), 402);
    // Cell 100 at 5 m holds the sample at 5 m as it was written.
    let cell: Vec<f64> = rows[101].split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(cell, [5.0, 0.01 * (5.0f64 * 1.3).sin(), 0.004, 1.0]);
    // A bad pass is refused with the map's message.
    std::fs::write(&csv, "position_m,height_m,sigma_m\n0,0,0.004\n0,0,0.004\n").unwrap();
    let output = qcar(&[
        "map",
        "import",
        "--db",
        db,
        "--road",
        "r1",
        csv.to_str().unwrap(),
    ]);
    assert!(!output.status.success());
    assert!(
        text(&output).contains("positions must be strictly increasing"),
        "{}",
        text(&output)
    );
}

#[test]
fn serve_answers_on_127_0_0_1() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("served.sqlite");
    let mut child = Command::new(env!("CARGO_BIN_EXE_qcar"))
        .args([
            "map",
            "serve",
            "--db",
            db.to_str().unwrap(),
            "--bind",
            "127.0.0.1:0",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let address = line.trim().rsplit("http://").next().unwrap().to_owned();
    let mut stream = TcpStream::connect(&address).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(10)))
        .unwrap();
    stream
        .write_all(b"GET /health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
        .unwrap();
    let mut answer = String::new();
    stream.read_to_string(&mut answer).unwrap();
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(answer.starts_with("HTTP/1.1 200"), "{answer}");
    assert!(answer.contains(r#""status":"ok""#), "{answer}");
    assert!(db.exists());
}
