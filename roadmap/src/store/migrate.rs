//! Versioned schema migrations: the numbered files of `roadmap/migrations`, each applied once in
//! its own transaction, the version kept in `PRAGMA user_version`.
//!
//! A new migration is a new file `NNNN_what.sql` and one more line in [`MIGRATIONS`]; a file
//! once released never changes. Opening a file runs the missing ones, so re-opening is a no-op
//! and an older file is brought up to date; a file of a newer version is refused.

use rusqlite::Connection;

use crate::error::MapError;

/// (version, SQL), in order; version n brings the schema from n - 1 to n.
pub const MIGRATIONS: &[(u32, &str)] = &[(1, include_str!("../../migrations/0001_init.sql"))];

/// The schema version this code writes.
pub fn latest() -> u32 {
    MIGRATIONS.last().map_or(0, |m| m.0)
}

/// The file's schema version.
pub fn version(connection: &Connection) -> Result<u32, MapError> {
    Ok(connection.pragma_query_value(None, "user_version", |row| row.get(0))?)
}

/// Applies every migration newer than the file's version; returns how many ran.
pub fn migrate(connection: &mut Connection, path: &str) -> Result<usize, MapError> {
    let current = version(connection)?;
    if current > latest() {
        return Err(MapError::Schema {
            path: path.to_owned(),
            message: format!(
                "the map's schema version is {current}, newer than this program's {}",
                latest()
            ),
        });
    }
    let mut applied = 0;
    for (number, sql) in MIGRATIONS.iter().filter(|m| m.0 > current) {
        let transaction =
            connection.transaction_with_behavior(rusqlite::TransactionBehavior::Immediate)?;
        // Another process may have migrated between our read and our lock.
        if version(&transaction)? >= *number {
            continue;
        }
        transaction.execute_batch(sql)?;
        transaction.pragma_update(None, "user_version", number)?;
        transaction.commit()?;
        applied += 1;
    }
    Ok(applied)
}
