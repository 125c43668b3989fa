//! What a connection does to a value between the output and the input: nothing, as a TOML
//! experiment connects, or one of SSP 1.0's connection transformations (a linear map, which
//! also carries a unit conversion, or a mapping of Integer, Enumeration or Boolean values).
//!
//! Applied when the input is set, after the source's value is gathered, so a connection
//! without one costs nothing.

use crate::participant::PortType;

/// A connection's transformation.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Transform {
    #[default]
    Identity,
    /// `input = factor * output + offset` (Real to Real).
    Linear { factor: f64, offset: f64 },
    /// Integer (and enumeration) values mapped one to one; a value not in the map passes as it
    /// is.
    Integer(Vec<(i32, i32)>),
    /// Boolean values mapped; a value not in the map passes as it is.
    Boolean(Vec<(bool, bool)>),
}

impl Transform {
    /// The port type the transformation works on, if it is not the identity.
    pub fn kind(&self) -> Option<PortType> {
        match self {
            Self::Identity => None,
            Self::Linear { .. } => Some(PortType::Real),
            Self::Integer(_) => Some(PortType::Integer),
            Self::Boolean(_) => Some(PortType::Boolean),
        }
    }

    /// Whether the value passes unchanged.
    pub fn is_identity(&self) -> bool {
        match self {
            Self::Identity => true,
            Self::Linear { factor, offset } => *factor == 1.0 && *offset == 0.0,
            Self::Integer(map) => map.iter().all(|(a, b)| a == b),
            Self::Boolean(map) => map.iter().all(|(a, b)| a == b),
        }
    }

    /// The two transformations one after the other (`self` first), for connections that pass
    /// through nested systems; `None` if they work on different types.
    pub fn then(&self, next: &Transform) -> Option<Transform> {
        Some(match (self, next) {
            (Self::Identity, t) | (t, Self::Identity) => t.clone(),
            (
                Self::Linear { factor, offset },
                Self::Linear {
                    factor: f2,
                    offset: o2,
                },
            ) => Self::Linear {
                factor: f2 * factor,
                offset: f2 * offset + o2,
            },
            (Self::Integer(a), Self::Integer(b)) => Self::Integer(compose(a, b)),
            (Self::Boolean(a), Self::Boolean(b)) => Self::Boolean(compose(a, b)),
            _ => return None,
        })
    }
}

/// `a` then `b`, over every value either maps.
fn compose<T: Copy + PartialEq>(a: &[(T, T)], b: &[(T, T)]) -> Vec<(T, T)> {
    let look = |map: &[(T, T)], v: T| map.iter().find(|(s, _)| *s == v).map_or(v, |(_, t)| *t);
    let mut sources: Vec<T> = a.iter().map(|(s, _)| *s).collect();
    for (s, _) in b {
        if !sources.contains(s) {
            sources.push(*s);
        }
    }
    sources
        .into_iter()
        .map(|s| (s, look(b, look(a, s))))
        .collect()
}

/// A value a transformation can change.
pub trait Transformable: Sized {
    fn transform(&mut self, transform: &Transform);
}

impl Transformable for f64 {
    fn transform(&mut self, transform: &Transform) {
        if let Transform::Linear { factor, offset } = transform {
            *self = factor * *self + offset;
        }
    }
}

impl Transformable for i32 {
    fn transform(&mut self, transform: &Transform) {
        if let Transform::Integer(map) = transform
            && let Some((_, target)) = map.iter().find(|(source, _)| source == self)
        {
            *self = *target;
        }
    }
}

impl Transformable for bool {
    fn transform(&mut self, transform: &Transform) {
        if let Transform::Boolean(map) = transform
            && let Some((_, target)) = map.iter().find(|(source, _)| source == self)
        {
            *self = *target;
        }
    }
}

impl Transformable for String {
    fn transform(&mut self, _transform: &Transform) {}
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_maps_compose_as_functions() {
        // km/h -> m/s, then m/s -> mm/s with an offset.
        let a = Transform::Linear {
            factor: 1.0 / 3.6,
            offset: 0.0,
        };
        let b = Transform::Linear {
            factor: 1000.0,
            offset: 5.0,
        };
        let mut direct = 36.0;
        direct.transform(&a);
        direct.transform(&b);
        let mut composed = 36.0;
        composed.transform(&a.then(&b).unwrap());
        assert!((direct - 10_005.0).abs() < 1e-9);
        assert!((composed - direct).abs() < 1e-9);
    }

    #[test]
    fn mappings_pass_unmapped_values_and_compose() {
        let a = Transform::Integer(vec![(1, 2), (2, 3)]);
        let b = Transform::Integer(vec![(3, 7)]);
        let both = a.then(&b).unwrap();
        for (input, expected) in [(1, 2), (2, 7), (3, 7), (9, 9)] {
            let mut v = input;
            v.transform(&both);
            assert_eq!(v, expected, "{input}");
        }
        let mut flag = true;
        flag.transform(&Transform::Boolean(vec![(true, false)]));
        assert!(!flag);
        assert!(
            Transform::Linear {
                factor: 1.0,
                offset: 0.0
            }
            .is_identity()
        );
        assert_eq!(a.then(&Transform::Boolean(vec![])), None);
    }
}
