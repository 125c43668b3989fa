//! Reading the map: a road's fused profile, its passes, the roads.

use rusqlite::{OptionalExtension, params};

use super::{Store, blob};
use crate::error::MapError;
use crate::pass::{Pass, PassStatus, PassSummary};
use crate::profile::Profile;
use crate::road_id;

impl Store {
    /// Road `road`'s fused cells with centres in [from, to] m (the whole road for None), in the
    /// datum-corrected frame.
    pub fn profile(&self, road: &str, range: Option<(f64, f64)>) -> Result<Profile, MapError> {
        road_id::check(road, self.limits.max_id_chars)?;
        let range = range.map(|r| self.check_range(r)).transpose()?;
        let (offset_sum, fused) = self.road_row(road)?;
        let datum = if fused > 0 {
            offset_sum / fused as f64
        } else {
            0.0
        };
        let size = self.grid.cell_size;
        let shift = (datum / size).round() as i64;
        let (first, last) = match range {
            Some((from, to)) => (
                (from / size).ceil() as i64 + shift,
                (to / size).floor() as i64 + shift,
            ),
            None => {
                self.check_whole_road(road)?;
                (i64::MIN, i64::MAX)
            }
        };
        let mut profile = Profile {
            road: road.to_owned(),
            cell_size: size,
            datum,
            fused_passes: fused,
            positions: Vec::new(),
            heights: Vec::new(),
            sigmas: Vec::new(),
            counts: Vec::new(),
        };
        let mut statement = self.connection.prepare_cached(
            "SELECT cell, height, variance, passes FROM cells WHERE road_id = ?1 AND cell BETWEEN ?2 AND ?3 ORDER BY cell",
        )?;
        let mut rows = statement.query(params![road, first, last])?;
        while let Some(row) = rows.next()? {
            let cell: i64 = row.get(0)?;
            profile.positions.push((cell - shift) as f64 * size);
            profile.heights.push(row.get(1)?);
            profile.sigmas.push(row.get::<_, f64>(2)?.sqrt());
            profile.counts.push(row.get(3)?);
        }
        Ok(profile)
    }

    fn check_range(&self, (from, to): (f64, f64)) -> Result<(f64, f64), MapError> {
        let l = &self.limits;
        let bad = |m: String| Err(MapError::Invalid(m));
        if !from.is_finite() || !to.is_finite() {
            return bad(format!(
                "from = {from} m and to = {to} m must be finite numbers"
            ));
        }
        if from > to {
            return bad(format!("from = {from} m lies after to = {to} m"));
        }
        if to - from > l.max_query_length {
            return bad(format!(
                "from {from} m to {to} m is {} m, longer than the limit of {} m per query",
                to - from,
                l.max_query_length
            ));
        }
        if from < l.min_position || to > l.max_position {
            return bad(format!(
                "from {from} m to {to} m leaves the road's range of {} to {} m",
                l.min_position, l.max_position
            ));
        }
        Ok((from, to))
    }

    /// A query of a whole road returns no more cells than one of `max_query_length` m.
    fn check_whole_road(&self, road: &str) -> Result<(), MapError> {
        let cells: i64 = self.connection.query_row(
            "SELECT count(*) FROM cells WHERE road_id = ?1",
            [road],
            |r| r.get(0),
        )?;
        let most = (self.limits.max_query_length / self.grid.cell_size).floor() as i64;
        if cells > most {
            return Err(MapError::Invalid(format!(
                "road `{road}` has {cells} cells, more than the {most} of one query ({} m): give from and to",
                self.limits.max_query_length
            )));
        }
        Ok(())
    }

    /// The datum sum and fused count of a road; UnknownRoad if it has no row.
    fn road_row(&self, road: &str) -> Result<(f64, u64), MapError> {
        self.connection
            .query_row(
                "SELECT offset_sum, fused_passes FROM roads WHERE road_id = ?1",
                [road],
                |r| Ok((r.get::<_, f64>(0)?, r.get::<_, i64>(1)?)),
            )
            .optional()?
            .map(|(s, n)| (s, u64::try_from(n).unwrap_or(0)))
            .ok_or_else(|| MapError::UnknownRoad(road.to_owned()))
    }

    /// Every pass of a road, oldest first, without samples.
    pub fn passes(&self, road: &str) -> Result<Vec<PassSummary>, MapError> {
        road_id::check(road, self.limits.max_id_chars)?;
        self.road_row(road)?;
        let mut statement = self.connection.prepare_cached(
            "SELECT pass_id, vehicle_id, time, speed, samples, position_from, position_to, status,
                    offset_m, confidence, received
             FROM passes WHERE road_id = ?1 ORDER BY pass_id",
        )?;
        let rows = statement.query_map([road], |r| {
            Ok((
                PassSummary {
                    pass_id: r.get(0)?,
                    vehicle_id: r.get(1)?,
                    time: r.get(2)?,
                    speed: r.get(3)?,
                    samples: r.get::<_, i64>(4)?.try_into().unwrap_or(0),
                    from: r.get(5)?,
                    to: r.get(6)?,
                    status: PassStatus::Weak,
                    offset: r.get(8)?,
                    confidence: r.get(9)?,
                    received: r.get(10)?,
                },
                r.get::<_, String>(7)?,
            ))
        })?;
        rows.map(|row| {
            let (mut summary, status) = row?;
            summary.status = PassStatus::parse(&status)
                .ok_or_else(|| MapError::Damaged(format!("pass status `{status}`")))?;
            Ok(summary)
        })
        .collect()
    }

    /// One stored pass with its samples, as it was uploaded.
    pub fn pass(&self, road: &str, pass_id: i64) -> Result<Option<Pass>, MapError> {
        let row = self
            .connection
            .query_row(
                "SELECT vehicle_id, time, speed, positions, heights, sigmas FROM passes
                 WHERE road_id = ?1 AND pass_id = ?2",
                params![road, pass_id],
                |r| {
                    Ok((
                        r.get::<_, String>(0)?,
                        r.get::<_, f64>(1)?,
                        r.get::<_, f64>(2)?,
                        r.get::<_, Vec<u8>>(3)?,
                        r.get::<_, Vec<u8>>(4)?,
                        r.get::<_, Vec<u8>>(5)?,
                    ))
                },
            )
            .optional()?;
        row.map(|(vehicle_id, time, speed, p, h, s)| {
            Ok(Pass {
                vehicle_id,
                time,
                speed,
                positions: blob::decode(&p, "positions")?,
                heights: blob::decode(&h, "heights")?,
                sigmas: blob::decode(&s, "sigmas")?,
            })
        })
        .transpose()
    }

    /// The ids of every road, sorted.
    pub fn roads(&self) -> Result<Vec<String>, MapError> {
        let mut statement = self
            .connection
            .prepare_cached("SELECT road_id FROM roads ORDER BY road_id")?;
        let rows = statement.query_map([], |r| r.get(0))?;
        Ok(rows.collect::<Result<_, _>>()?)
    }

    /// How many passes and cells the file holds (the server's metrics).
    pub fn totals(&self) -> Result<(u64, u64), MapError> {
        let count = |sql: &str| -> Result<u64, MapError> {
            let n: i64 = self.connection.query_row(sql, [], |r| r.get(0))?;
            Ok(u64::try_from(n).unwrap_or(0))
        };
        Ok((
            count("SELECT count(*) FROM passes")?,
            count("SELECT count(*) FROM cells")?,
        ))
    }
}
