//! An upload: check, align, store, fuse, in one write transaction.

use rusqlite::{OptionalExtension, Transaction, TransactionBehavior, params};

use super::{Store, blob, now};
use crate::align::{self, Alignment};
use crate::error::MapError;
use crate::fuse::Cell;
use crate::pass::{Pass, PassReceipt, PassStatus};
use crate::resample::Samples;
use crate::road_id;

/// The road's running datum: the sum of the offsets of its fused passes and their number.
#[derive(Debug, Clone, Copy, Default)]
struct Datum {
    offset_sum: f64,
    fused: u64,
}

impl Datum {
    fn mean(self) -> f64 {
        if self.fused == 0 {
            0.0
        } else {
            self.offset_sum / self.fused as f64
        }
    }
}

/// What to do with the pass.
struct Decision {
    status: PassStatus,
    offset: Option<f64>,
    confidence: Option<f64>,
    reason: Option<String>,
}

impl Store {
    /// Checks `pass`, aligns it to road `road`'s map, stores it and, if the alignment holds,
    /// fuses it. Nothing is written if any step fails.
    pub fn upload(&mut self, road: &str, pass: &Pass) -> Result<PassReceipt, MapError> {
        road_id::check(road, self.limits.max_id_chars)?;
        pass.validate(&self.limits)?;
        let grid = self.grid;
        let config = self.align;
        let transaction = self
            .connection
            .transaction_with_behavior(TransactionBehavior::Immediate)?;
        let datum = read_datum(&transaction, road)?;
        let (start, end) = pass.span();
        let reach = config.window + grid.cell_size;
        let centre = datum.mean();
        let map = read_cells(
            &transaction,
            road,
            ((start + centre - reach) / grid.cell_size).floor() as i64,
            ((end + centre + reach) / grid.cell_size).ceil() as i64,
        )?;
        let decision = if datum.fused == 0 {
            Decision {
                status: PassStatus::Reference,
                offset: Some(0.0),
                confidence: None,
                reason: None,
            }
        } else {
            let own = grid.resample(pass, 0.0);
            let heights = heights_only(&map);
            decide(align::align(
                &own,
                &heights,
                grid.cell_size,
                centre,
                &config,
            ))
        };
        let pass_id = insert_pass(&transaction, road, pass, &decision)?;
        let mut cells_fused = 0;
        if let (true, Some(offset)) = (decision.status.fused(), decision.offset) {
            let samples = grid.resample(pass, offset);
            cells_fused = fuse_cells(&transaction, road, &samples, &map)?;
            transaction.execute(
                "UPDATE roads SET offset_sum = offset_sum + ?2, fused_passes = fused_passes + 1 WHERE road_id = ?1",
                params![road, offset],
            )?;
        }
        transaction.commit()?;
        Ok(PassReceipt {
            pass_id,
            status: decision.status,
            offset: decision.offset,
            confidence: decision.confidence,
            cells_fused,
            reason: decision.reason,
        })
    }
}

fn decide(alignment: Alignment) -> Decision {
    match alignment {
        Alignment::Found { offset, confidence } => Decision {
            status: PassStatus::Aligned,
            offset: Some(offset),
            confidence: Some(confidence),
            reason: None,
        },
        Alignment::Weak {
            offset,
            confidence,
            reason,
        } => Decision {
            status: PassStatus::Weak,
            offset: Some(offset),
            confidence: Some(confidence),
            reason: Some(reason),
        },
        Alignment::NoOverlap { reason } => Decision {
            status: PassStatus::NoOverlap,
            offset: None,
            confidence: None,
            reason: Some(reason),
        },
    }
}

