//! A model's variable table, assembled at compile time from the parts it is declared in.

use super::access::Access;
use super::attributes::Boolean;
use super::kind::{BaseType, Kind};
use super::variable::Variable;
use crate::error::{ModelError, ModelResult};
use modeldesc::Causality;

/// The number of variables in `parts`: the length to give [`table`].
pub const fn count<M>(parts: &[&[Variable<M>]]) -> usize {
    let mut n = 0;
    let mut i = 0;
    while i < parts.len() {
        n += parts[i].len();
        i += 1;
    }
    n
}

/// The variable table of a model, from the parts it is declared in (each module may declare
/// its own): ordered by base type (Real, Integer, Boolean, String) and within it by causality
/// (parameters, calculated parameters, inputs, outputs, locals), otherwise as declared; value
/// references are then numbered 0, 1, 2, ... per base type in that order.
///
/// The canonical order is the one tools show, and it lets a part (the parameters of a control
/// law, say) be declared in one piece where it belongs, whatever types and causalities it
/// mixes. `N` must be [`count`]`(parts)`; evaluated in a `const`, so a wrong `N` does not
/// compile.
pub const fn table<M, const N: usize>(parts: &[&[Variable<M>]]) -> [Variable<M>; N] {
    let mut variables = concat(parts);
    sort(&mut variables);
    number(&mut variables);
    variables
}

/// The variables of `parts` one after the other, as declared: a part made of parts, to hand
/// to [`table`]. `N` must be [`count`]`(parts)`.
pub const fn concat<M, const N: usize>(parts: &[&[Variable<M>]]) -> [Variable<M>; N] {
    assert!(
        N == count(parts),
        "N must be the number of variables in the parts"
    );
    let mut variables = [placeholder(); N];
    let mut k = 0;
    let mut i = 0;
    while i < parts.len() {
        let mut j = 0;
        while j < parts[i].len() {
            variables[k] = parts[i][j];
            k += 1;
            j += 1;
        }
        i += 1;
    }
    variables
}

/// Stable insertion sort by [`rank`]: tables are a few dozen entries, sorted once, at compile
/// time.
const fn sort<M>(variables: &mut [Variable<M>]) {
    let mut i = 1;
    while i < variables.len() {
        let mut j = i;
        while j > 0 && rank(&variables[j - 1]) > rank(&variables[j]) {
            variables.swap(j - 1, j);
            j -= 1;
        }
        i += 1;
    }
}

/// Value references 0, 1, 2, ... per base type, in table order.
const fn number<M>(variables: &mut [Variable<M>]) {
    let mut next = [0u32; 4];
    let mut i = 0;
    while i < variables.len() {
        let base = base_index(variables[i].kind.base_type());
        variables[i].vr = next[base];
        next[base] += 1;
        i += 1;
    }
}

const fn rank<M>(v: &Variable<M>) -> usize {
    let causality = match v.causality {
        Causality::Parameter => 0,
        Causality::CalculatedParameter => 1,
        Causality::Input => 2,
        Causality::Output => 3,
        Causality::Local => 4,
        Causality::Independent => 5,
    };
    base_index(v.kind.base_type()) * 8 + causality
}

const fn base_index(base: BaseType) -> usize {
    match base {
        BaseType::Real => 0,
        BaseType::Integer => 1,
        BaseType::Boolean => 2,
        BaseType::String => 3,
    }
}

/// What fills the table before the parts are copied in; every slot is overwritten.
const fn placeholder<M>() -> Variable<M> {
    let kind = Kind::Boolean(Boolean { start: None }, Access::read(no_value::<M>));
    Variable::parameter("", "", kind)
}

fn no_value<M>(_: &M) -> ModelResult<bool> {
    Err(ModelError::Invalid(String::new()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{Integer, Real};

    struct Model {
        x: f64,
        on: bool,
        n: i32,
    }

    type V = Variable<Model>;
    const fn real() -> Kind<Model> {
        Kind::Real(Real::unit(""), Access::read(|m: &Model| Ok(m.x)))
    }
    const FLAG: Kind<Model> = Kind::Boolean(Boolean { start: None }, Access::read(|m| Ok(m.on)));
    const COUNT: Kind<Model> = Kind::Integer(
        Integer {
            min: None,
            max: None,
            start: Some(1),
        },
        Access::read(|m| Ok(m.n)),
    );

    /// Two parts, each in its own order: the table groups by base type, then by causality,
    /// and numbers each base type from 0.
    const TABLE: [V; 8] = table(&[
        &[
            V::output("y", "", &["u"], real()),
            V::parameter("flag", "", FLAG),
            V::input("u", "", real()),
            V::parameter("a", "", real()),
        ],
        &[
            V::output("done", "", &[], FLAG),
            V::parameter("count", "", COUNT),
            V::calculated_parameter("c", "", real()),
            V::tunable("b", "", real()),
        ],
    ]);

    #[test]
    fn variables_are_grouped_by_type_and_causality_and_numbered_per_type() {
        let order: Vec<(&str, u32)> = TABLE.iter().map(|v| (v.name, v.vr)).collect();
        assert_eq!(
            order,
            [
                ("a", 0),
                ("b", 1),
                ("c", 2),
                ("u", 3),
                ("y", 4),
                ("count", 0),
                ("flag", 0),
                ("done", 1),
            ]
        );
        assert_eq!(count::<Model>(&[&TABLE, &TABLE[..3]]), 11);
    }

    #[test]
    fn the_bindings_travel_with_their_variables() {
        let model = Model {
            x: 2.5,
            on: true,
            n: 7,
        };
        for v in &TABLE {
            match v.kind {
                Kind::Real(_, access) => assert_eq!((access.get)(&model), Ok(2.5)),
                Kind::Boolean(_, access) => assert_eq!((access.get)(&model), Ok(true)),
                Kind::Integer(_, access) => assert_eq!((access.get)(&model), Ok(7)),
                _ => unreachable!("{}", v.name),
            }
        }
    }
}
