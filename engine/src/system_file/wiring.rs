//! SSP connections through nested systems: a connection may end on a system's connector,
//! and another inside (or outside) that system go on from it. Following every chain from a
//! component's output (or a root system input) to the component inputs it reaches gives the
//! flat connections qcar runs, each with the transformations along its chain composed.

use modeldesc::BaseUnit;

use super::flat::Link;
use super::units::conversion;
use crate::transform::Transform;

/// One end of an SSP connection.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(super) enum Key {
    /// A component's connector: (flattened component name, connector).
    Component(String, String),
    /// A system's own connector: (flattened system path, "" for the root; connector).
    System(String, String),
}

impl Key {
    /// `component.variable` for a component's end; for a root input, its connector name.
    fn flat_name(&self) -> String {
        match self {
            Key::Component(c, v) => format!("{c}.{v}"),
            Key::System(s, v) if s.is_empty() => v.clone(),
            Key::System(s, v) => format!("{s}.{v}"),
        }
    }
}

/// One `ssd:Connection`, its ends resolved.
#[derive(Debug, Clone)]
pub(super) struct Edge {
    pub from: Key,
    pub to: Key,
    pub transform: Transform,
    /// Convert between the two ends' units (unless `suppressUnitConversion`).
    pub convert_units: bool,
    /// An `ssc:EnumerationMappingTransformation`: item names, resolved to values against the
    /// enumeration types of the chain's two component ends.
    pub items: Option<Vec<(String, String)>>,
    pub line: usize,
}

/// Each end's unit, where known, and the value of an enumeration item at a component end.
pub(super) trait Units {
    fn unit(&self, key: &Key) -> Option<(String, BaseUnit)>;
    fn item_value(&self, key: &Key, item: &str) -> Option<i32>;
}

/// The flat links: every chain of edges from a source (a component end, or a root input if
/// `root_inputs` is set) to a component end. Errors name the line of the edge at fault.
pub(super) fn resolve(
    edges: &[Edge],
    units: &dyn Units,
    root_inputs: bool,
) -> Result<Vec<Link>, (usize, String)> {
    let mut links = Vec::new();
    for (i, first) in edges.iter().enumerate() {
        let is_source = match &first.from {
            Key::Component(..) => true,
            Key::System(path, _) => path.is_empty() && root_inputs,
        };
        if !is_source {
            continue;
        }
        let mut chain = vec![i];
        follow(
            edges,
            units,
            &first.from,
            Transform::Identity,
            &mut chain,
            &mut links,
        )?;
    }
    for link in &mut links {
        resolve_items(link, units)?;
    }
    Ok(links)
}

/// Walks on from the last edge of `chain`.
fn follow(
    edges: &[Edge],
    units: &dyn Units,
    source: &Key,
    before: Transform,
    chain: &mut Vec<usize>,
    links: &mut Vec<Link>,
) -> Result<(), (usize, String)> {
    let Some(&last) = chain.last() else {
        return Ok(());
    };
    let edge = &edges[last];
    let step = edge_transform(edge, units)?;
    let transform = before.then(&step).ok_or_else(|| {
        (
            edge.line,
            "the transformations along this chain work on different types".to_owned(),
        )
    })?;
    let items = chain
        .iter()
        .filter_map(|&k| edges[k].items.clone())
        .collect::<Vec<_>>();
    if items.len() > 1 {
        return Err((
            edge.line,
            "more than one enumeration mapping along this chain".to_owned(),
        ));
    }
    match &edge.to {
        Key::Component(..) => links.push(Link {
            from: source.flat_name(),
            to: edge.to.flat_name(),
            transform,
            line: edge.line,
            items: items
                .into_iter()
                .next()
                .map(|names| (source.clone(), edge.to.clone(), names)),
        }),
        Key::System(..) => {
            for (j, next) in edges.iter().enumerate() {
                if next.from != edge.to {
                    continue;
                }
                if chain.contains(&j) {
                    return Err((
                        next.line,
                        "this connection closes a loop through system connectors".to_owned(),
                    ));
                }
                chain.push(j);
                follow(edges, units, source, transform.clone(), chain, links)?;
                chain.pop();
            }
        }
    }
    Ok(())
}

/// The enumeration mapping of `link` by item names, as a mapping of the two ends' values.
fn resolve_items(link: &mut Link, units: &dyn Units) -> Result<(), (usize, String)> {
    let Some((from, to, names)) = link.items.take() else {
        return Ok(());
    };
    let mut map = Vec::with_capacity(names.len());
    for (source, target) in &names {
        let value = |key: &Key, item: &str| {
            units.item_value(key, item).ok_or_else(|| {
                (
                    link.line,
                    format!("`{}` has no enumeration item `{item}`", key.flat_name()),
                )
            })
        };
        map.push((value(&from, source)?, value(&to, target)?));
    }
    link.transform = link
        .transform
        .then(&Transform::Integer(map))
        .ok_or_else(|| {
            (
                link.line,
                "an enumeration mapping on a connection that is not an enumeration".to_owned(),
            )
        })?;
    Ok(())
}

/// The edge's own transformation, then the conversion from its start's unit to its end's.
fn edge_transform(edge: &Edge, units: &dyn Units) -> Result<Transform, (usize, String)> {
    if !edge.convert_units {
        return Ok(edge.transform.clone());
    }
    let (Some((from_name, from)), Some((to_name, to))) =
        (units.unit(&edge.from), units.unit(&edge.to))
    else {
        return Ok(edge.transform.clone());
    };
    if from_name == to_name {
        return Ok(edge.transform.clone());
    }
    let convert = conversion(&from, &to).map_err(|why| {
        (
            edge.line,
            format!(
                "`{}` is in {from_name} and `{}` in {to_name}: the units are {why}",
                edge.from.flat_name(),
                edge.to.flat_name()
            ),
        )
    })?;
    edge.transform.then(&convert).ok_or_else(|| {
        (
            edge.line,
            format!(
                "a unit conversion ({from_name} to {to_name}) on a connection that is not Real"
            ),
        )
    })
}