/// The road's datum, making the road's row if it has none.
fn read_datum(transaction: &Transaction<'_>, road: &str) -> Result<Datum, MapError> {
    let row = transaction
        .query_row(
            "SELECT offset_sum, fused_passes FROM roads WHERE road_id = ?1",
            [road],
            |r| Ok((r.get::<_, f64>(0)?, r.get::<_, i64>(1)?)),
        )
        .optional()?;
    match row {
        Some((offset_sum, fused)) => Ok(Datum {
            offset_sum,
            fused: u64::try_from(fused).unwrap_or(0),
        }),
        None => {
            transaction.execute(
                "INSERT INTO roads (road_id, created) VALUES (?1, ?2)",
                params![road, now()],
            )?;
            Ok(Datum::default())
        }
    }
}

/// The road's cells `first` to `last` (inclusive), each as its fused cell or nothing.
fn read_cells(
    transaction: &Transaction<'_>,
    road: &str,
    first: i64,
    last: i64,
) -> Result<Vec<(i64, Cell)>, MapError> {
    let mut statement = transaction.prepare_cached(
        "SELECT cell, height, variance, passes FROM cells WHERE road_id = ?1 AND cell BETWEEN ?2 AND ?3 ORDER BY cell",
    )?;
    let rows = statement.query_map(params![road, first, last], |r| {
        Ok((
            r.get::<_, i64>(0)?,
            Cell {
                height: r.get(1)?,
                variance: r.get(2)?,
                passes: r.get(3)?,
            },
        ))
    })?;
    Ok(rows.collect::<Result<_, _>>()?)
}

/// The map's cells as a dense run of heights for the alignment.
fn heights_only(map: &[(i64, Cell)]) -> Samples {
    let Some((first, _)) = map.first() else {
        return Samples {
            first: 0,
            values: Vec::new(),
        };
    };
    let last = map.last().map_or(*first, |c| c.0);
    let mut values = vec![None; usize::try_from(last - first + 1).unwrap_or(0)];
    for (c, cell) in map {
        if let Some(v) = usize::try_from(c - first)
            .ok()
            .and_then(|i| values.get_mut(i))
        {
            *v = Some((cell.height, cell.sigma()));
        }
    }
    Samples {
        first: *first,
        values,
    }
}

fn insert_pass(
    transaction: &Transaction<'_>,
    road: &str,
    pass: &Pass,
    decision: &Decision,
) -> Result<i64, MapError> {
    let (from, to) = pass.span();
    transaction.execute(
        "INSERT INTO passes (road_id, vehicle_id, time, speed, samples, position_from, position_to,
                             positions, heights, sigmas, status, offset_m, confidence, reason, received)
         VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15)",
        params![
            road,
            pass.vehicle_id,
            pass.time,
            pass.speed,
            pass.positions.len() as i64,
            from,
            to,
            blob::encode(&pass.positions),
            blob::encode(&pass.heights),
            blob::encode(&pass.sigmas),
            decision.status.as_str(),
            decision.offset,
            decision.confidence,
            decision.reason,
            now(),
        ],
    )?;
    Ok(transaction.last_insert_rowid())
}

/// Folds the resampled pass into the road's cells; returns how many cells it touched.
fn fuse_cells(
    transaction: &Transaction<'_>,
    road: &str,
    samples: &Samples,
    map: &[(i64, Cell)],
) -> Result<u64, MapError> {
    let mut statement = transaction.prepare_cached(
        "INSERT INTO cells (road_id, cell, height, variance, passes) VALUES (?1, ?2, ?3, ?4, ?5)
         ON CONFLICT (road_id, cell) DO UPDATE SET
             height = excluded.height, variance = excluded.variance, passes = excluded.passes",
    )?;
    let mut existing = map.iter().peekable();
    let mut count = 0;
    for (i, value) in samples.values.iter().enumerate() {
        let c = samples.first + i as i64;
        while existing.next_if(|e| e.0 < c).is_some() {}
        let old = existing.next_if(|e| e.0 == c).map(|e| e.1);
        if let Some((height, sigma)) = value {
            let cell = Cell::fold(old, *height, *sigma);
            statement.execute(params![road, c, cell.height, cell.variance, cell.passes])?;
            count += 1;
        }
    }
    Ok(count)
}
