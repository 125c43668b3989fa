//! The V2I service over 127.0.0.1: the same answers as the file, 4 writers x 200 passes with
//! nothing lost, every bad input answered with a 4xx and a message naming the problem.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::net::SocketAddr;
use std::time::Duration;

use engine::road::RoadClass;
use roadmap::client::{EmbeddedClient, HttpClient};
use roadmap::server::RunningServer;
use roadmap::store::{Options, Store};
use roadmap::synthetic::SyntheticPass;
use roadmap::{AlignConfig, ClientError, Limits, MapClient, PassStatus};

fn local() -> SocketAddr {
    SocketAddr::from(([127, 0, 0, 1], 0))
}

fn start(options: &Options) -> (tempfile::TempDir, RunningServer) {
    let dir = tempfile::tempdir().unwrap();
    let server = RunningServer::start(&dir.path().join("map.sqlite"), local(), options).unwrap();
    (dir, server)
}

/// Status and body of a raw request (ureq, errors as answers), 10 s at most.
fn request(method: &str, url: &str, body: Option<&[u8]>) -> (u16, String) {
    let agent: ureq::Agent = ureq::Agent::config_builder()
        .http_status_as_error(false)
        .timeout_global(Some(Duration::from_secs(10)))
        .build()
        .into();
    let mut response = match (method, body) {
        ("POST", Some(b)) => agent
            .post(url)
            .content_type("application/json")
            .send(b)
            .unwrap(),
        ("GET", None) => agent.get(url).call().unwrap(),
        ("DELETE", None) => agent.delete(url).call().unwrap(),
        _ => unreachable!(),
    };
    let status = response.status().as_u16();
    (status, response.body_mut().read_to_string().unwrap())
}

#[test]
fn the_server_answers_as_the_file_does() {
    let truth = common::iso_road(RoadClass::C, 5);
    let (_dir, server) = start(&Options::default());
    let file_dir = tempfile::tempdir().unwrap();
    let mut file = EmbeddedClient::new(Store::open(&file_dir.path().join("m.sqlite")).unwrap());
    let mut http = HttpClient::new(&server.url()).unwrap();
    let clients: [&mut dyn MapClient; 2] = [&mut file, &mut http];
    let mut answers = Vec::new();
    for client in clients {
        let mut receipts = Vec::new();
        for (i, gnss) in [0.0, 2.5, -1.5].into_iter().enumerate() {
            let mut spec = SyntheticPass::new("car", 200.0, 50 + i as u64);
            spec.gnss_offset = gnss;
            receipts.push(client.upload("road-1", &spec.synthesize(&truth)).unwrap());
        }
        let profile = client.profile("road-1", Some((10.0, 150.0))).unwrap();
        let passes = client.passes("road-1").unwrap();
        let unknown = client.profile("no-such-road", None).unwrap_err();
        assert!(matches!(unknown, ClientError::UnknownRoad(_)), "{unknown}");
        answers.push((receipts, profile, passes));
    }
    let (file, http) = (&answers[0], &answers[1]);
    assert_eq!(file.0, http.0, "receipts");
    assert_eq!(file.1, http.1, "profiles, bit for bit through JSON");
    assert_eq!(file.2.len(), 3);
    for (a, b) in file.2.iter().zip(&http.2) {
        assert_eq!(
            (a.pass_id, a.status, a.offset, a.confidence),
            (b.pass_id, b.status, b.offset, b.confidence)
        );
    }
    assert_eq!(http.1.positions.first(), Some(&10.0));
    assert!(http.1.counts.iter().all(|&c| c == 3));
    let (status, health) = request("GET", &format!("{}/health", server.url()), None);
    assert_eq!(status, 200);
    let health: serde_json::Value = serde_json::from_str(&health).unwrap();
    assert_eq!(
        health,
        serde_json::json!({"status": "ok", "schema_version": 1})
    );
    let (status, metrics) = request("GET", &format!("{}/metrics", server.url()), None);
    assert_eq!(status, 200);
    assert!(
        metrics.contains("qcar_map_passes_total{status=\"reference\"} 1"),
        "{metrics}"
    );
    assert!(
        metrics.contains("qcar_map_passes_total{status=\"aligned\"} 2"),
        "{metrics}"
    );
    assert!(metrics.contains("qcar_map_stored_passes 3"), "{metrics}");
    assert!(
        metrics.contains("qcar_map_errors_total{class=\"4xx\"} 1"),
        "{metrics}"
    );
    server.stop().unwrap();
}

