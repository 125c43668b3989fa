-- Schema version 1 of the road map. Applied by roadmap::store::migrate, which then sets
-- PRAGMA user_version = 1. Positions in m, heights in m, variances in m^2, times in s since
-- 1970-01-01T00:00:00Z.

-- Settings fixed when the file is made: `cell_size` (m, decimal text).
CREATE TABLE meta (
    key TEXT PRIMARY KEY,
    value TEXT NOT NULL
) WITHOUT ROWID;

-- One row per road with at least one pass. The datum (m) is offset_sum / fused_passes.
CREATE TABLE roads (
    road_id TEXT PRIMARY KEY,
    offset_sum REAL NOT NULL DEFAULT 0,
    fused_passes INTEGER NOT NULL DEFAULT 0,
    created REAL NOT NULL
) WITHOUT ROWID;

-- Every pass as it came, fused or not. positions, heights, sigmas: the samples as packed
-- little-endian IEEE 754 doubles, 8 bytes each, `samples` of them. offset_m: the shift added to
-- the positions to lay the pass on the cells; confidence: the peak Pearson r of the alignment.
CREATE TABLE passes (
    pass_id INTEGER PRIMARY KEY,
    road_id TEXT NOT NULL REFERENCES roads (road_id),
    vehicle_id TEXT NOT NULL,
    time REAL NOT NULL,
    speed REAL NOT NULL,
    samples INTEGER NOT NULL,
    position_from REAL NOT NULL,
    position_to REAL NOT NULL,
    positions BLOB NOT NULL,
    heights BLOB NOT NULL,
    sigmas BLOB NOT NULL,
    status TEXT NOT NULL CHECK (status IN ('reference', 'aligned', 'weak', 'no_overlap')),
    offset_m REAL,
    confidence REAL,
    reason TEXT,
    received REAL NOT NULL
);
CREATE INDEX passes_by_road ON passes (road_id, pass_id);

-- The fused map: cell c of a road has its centre at c * cell_size in the cells' frame.
CREATE TABLE cells (
    road_id TEXT NOT NULL,
    cell INTEGER NOT NULL,
    height REAL NOT NULL,
    variance REAL NOT NULL,
    passes INTEGER NOT NULL,
    PRIMARY KEY (road_id, cell)
) WITHOUT ROWID;
