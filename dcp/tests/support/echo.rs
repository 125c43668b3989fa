//! The slave description both UDP session tests serve: the Float64 input `F` (value
//! reference 1) and one Float64 output (value reference 2), in newtons, NRT and SRT at a 1 ms
//! resolution, its control endpoint on 127.0.0.1.

use dcp::DataType;
use dcp::dcpx::{Causality, Resolution, SlaveDescription, Uuid, Variable};

/// The description of slave `name` with output `output`, listening on 127.0.0.1:`port`.
pub fn description(name: &str, uuid: Uuid, output: &str, port: u16) -> SlaveDescription {
    let var = |name: &str, vr, causality| Variable {
        name: name.into(),
        value_reference: vr,
        description: None,
        causality,
        data_type: DataType::Float64,
        start: Some("0".into()),
        unit: Some("N".into()),
    };
    SlaveDescription {
        name: name.into(),
        uuid,
        soft_real_time: true,
        non_real_time: true,
        resolutions: vec![Resolution {
            numerator: 1,
            denominator: 1000,
            fixed: false,
            recommended: true,
        }],
        control: Some(("127.0.0.1".into(), port)),
        variables: vec![
            var("F", 1, Causality::Input),
            var(output, 2, Causality::Output),
        ],
        ..SlaveDescription::default()
    }
}