#[test]
fn four_writers_of_200_passes_lose_nothing() {
    // Short passes (20 m) over the same stretch, so every one aligns and fuses: at the end each
    // cell must count every pass, and the list must hold each pass once.
    let options = Options {
        align: AlignConfig {
            window: 1.0,
            min_overlap: 10.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let (_dir, server) = start(&options);
    let truth = common::iso_road(RoadClass::C, 8);
    let mut reference = SyntheticPass::new("reference", 20.0, 1);
    reference.spacing = 0.05;
    let mut client = HttpClient::new(&server.url()).unwrap();
    client
        .upload("busy", &reference.synthesize(&truth))
        .unwrap();
    let writers: Vec<_> = (0..4u64)
        .map(|w| {
            let url = server.url();
            std::thread::spawn(move || {
                let truth = common::iso_road(RoadClass::C, 8);
                let mut client = HttpClient::new(&url).unwrap();
                (0..200u64)
                    .map(|i| {
                        let mut spec = SyntheticPass::new(&format!("w{w}"), 20.0, 1000 * w + i);
                        spec.spacing = 0.05;
                        let receipt = client.upload("busy", &spec.synthesize(&truth)).unwrap();
                        assert_eq!(receipt.status, PassStatus::Aligned, "{receipt:?}");
                        receipt.pass_id
                    })
                    .collect::<Vec<_>>()
            })
        })
        .collect();
    let mut ids: Vec<i64> = writers
        .into_iter()
        .flat_map(|w| w.join().unwrap())
        .collect();
    ids.sort_unstable();
    ids.dedup();
    assert_eq!(ids.len(), 800);
    let passes = client.passes("busy").unwrap();
    assert_eq!(passes.len(), 801);
    for w in 0..4 {
        assert_eq!(
            passes
                .iter()
                .filter(|p| p.vehicle_id == format!("w{w}"))
                .count(),
            200
        );
    }
    let profile = client.profile("busy", None).unwrap();
    assert_eq!(profile.fused_passes, 801);
    // Interior cells (away from the ends, where a pass's shift may leave a cell out).
    let inner: Vec<u32> = profile
        .positions
        .iter()
        .zip(&profile.counts)
        .filter(|(x, _)| **x > 1.0 && **x < 19.0)
        .map(|(_, c)| *c)
        .collect();
    assert!(!inner.is_empty());
    assert!(inner.iter().all(|&c| c == 801), "{:?}", &inner[..10]);
    server.stop().unwrap();
}

/// A valid pass body with `field` replaced by `value` (raw JSON text).
fn body_with(field: &str, value: &str) -> String {
    let mut fields = vec![
        ("vehicle_id", r#""car-1""#.to_owned()),
        ("time", "1700000000.0".to_owned()),
        ("speed", "20.0".to_owned()),
        ("positions", "[0.0, 0.1, 0.2, 0.3]".to_owned()),
        ("heights", "[0.0, 0.001, 0.002, 0.001]".to_owned()),
        ("sigmas", "[0.005, 0.005, 0.005, 0.005]".to_owned()),
    ];
    match fields.iter_mut().find(|f| f.0 == field) {
        Some(f) => f.1 = value.to_owned(),
        None => fields.push((field_name(field), value.to_owned())),
    }
    let inner: Vec<String> = fields
        .iter()
        .map(|(k, v)| format!("\"{k}\": {v}"))
        .collect();
    format!("{{{}}}", inner.join(", "))
}

fn field_name(field: &str) -> &'static str {
    Box::leak(field.to_owned().into_boxed_str())
}

#[test]
fn every_bad_input_is_answered_with_a_4xx_naming_the_problem() {
    let options = Options {
        limits: Limits {
            max_body_bytes: 64 << 10,
            ..Default::default()
        },
        ..Default::default()
    };
    let (_dir, server) = start(&options);
    let url = server.url();
    let post = |road: &str, body: &str| {
        request(
            "POST",
            &format!("{url}/roads/{road}/passes"),
            Some(body.as_bytes()),
        )
    };
    let good = body_with("time", "1700000000.0");
    assert_eq!(post("r", &good).0, 201);
    let big = format!("[{}]", vec!["0.001"; 20_000].join(","));
    let far = "[0.0, 1.0, 5000000.0, 10000000.0]";
    let cases: Vec<(String, u16, &str)> = vec![
        (
            body_with("heights", "[0.0, NaN, 0.0, 0.0]"),
            400,
            "heights[1]: `NaN` is not a number in JSON",
        ),
        (
            body_with("heights", "[0.0, Infinity, 0.0, 0.0]"),
            400,
            "heights[1]: `Infinity` is not a number",
        ),
        (
            body_with("sigmas", "[0.005, -Infinity, 0.005, 0.005]"),
            400,
            "sigmas[1]: `-Infinity` is not a number",
        ),
        (
            body_with("heights", "[0.0, 1e400, 0.0, 0.0]"),
            400,
            "heights[1]: number out of range",
        ),
        (
            body_with("positions", "[0.0, 0.2, 0.1, 0.3]"),
            422,
            "positions must be strictly increasing: positions[2] = 0.1 m follows positions[1] = 0.2 m",
        ),
        (
            body_with("positions", "[0.0, 0.1, 0.1, 0.3]"),
            422,
            "positions[2] = 0.1 m follows positions[1] = 0.1 m",
        ),
        (
            body_with("colour", r#""red""#),
            400,
            "unknown field `colour`",
        ),
        (
            body_with("positions", far),
            422,
            "positions[2] = 5000000 m is not a position within the road, -1000 to 100000 m (a road is at most 100 km)",
        ),
        (
            body_with("heights", "[0.0, 0.001]"),
            422,
            "one entry per sample, not 4, 2 and 4",
        ),
        (
            body_with("sigmas", "[0.005, 0.0, 0.005, 0.005]"),
            422,
            "sigmas[1] = 0 m is not a positive sigma",
        ),
        (
            body_with("heights", "[0.0, 11.0, 0.0, 0.0]"),
            422,
            "heights[1] = 11 m is not a finite height of at most 10 m",
        ),
        (
            body_with("speed", "-3"),
            422,
            "speed = -3 m/s must be positive",
        ),
        (
            body_with("vehicle_id", r#""car one""#),
            422,
            "vehicle_id `car one` has the character ' '",
        ),
        (
            body_with("heights", "[0.0, null, 0.0, 0.0]"),
            400,
            "heights[1]: invalid type: null, expected f64",
        ),
        (
            body_with("heights", r#"[0.0, "0.1", 0.0, 0.0]"#),
            400,
            "heights[1]: invalid type: string",
        ),
        (
            r#"{"vehicle_id": "car-1"}"#.to_owned(),
            400,
            "missing field `time`",
        ),
        (
            "not json".to_owned(),
            400,
            "the body must be one JSON object",
        ),
        (
            "{not json".to_owned(),
            400,
            "key must be a string at line 1 column 2",
        ),
        (
            r#"["car-1", 0, 1, [0, 1], [0, 0], [1, 1]]"#.to_owned(),
            400,
            "the body must be one JSON object",
        ),
        (String::new(), 400, "the body is empty"),
        (
            format!("{good} {good}"),
            400,
            "the body goes on after the JSON value",
        ),
        (
            body_with("heights", &big),
            413,
            "the body is larger than the limit of 65536 bytes",
        ),
    ];
    for (body, status, message) in &cases {
        let (got, text) = post("r", body);
        assert_eq!(got, *status, "{message}: {text}");
        let error: serde_json::Value = serde_json::from_str(&text).unwrap();
        let error = error["error"].as_str().unwrap();
        assert!(error.contains(message), "expected `{message}` in `{error}`");
    }
    // Road ids, queries, endpoints, methods.
    let get = |path: &str| request("GET", &format!("{url}{path}"), None);
    let checks: Vec<((u16, String), u16, &str)> = vec![
        (
            post("a%20b", &good),
            422,
            "road id `a b` has the character ' '",
        ),
        (
            post(&"x".repeat(65), &good),
            422,
            "road id has 65 characters, more than the limit of 64",
        ),
        (
            get("/roads/r/profile?from=5&to=1"),
            422,
            "from = 5 m lies after to = 1 m",
        ),
        (get("/roads/r/profile?from=abc&to=1"), 400, "from"),
        (
            get("/roads/r/profile?from=0&to=30000"),
            422,
            "longer than the limit of 20000 m per query",
        ),
        (
            get("/roads/r/profile?from=0&to=1e7"),
            422,
            "longer than the limit",
        ),
        (get("/roads/r/profile?from=0"), 400, "give both from and to"),
        (
            get("/roads/r/profile?from=0&to=1&step=2"),
            400,
            "unknown field `step`",
        ),
        (
            get("/roads/nowhere/profile"),
            404,
            "no road `nowhere` in the map",
        ),
        (
            get("/roads/nowhere/passes"),
            404,
            "no road `nowhere` in the map",
        ),
        (get("/nothing"), 404, "no endpoint GET /nothing"),
        (
            request("DELETE", &format!("{url}/roads/r/passes"), None),
            405,
            "/roads/r/passes does not take DELETE",
        ),
    ];
    for ((got, text), status, message) in &checks {
        assert_eq!(got, status, "{message}: {text}");
        assert!(text.contains(message), "expected `{message}` in `{text}`");
    }
    // Nothing refused reached the map.
    assert_eq!(get("/roads/r/passes").1.matches("pass_id").count(), 1);
    server.stop().unwrap();
}
