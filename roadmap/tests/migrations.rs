//! The schema: made from an empty file, re-opened without change, a newer file refused, the
//! cell size fixed at creation.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use roadmap::store::migrate;
use roadmap::store::{Options, Store};
use roadmap::{MapError, Pass};

fn tables(path: &std::path::Path) -> Vec<String> {
    let connection = rusqlite::Connection::open(path).unwrap();
    let mut statement = connection
        .prepare("SELECT name FROM sqlite_master WHERE type IN ('table', 'index') AND name NOT LIKE 'sqlite_%' ORDER BY name")
        .unwrap();
    statement
        .query_map([], |r| r.get(0))
        .unwrap()
        .collect::<Result<_, _>>()
        .unwrap()
}

fn pass() -> Pass {
    Pass {
        vehicle_id: "v".into(),
        time: 1.0,
        speed: 10.0,
        positions: (0..100).map(|i| i as f64 * 0.1).collect(),
        heights: (0..100).map(|i| (i as f64 * 0.3).sin() * 0.01).collect(),
        sigmas: vec![0.004; 100],
    }
}

#[test]
fn an_empty_file_gets_every_migration() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("map.sqlite");
    std::fs::write(&path, b"").unwrap();
    let store = Store::open(&path).unwrap();
    assert_eq!(store.schema_version().unwrap(), migrate::latest());
    assert_eq!(migrate::latest(), 1);
    assert_eq!(
        tables(&path),
        ["cells", "meta", "passes", "passes_by_road", "roads"]
    );
    let connection = rusqlite::Connection::open(&path).unwrap();
    let mode: String = connection
        .query_row("PRAGMA journal_mode", [], |r| r.get(0))
        .unwrap();
    assert_eq!(mode, "wal");
    let size: String = connection
        .query_row("SELECT value FROM meta WHERE key = 'cell_size'", [], |r| {
            r.get(0)
        })
        .unwrap();
    assert_eq!(size, "0.05");
}

#[test]
fn reopening_changes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("map.sqlite");
    let mut store = Store::open(&path).unwrap();
    store.upload("r", &pass()).unwrap();
    let profile = store.profile("r", None).unwrap();
    drop(store);
    for _ in 0..3 {
        let mut connection = rusqlite::Connection::open(&path).unwrap();
        assert_eq!(migrate::migrate(&mut connection, "map").unwrap(), 0);
        let store = Store::open(&path).unwrap();
        assert_eq!(store.profile("r", None).unwrap(), profile);
        assert_eq!(store.passes("r").unwrap().len(), 1);
    }
}

#[test]
fn a_newer_file_and_another_cell_size_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("map.sqlite");
    drop(Store::open(&path).unwrap());
    let error = Store::open_with(
        &path,
        &Options {
            cell_size: Some(0.1),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(
        error
            .to_string()
            .contains("cells are 0.05 m, not the 0.1 m"),
        "{error}"
    );
    let connection = rusqlite::Connection::open(&path).unwrap();
    connection.pragma_update(None, "user_version", 7).unwrap();
    drop(connection);
    let error = Store::open(&path).unwrap_err();
    assert!(matches!(error, MapError::Schema { .. }));
    assert!(
        error
            .to_string()
            .contains("schema version is 7, newer than this program's 1"),
        "{error}"
    );
}
