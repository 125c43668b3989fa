//! The map in one SQLite file: the schema is `roadmap/migrations/*.sql` (documented there and
//! in the README), versioned by [`migrate`].
//!
//! The file is opened in WAL mode, so readers go on while one writer writes; an upload takes the
//! write lock first (`BEGIN IMMEDIATE`) and holds it while it reads the map, aligns and fuses,
//! so two uploads to the same road, from two threads or two processes, never fuse against a
//! stale map and none is lost. A writer waits up to 5 s for the lock.

mod blob;
pub mod migrate;
mod query;
mod upload;

use std::path::Path;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use rusqlite::{Connection, OptionalExtension};

use crate::align::AlignConfig;
use crate::error::MapError;
use crate::limits::Limits;
use crate::resample::Grid;

/// The grid of a new map, m.
pub const DEFAULT_CELL_SIZE: f64 = 0.05;

/// Longest stretch between two samples a cell is interpolated across, m.
pub const DEFAULT_MAX_GAP: f64 = 1.0;

/// How long a writer waits for another's lock.
const BUSY_TIMEOUT: Duration = Duration::from_secs(5);

/// How to open a map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// The cell size of a new file; an existing file keeps its own, and a different value here is
    /// an error. None: the file's, or [`DEFAULT_CELL_SIZE`] for a new one.
    pub cell_size: Option<f64>,
    pub max_gap: f64,
    pub align: AlignConfig,
    pub limits: Limits,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            cell_size: None,
            max_gap: DEFAULT_MAX_GAP,
            align: AlignConfig::default(),
            limits: Limits::default(),
        }
    }
}

/// An open map file.
pub struct Store {
    connection: Connection,
    grid: Grid,
    align: AlignConfig,
    limits: Limits,
}

impl std::fmt::Debug for Store {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Store")
            .field("path", &self.connection.path())
            .field("grid", &self.grid)
            .finish_non_exhaustive()
    }
}

impl Store {
    /// Opens (or creates) the map at `path` with the default options.
    pub fn open(path: &Path) -> Result<Self, MapError> {
        Self::open_with(path, &Options::default())
    }

    /// Opens (or creates) the map at `path`, bringing its schema up to date.
    pub fn open_with(path: &Path, options: &Options) -> Result<Self, MapError> {
        let name = path.display().to_string();
        check_options(options, &name)?;
        let mut connection = Connection::open(path)?;
        connection.busy_timeout(BUSY_TIMEOUT)?;
        let mode: String =
            connection.pragma_update_and_check(None, "journal_mode", "wal", |r| r.get(0))?;
        if !mode.eq_ignore_ascii_case("wal") {
            return Err(MapError::Schema {
                path: name,
                message: format!("cannot use write-ahead logging (journal mode stays `{mode}`)"),
            });
        }
        connection.pragma_update(None, "synchronous", "NORMAL")?;
        connection.pragma_update(None, "foreign_keys", "ON")?;
        migrate::migrate(&mut connection, &name)?;
        let cell_size = cell_size(&connection, options.cell_size, &name)?;
        Ok(Self {
            connection,
            grid: Grid {
                cell_size,
                max_gap: options.max_gap,
            },
            align: options.align,
            limits: options.limits,
        })
    }

    /// The file's path (empty for an in-memory database).
    pub fn path(&self) -> &str {
        self.connection.path().unwrap_or("")
    }

    /// The cell size of this map, m.
    pub fn cell_size(&self) -> f64 {
        self.grid.cell_size
    }

    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    pub fn align_config(&self) -> &AlignConfig {
        &self.align
    }

    /// The schema version of the file.
    pub fn schema_version(&self) -> Result<u32, MapError> {
        migrate::version(&self.connection)
    }
}

fn check_options(options: &Options, path: &str) -> Result<(), MapError> {
    let bad = |message: String| {
        Err(MapError::Schema {
            path: path.to_owned(),
            message,
        })
    };
    if let Some(c) = options.cell_size
        && !(c.is_finite() && (0.001..=10.0).contains(&c))
    {
        return bad(format!(
            "the cell size must lie in 0.001 to 10 m, not {c} m"
        ));
    }
    let a = &options.align;
    if !(a.window.is_finite() && a.window >= 0.0 && a.window <= 1000.0) {
        return bad(format!(
            "the search window must lie in 0 to 1000 m, not {} m",
            a.window
        ));
    }
    if !(a.min_correlation.is_finite() && (-1.0..=1.0).contains(&a.min_correlation)) {
        return bad(format!(
            "the correlation threshold must lie in -1 to 1, not {}",
            a.min_correlation
        ));
    }
    if !(a.min_overlap.is_finite() && a.min_overlap > 0.0) {
        return bad(format!(
            "the minimum overlap must be positive, not {} m",
            a.min_overlap
        ));
    }
    if !(options.max_gap.is_finite() && options.max_gap > 0.0) {
        return bad(format!(
            "the largest gap must be positive, not {} m",
            options.max_gap
        ));
    }
    Ok(())
}

/// The file's cell size, written on first open.
fn cell_size(connection: &Connection, wanted: Option<f64>, path: &str) -> Result<f64, MapError> {
    let stored: Option<String> = connection
        .query_row("SELECT value FROM meta WHERE key = 'cell_size'", [], |r| {
            r.get(0)
        })
        .optional()?;
    match stored {
        None => {
            let size = wanted.unwrap_or(DEFAULT_CELL_SIZE);
            connection.execute(
                "INSERT OR IGNORE INTO meta (key, value) VALUES ('cell_size', ?1)",
                [size.to_string()],
            )?;
            // Another process may have made the file at the same time: read what won.
            cell_size(connection, Some(size), path)
        }
        Some(text) => {
            let size: f64 = text
                .parse()
                .map_err(|_| MapError::Damaged(format!("cell_size `{text}` is not a number")))?;
            match wanted {
                Some(w) if w != size && stored_differs(w, size) => Err(MapError::Schema {
                    path: path.to_owned(),
                    message: format!("the map's cells are {size} m, not the {w} m asked for"),
                }),
                _ => Ok(size),
            }
        }
    }
}

fn stored_differs(a: f64, b: f64) -> bool {
    (a - b).abs() > 1e-12 * a.abs().max(b.abs())
}

/// Now, s since 1970.
fn now() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}
