//! Unit conversion on a connection whose two ends are in different units of the same
//! dimension (km/h to m/s, degC to K): both units are defined in SI base units (the SSD's
//! `ssd:Units`, else the FMUs' `UnitDefinitions`), `si = factor * value + offset`, and the
//! connection becomes the linear map from one to the other.

use modeldesc::BaseUnit;

use crate::transform::Transform;

/// The linear map from a value in `from` to the same quantity in `to`; an error if the two
/// are of different dimensions.
pub(super) fn conversion(from: &BaseUnit, to: &BaseUnit) -> Result<Transform, String> {
    let exponents = |u: &BaseUnit| [u.kg, u.m, u.s, u.a, u.k, u.mol, u.cd, u.rad];
    if exponents(from) != exponents(to) {
        return Err("of different dimensions".to_owned());
    }
    // y = (factor_from * x + offset_from - offset_to) / factor_to
    Ok(Transform::Linear {
        factor: from.factor / to.factor,
        offset: (from.offset - to.offset) / to.factor,
    })
}

/// `<ssc:BaseUnit>` or `<BaseUnit>`: the exponents and the affine map to SI.
pub(super) fn base_unit(node: roxmltree::Node) -> Result<BaseUnit, String> {
    let int = |name: &str| -> Result<i32, String> {
        node.attribute(name).map_or(Ok(0), |t| {
            t.trim()
                .parse()
                .map_err(|_| format!("BaseUnit {name} = {t:?} is not an integer"))
        })
    };
    let real = |name: &str, default: f64| -> Result<f64, String> {
        node.attribute(name).map_or(Ok(default), |t| {
            t.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("BaseUnit {name} = {t:?} is not a finite number"))
        })
    };
    let factor = real("factor", 1.0)?;
    if factor == 0.0 {
        return Err("BaseUnit factor must not be 0".to_owned());
    }
    Ok(BaseUnit {
        kg: int("kg")?,
        m: int("m")?,
        s: int("s")?,
        a: int("A")?,
        k: int("K")?,
        mol: int("mol")?,
        cd: int("cd")?,
        rad: int("rad")?,
        factor,
        offset: real("offset", 0.0)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::transform::Transformable;

    fn unit(m: i32, s: i32, k: i32, factor: f64, offset: f64) -> BaseUnit {
        BaseUnit {
            m,
            s,
            k,
            factor,
            offset,
            ..BaseUnit::default()
        }
    }

    #[test]
    fn km_per_h_to_m_per_s_and_celsius_to_kelvin() {
        let kmh = unit(1, -1, 0, 1.0 / 3.6, 0.0);
        let ms = unit(1, -1, 0, 1.0, 0.0);
        let mut v = 72.0;
        v.transform(&conversion(&kmh, &ms).unwrap());
        assert!((v - 20.0).abs() < 1e-12);
        let celsius = unit(0, 0, 1, 1.0, 273.15);
        let fahrenheit = unit(0, 0, 1, 5.0 / 9.0, 273.15 - 32.0 * 5.0 / 9.0);
        let mut t = 100.0;
        t.transform(&conversion(&celsius, &fahrenheit).unwrap());
        assert!((t - 212.0).abs() < 1e-9, "{t}");
        assert!(conversion(&kmh, &celsius).is_err());
    }
}
