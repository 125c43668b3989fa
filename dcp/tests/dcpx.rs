//! The slave description DCPLib wrote (`shared/dcp/slave-description.dcpx`) read, and ours
//! written and read back.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod support;

use dcp::DataType;
use dcp::dcpx::{Causality, SlaveDescription};

fn reference() -> SlaveDescription {
    let text =
        std::fs::read_to_string(support::trace::folder().join("slave-description.dcpx")).unwrap();
    SlaveDescription::read(&text).unwrap()
}

#[test]
fn the_dcplib_description_reads_with_every_field() {
    let d = reference();
    assert_eq!(d.name, "qcar_dcp_slave");
    assert_eq!(d.uuid.to_string(), "7c1b6a52-3f0e-4d8a-9b21-5e4c8f0a1d36");
    assert_eq!(d.uuid.0[..4], [0x7c, 0x1b, 0x6a, 0x52]);
    assert!(d.soft_real_time && d.non_real_time && !d.hard_real_time);
    // `<Resolution denominator="100" fixed="false"/>` and `<Resolution fixed="false"/>`: the
    // numerator defaults to 1, the denominator to 1000.
    let ticks: Vec<(u32, u32, bool)> = d
        .resolutions
        .iter()
        .map(|r| (r.numerator, r.denominator, r.fixed))
        .collect();
    assert_eq!(ticks, [(1, 100, false), (1, 1000, false)]);
    assert_eq!(d.resolution_for(0.01).map(|r| r.denominator), Some(100));
    assert_eq!(d.resolution_for(0.002), None);
    assert_eq!(d.heartbeat, Some((2000, 1000)));
    assert_eq!(d.control, Some(("127.0.0.1".to_owned(), 8080)));
    assert_eq!(d.data_ports, (2048, 65535));
    assert_eq!(d.max_pdu_size, 65507);
    assert!(
        d.can_accept_config_pdus
            && d.can_handle_reset
            && d.can_handle_variable_steps
            && d.can_monitor_heartbeat
    );
    let vars: Vec<(&str, u64, Causality)> = d
        .variables
        .iter()
        .map(|v| (v.name.as_str(), v.value_reference, v.causality))
        .collect();
    assert_eq!(
        vars,
        [
            ("zs", 9, Causality::Output),
            ("zu", 10, Causality::Output),
            ("zs_dot", 11, Causality::Output),
            ("zu_dot", 12, Causality::Output),
            ("zs_ddot", 13, Causality::Output),
            ("F", 8, Causality::Input),
            ("zr", 7, Causality::Input),
        ]
    );
    assert!(
        d.variables
            .iter()
            .all(|v| v.data_type == DataType::Float64 && v.start.as_deref() == Some("0"))
    );
    assert_eq!(
        d.variable(8).unwrap().description.as_deref(),
        Some("Actuator force: +F on the body, -F on the wheel [N]")
    );
}

#[test]
fn a_written_description_reads_back_equal() {
    let mut d = reference();
    d.variables[0].unit = Some("m".into());
    d.variables[1].data_type = DataType::Int32;
    d.variables[1].start = Some("-3".into());
    d.description = Some("quotes \" and <tags> & ampersands".into());
    let text = d.write();
    assert_eq!(SlaveDescription::read(&text).unwrap(), d);
}

#[test]
fn broken_descriptions_are_errors_with_a_line() {
    let e = SlaveDescription::read(
        "<dcpSlaveDescription dcpMajorVersion=\"1\">\n</dcpSlaveDescription>",
    )
    .unwrap_err();
    assert!(e.message.contains("uuid"), "{e}");
    let e = SlaveDescription::read("<?xml version=\"1.0\"?>\n<foo/>").unwrap_err();
    assert!(e.message.contains("not a DCP slave description"), "{e}");
    let text = "<dcpSlaveDescription uuid=\"7c1b6a52-3f0e-4d8a-9b21-5e4c8f0a1d36\">\n<Variables>\n<Variable name=\"x\">\n</Variable></Variables></dcpSlaveDescription>";
    let e = SlaveDescription::read(text).unwrap_err();
    assert_eq!(e.line, 3, "{e}");
    assert!(e.message.contains("valueReference"), "{e}");
    let e = SlaveDescription::read(
        "<dcpSlaveDescription uuid=\"x\"><TimeRes><Resolution denominator=\"ten\"/>",
    )
    .unwrap_err();
    assert!(e.message.contains("uuid"), "{e}");
}
