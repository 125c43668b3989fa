//! Sessions through the lossy proxy (`support/proxy.rs`) on 127.0.0.1: drops, duplicates,
//! reordering, delays and corruption at fixed seeds, in SRT and NRT. Every count of the master
//! and of the slave is compared with the proxy's own log of what it did and delivered, so the
//! expectations follow from the seeds and the protocol, not from timing:
//!
//! - every DAT delivered intact is received, and either applied or counted stale; every one
//!   delivered corrupted is counted dropped; gaps and skipped ids follow from the order of
//!   delivery (newest wins);
//! - SRT: a point whose output DAT the proxy began to send only after the point's deadline is
//!   counted missed, and so is every point whose output was dropped, corrupted, reordered or
//!   delayed by more than half a tick (the slave sends the next output one tick later);
//! - NRT: lost or duplicated requests and answers are resent and NACKed exactly as the log says,
//!   and the results equal those of a clean link bit for bit;
//! - a cut link: the slave's fail-safe reaches its safe value no earlier than 12 ms after the
//!   last input it got, and stops stepping no earlier than 100 ms after it;
//! - lost heartbeats: the master takes the sequence id the slave's NACK expects, and the
//!   session goes on.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod support;

use std::collections::BTreeSet;
use std::net::UdpSocket;
use std::sync::mpsc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use dcp::constants::pdu_type;
use dcp::dcpx::{SlaveDescription, Uuid};
use dcp::master::{INPUTS, MasterConfig, MasterError, MasterStats, OUTPUTS, Session};
use dcp::pdu::Pdu;
use dcp::slave::server::{Ended, Server};
use dcp::slave::{FailSafe, Model, Slave, SlaveStats};
use dcp::{DataType, ErrorCode, OpMode, State, Value};

use support::proxy::{Fate, Impairments, Log, Only, Proxy, TO_MASTER, TO_SLAVE};

/// y_{k+1} = y_k / 2 + u_k: the output depends on every input applied so far, and in which
/// step. In SRT only its output of the step is read; in NRT the whole history.
#[derive(Default)]
struct Filter {
    input: f64,
    state: f64,
}

impl Model for Filter {
    fn set_input(&mut self, _: u64, value: &Value) -> Result<(), String> {
        self.input = value.as_f64().ok_or("not a number")?;
        Ok(())
    }
    fn get_output(&mut self, _: u64) -> Result<Value, String> {
        Ok(Value::Real(self.state))
    }
    fn initialize(&mut self) -> Result<(), String> {
        Ok(())
    }
    fn step(&mut self, _: f64, _: f64) -> Result<(), String> {
        self.state = self.state / 2.0 + self.input;
        Ok(())
    }
    fn stop(&mut self) {}
}

const UUID: Uuid = Uuid([9; 16]);

fn description(port: u16) -> SlaveDescription {
    support::echo::description("filter", UUID, "y", port)
}

/// A slave serving one session on a free port; its end and counts come back on join.
struct SlaveThread {
    port: u16,
    handle: JoinHandle<()>,
    done: mpsc::Receiver<(Ended, SlaveStats)>,
}

impl SlaveThread {
    fn start(failsafe: FailSafe) -> Self {
        let control = UdpSocket::bind("127.0.0.1:0").unwrap();
        let port = control.local_addr().unwrap().port();
        let (tx, done) = mpsc::channel();
        let handle = std::thread::spawn(move || {
            let mut slave = Slave::new(
                description(port),
                failsafe,
                Box::new(|| Ok(Box::new(Filter::default()) as Box<dyn Model>)),
            );
            let mut server = Server::new(control).unwrap();
            server.error_grace = Duration::from_millis(200);
            let ended = server.serve(&mut slave, true, &mut |_| {});
            tx.send((ended, slave.stats().clone())).unwrap();
        });
        Self { port, handle, done }
    }

    fn join(self) -> (Ended, SlaveStats) {
        let got = self.done.recv_timeout(Duration::from_secs(10)).unwrap();
        self.handle.join().unwrap();
        got
    }
}

fn master(proxy: &Proxy, slave_port: u16, mode: OpMode, timeout: Duration) -> Session {
    let config = MasterConfig {
        slave: proxy.front(),
        uuid: UUID,
        op_mode: mode,
        dcp_id: 1,
        time_res: (1, 1000),
        inputs: vec![(1, DataType::Float64)],
        outputs: vec![(2, DataType::Float64)],
        source_port: slave_port,
        timeout,
        heartbeat: None,
    };
    Session::new(UdpSocket::bind("127.0.0.1:0").unwrap(), config)
}

/// The DAT counts a receiver keeps.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
struct DatCounts {
    received: u64,
    gaps: u64,
    lost: u64,
    stale: u64,
    dropped: u64,
}

fn of_master(s: &MasterStats) -> DatCounts {
    DatCounts {
        received: s.outputs_received,
        gaps: s.gaps,
        lost: s.lost,
        stale: s.stale,
        dropped: s.dropped,
    }
}

fn of_slave(s: &SlaveStats) -> DatCounts {
    DatCounts {
        received: s.dat_received,
        gaps: s.dat_gaps,
        lost: s.dat_lost,
        stale: s.dat_stale,
        dropped: s.dat_dropped,
    }
}

fn dat_seq(bytes: &[u8], data_id: u16) -> Option<u16> {
    match Pdu::decode(bytes) {
        Ok(Pdu::Data {
            seq, data_id: d, ..
        }) if d == data_id => Some(seq),
        _ => None,
    }
}

/// What a receiver that applies the newest DAT must count, from the order the proxy delivered
/// them in.
fn expected(log: &Log, data_id: u16) -> DatCounts {
    let mut c = DatCounts::default();
    let mut newest: Option<u16> = None;
    for d in &log.deliveries {
        if d.corrupted {
            // Corrupted DAT keep their type byte and data id, with a wrong length.
            if d.bytes.first() == Some(&pdu_type::DAT_INPUT_OUTPUT) {
                c.dropped += 1;
            }
            continue;
        }
        let Some(seq) = dat_seq(&d.bytes, data_id) else {
            continue;
        };
        c.received += 1;
        if let Some(last) = newest {
            let ahead = seq.wrapping_sub(last);
            if ahead != 1 {
                c.gaps += 1;
            }
            if ahead == 0 || ahead > u16::MAX / 2 {
                c.stale += 1;
                continue;
            }
            c.lost += u64::from(ahead - 1);
        }
        newest = Some(seq);
    }
    c
}

/// The points (1 to POINTS) whose output DAT met `fate`: the slave ticks on until STC_stop
/// arrives, and those last outputs belong to no point.
fn points_with(log: &Log, fate: Fate) -> BTreeSet<u16> {
    seqs_with(log, OUTPUTS, fate)
        .into_iter()
        .filter(|&q| (1..=POINTS).contains(&q))
        .collect()
}

/// How many DAT of `data_id` the proxy got.
fn dat_arrivals(log: &Log, data_id: u16) -> u64 {
    log.arrivals
        .iter()
        .filter(|a| dat_seq(&a.bytes, data_id).is_some())
        .count() as u64
}

/// The sequence ids of the DAT of `data_id` that met `fate`.
fn seqs_with(log: &Log, data_id: u16, fate: Fate) -> Vec<u16> {
    log.arrivals
        .iter()
        .filter(|a| a.fate == fate)
        .filter_map(|a| dat_seq(&a.bytes, data_id))
        .collect()
}

/// Deliveries sent after one of a later arrival: the reorderings that took effect.
fn overtaken(log: &Log) -> usize {
    let mut highest = None;
    let mut count = 0;
    for d in &log.deliveries {
        if highest.is_some_and(|h| d.index < h) {
            count += 1;
        }
        highest = highest.max(Some(d.index));
    }
    count
}

/// Maximal runs of consecutive ids in a sorted list.
fn runs(seqs: &[u16]) -> u64 {
    seqs.windows(2).filter(|w| w[1] != w[0] + 1).count() as u64 + u64::from(!seqs.is_empty())
}

/// What an SRT session through the proxy gave.
struct Srt {
    master: MasterStats,
    /// Points whose output had not come by the deadline.
    missed: BTreeSet<u16>,
    /// The deadline of each point (index = point).
    deadlines: Vec<Instant>,
    ended: Ended,
    slave: SlaveStats,
    logs: [Log; 2],
}

const POINTS: u16 = 400;
const TICK: Duration = Duration::from_millis(1);

/// 400 points at 1 kHz: at point n the master waits for the output DAT n until half a tick
/// past the point (counted from when it sent the STC_run that started the slave's clock),
/// then sends the input n.
fn srt(to_slave: Impairments, to_master: Impairments) -> Srt {
    // The fail-safe is not under test here: a machine that stalls the master for 100 ms
    // must not end the session.
    let slave = SlaveThread::start(FailSafe {
        safe_values: vec![(1, 0.0)],
        stop: Duration::from_secs(60),
        ..FailSafe::default()
    });
    let proxy = Proxy::start(
        format!("127.0.0.1:{}", slave.port).parse().unwrap(),
        to_slave,
        to_master,
    );
    let mut m = master(&proxy, slave.port, OpMode::Srt, Duration::from_secs(2));
    m.setup().unwrap();
    m.initialize(&[Value::Real(0.0)]).unwrap();
    m.start().unwrap();
    let origin = m.run_origin().unwrap();
    let mut missed = BTreeSet::new();
    let mut deadlines = vec![origin];
    for n in 1..=POINTS {
        let deadline = origin + TICK * u32::from(n) + TICK / 2;
        deadlines.push(deadline);
        if !m.await_point(n, deadline).unwrap() {
            missed.insert(n);
        }
        m.send_inputs(&[Value::Real(f64::from(n))]).unwrap();
    }
    m.finish().unwrap();
    let stats = m.stats();
    let (ended, slave_stats) = slave.join();
    Srt {
        master: stats,
        missed,
        deadlines,
        ended,
        slave: slave_stats,
        logs: proxy.finish(),
    }
}

impl Srt {
    /// Both receivers counted what the proxy delivered to them; the session ended cleanly.
    fn check_counts(&self) -> (DatCounts, DatCounts) {
        assert_eq!(self.ended, Ended::Deregistered);
        let outputs = expected(&self.logs[TO_MASTER], OUTPUTS);
        let inputs = expected(&self.logs[TO_SLAVE], INPUTS);
        assert_eq!(of_master(&self.master), outputs, "master's output DAT");
        assert_eq!(of_slave(&self.slave), inputs, "slave's input DAT");
        // The initial DAT and one per point each way, everything else came from the proxy.
        // The slave ticks until STC_stop arrives.
        assert!(dat_arrivals(&self.logs[TO_MASTER], OUTPUTS) > u64::from(POINTS));
        assert_eq!(
            dat_arrivals(&self.logs[TO_SLAVE], INPUTS),
            u64::from(POINTS) + 1
        );
        assert_eq!(self.master.points, u64::from(POINTS));
        assert_eq!(self.master.missed, self.missed.len() as u64);
        assert_eq!(self.master.resends, 0);
        (outputs, inputs)
    }

    /// Points that cannot have had their output by the deadline: no intact copy of it or of a
    /// newer one began to leave the proxy before it. All of them are counted missed.
    fn must_miss(&self) -> BTreeSet<u16> {
        let intact: Vec<(u16, Instant)> = self.logs[TO_MASTER]
            .deliveries
            .iter()
            .filter(|d| !d.corrupted)
            .filter_map(|d| Some((dat_seq(&d.bytes, OUTPUTS)?, d.before)))
            .collect();
        let set: BTreeSet<u16> = (1..=POINTS)
            .filter(|&n| {
                let deadline = self.deadlines[usize::from(n)];
                !intact.iter().any(|&(s, at)| s >= n && at <= deadline)
            })
            .collect();
        let extra: Vec<&u16> = self.missed.difference(&set).collect();
        assert!(
            set.is_subset(&self.missed),
            "counted as arrived though not sent in time: {:?}",
            set.difference(&self.missed).collect::<Vec<_>>()
        );
        if !extra.is_empty() {
            eprintln!(
                "{} points late on this machine beyond what the proxy did",
                extra.len()
            );
        }
        set
    }
}

fn impair(seed: u64, f: impl FnOnce(&mut Impairments)) -> Impairments {
    let mut i = Impairments::none(seed);
    f(&mut i);
    i
}

#[test]
fn srt_with_dropped_dat_counts_every_lost_id_and_misses_every_dropped_output() {
    let s = srt(impair(11, |i| i.drop = 0.08), impair(12, |i| i.drop = 0.08));
    let (outputs, inputs) = s.check_counts();
    for (log, id, counts) in [
        (&s.logs[TO_MASTER], OUTPUTS, outputs),
        (&s.logs[TO_SLAVE], INPUTS, inputs),
    ] {
        let dropped = seqs_with(log, id, Fate::Drop);
        // The last DAT of each direction is never dropped here (else it would not be counted).
        let last = seqs_with(log, id, Fate::Pass).into_iter().max().unwrap();
        let before_last: Vec<u16> = dropped.iter().copied().filter(|&q| q < last).collect();
        assert!(before_last.len() > 10, "{dropped:?}");
        assert_eq!(counts.lost, before_last.len() as u64);
        assert_eq!(counts.gaps, runs(&before_last));
        assert_eq!(counts.stale, 0);
        assert_eq!(counts.dropped, 0);
    }
    let must = s.must_miss();
    let dropped = points_with(&s.logs[TO_MASTER], Fate::Drop);
    assert!(dropped.is_subset(&must), "{dropped:?} {must:?}");
}

#[test]
fn srt_with_duplicated_dat_applies_each_once_and_counts_the_copies_stale() {
    let s = srt(
        impair(21, |i| i.duplicate = 0.1),
        impair(22, |i| i.duplicate = 0.1),
    );
    let (outputs, inputs) = s.check_counts();
    for (log, id, counts) in [
        (&s.logs[TO_MASTER], OUTPUTS, outputs),
        (&s.logs[TO_SLAVE], INPUTS, inputs),
    ] {
        let copies = seqs_with(log, id, Fate::Duplicate).len() as u64;
        assert!(copies > 10);
        assert_eq!(counts.stale, copies);
        assert_eq!(counts.gaps, copies);
        assert_eq!(counts.lost, 0);
        assert_eq!(counts.received, dat_arrivals(log, id) + copies);
    }
    s.must_miss();
}

#[test]
fn srt_with_reordered_dat_counts_one_skipped_and_one_stale_per_swap() {
    let s = srt(
        impair(31, |i| i.reorder = 0.1),
        impair(32, |i| i.reorder = 0.1),
    );
    let (outputs, inputs) = s.check_counts();
    for (log, counts) in [(&s.logs[TO_MASTER], outputs), (&s.logs[TO_SLAVE], inputs)] {
        let swaps = overtaken(log) as u64;
        assert!(swaps > 10, "{swaps}");
        assert_eq!(counts.stale, swaps);
        assert_eq!(counts.lost, swaps);
        assert_eq!(counts.gaps, 2 * swaps);
    }
    // An output held back waits for the next one, which the slave sends a tick later: the
    // point is missed.
    let must = s.must_miss();
    let held = points_with(&s.logs[TO_MASTER], Fate::Reorder);
    assert!(held.is_subset(&must), "{held:?} {must:?}");
}

#[test]
fn srt_with_delayed_dat_keeps_the_order_and_misses_the_delayed_points() {
    let s = srt(
        impair(41, |i| {
            i.delay = 0.05;
            i.delay_by = Duration::from_millis(2);
        }),
        impair(42, |i| {
            i.delay = 0.05;
            i.delay_by = Duration::from_millis(2);
        }),
    );
    let (outputs, inputs) = s.check_counts();
    for counts in [outputs, inputs] {
        assert_eq!((counts.gaps, counts.lost, counts.stale), (0, 0, 0));
    }
    let must = s.must_miss();
    let delayed = points_with(&s.logs[TO_MASTER], Fate::Delay);
    assert!(delayed.len() > 5);
    assert!(delayed.is_subset(&must), "{delayed:?} {must:?}");
}

#[test]
fn srt_with_corrupted_dat_drops_them_as_wrong_lengths() {
    let s = srt(
        impair(51, |i| i.corrupt = 0.08),
        impair(52, |i| i.corrupt = 0.08),
    );
    let (outputs, inputs) = s.check_counts();
    for (log, id, counts) in [
        (&s.logs[TO_MASTER], OUTPUTS, outputs),
        (&s.logs[TO_SLAVE], INPUTS, inputs),
    ] {
        let bad = seqs_with(log, id, Fate::Corrupt);
        assert!(bad.len() > 10);
        assert_eq!(counts.dropped, bad.len() as u64);
        assert_eq!(counts.received, dat_arrivals(log, id) - bad.len() as u64);
        let last = seqs_with(log, id, Fate::Pass).into_iter().max().unwrap();
        let before_last: Vec<u16> = bad.iter().copied().filter(|&q| q < last).collect();
        assert_eq!(counts.lost, before_last.len() as u64);
        assert_eq!(counts.stale, 0);
    }
    let must = s.must_miss();
    let bad = points_with(&s.logs[TO_MASTER], Fate::Corrupt);
    assert!(bad.is_subset(&must));
}

#[test]
fn srt_with_everything_at_once_loses_nothing_that_arrived() {
    let all = |seed| {
        impair(seed, |i| {
            i.drop = 0.04;
            i.duplicate = 0.04;
            i.reorder = 0.04;
            i.delay = 0.04;
            i.delay_by = Duration::from_millis(3);
            i.corrupt = 0.04;
        })
    };
    let s = srt(all(61), all(62));
    let (outputs, inputs) = s.check_counts();
    for c in [outputs, inputs] {
        // Every DAT that arrived intact was applied or counted stale, nothing else.
        assert!(c.received >= c.stale);
        assert!(
            c.gaps > 0 && c.lost > 0 && c.stale > 0 && c.dropped > 0,
            "{c:?}"
        );
    }
    s.must_miss();
}

#[test]
fn a_cut_link_brings_the_safe_value_within_13_ms_and_stops_the_slave_after_100_ms() {
    // The inputs stop after 150 DAT (the initial one and 149 points); the outputs still flow.
    let slave = SlaveThread::start(FailSafe {
        safe_values: vec![(1, 0.0)],
        ..FailSafe::default()
    });
    let proxy = Proxy::start(
        format!("127.0.0.1:{}", slave.port).parse().unwrap(),
        impair(71, |i| i.cut_after = Some(150)),
        Impairments::none(72),
    );
    let mut m = master(&proxy, slave.port, OpMode::Srt, Duration::from_secs(2));
    m.setup().unwrap();
    m.initialize(&[Value::Real(0.0)]).unwrap();
    m.start().unwrap();
    let origin = m.run_origin().unwrap();
    let mut error = None;
    let mut errored_at = None;
    for n in 1..=1000u16 {
        let deadline = origin + TICK * u32::from(n) + TICK / 2;
        match m.await_point(n, deadline) {
            Ok(_) => {}
            Err(e) => {
                errored_at = Some(Instant::now());
                error = Some(e);
                break;
            }
        }
        m.send_inputs(&[Value::Real(1000.0)]).unwrap();
    }
    let (ended, stats) = slave.join();
    let logs = proxy.finish();
    let error = error.expect("the master saw the slave stop");
    assert!(
        matches!(
            error,
            MasterError::SlaveError {
                state: State::ErrorHandling | State::ErrorResolved,
                ..
            }
        ),
        "{error}"
    );
    assert!(
        matches!(ended, Ended::Error(ref msg) if msg.contains("no input for")),
        "{ended:?}"
    );
    let inputs = &logs[TO_SLAVE];
    let dat = inputs
        .arrivals
        .iter()
        .filter(|a| dat_seq(&a.bytes, INPUTS).is_some())
        .count();
    assert_eq!(inputs.count(Fate::Cut), dat - 150);
    let last_delivered = inputs
        .deliveries
        .iter()
        .rev()
        .find(|d| dat_seq(&d.bytes, INPUTS).is_some())
        .unwrap();
    assert_eq!(dat_seq(&last_delivered.bytes, INPUTS), Some(149));
    // The slave measured the silence from the arrival of the last input: the safe value is
    // in force for the ticks computed once hold + ramp - one tick (12 ms) have passed, and not
    // before. (That the tick comes by 13 ms is the real-time part: dcp/tests/failsafe_udp.rs,
    // on a quiet machine.)
    let safe_after = stats.safe_after.unwrap();
    assert!(safe_after >= Duration::from_millis(12), "{safe_after:?}");
    // It stopped no earlier than 100 ms after the proxy sent the last input on.
    let stopped = errored_at.unwrap() - last_delivered.before;
    assert!(stopped >= Duration::from_millis(100), "{stopped:?}");
    // Every input that arrived before the cut was taken, in order.
    assert_eq!(
        (stats.dat_received, stats.dat_gaps, stats.dat_stale),
        (150, 0, 0)
    );
    // The outputs were left alone and kept coming until the slave stopped.
    assert_eq!(logs[TO_MASTER].count(Fate::Drop), 0);
    assert!(stats.ticks > 150 + 90, "{stats:?}");
}

/// The requests the slave takes, in the order the proxy delivered them: the NACKs it must
/// send (a repeated id, a register after the first) and the requests it accepted.
fn slave_answers(log: &Log) -> (u64, u64) {
    let mut last: Option<u16> = None;
    let (mut nacks, mut accepted) = (0, 0);
    for d in &log.deliveries {
        let Ok(pdu) = Pdu::decode(&d.bytes) else {
            continue;
        };
        let Some((seq, _)) = pdu.request_header() else {
            continue;
        };
        let register = pdu.type_id() == pdu_type::STC_REGISTER;
        match last {
            None if register => {
                last = Some(seq);
                accepted += 1;
            }
            Some(_) if register => nacks += 1,
            Some(l) if seq == l.wrapping_add(1) => {
                last = Some(seq);
                accepted += 1;
                if pdu.type_id() == pdu_type::STC_DEREGISTER {
                    break;
                }
            }
            _ => nacks += 1,
        }
    }
    (nacks, accepted)
}

/// An NRT session of `steps` steps through the proxy: the outputs after each step, the
/// master's counts, the slave's, and the logs.
fn nrt(
    steps: u16,
    to_slave: Impairments,
    to_master: Impairments,
) -> (Vec<f64>, MasterStats, SlaveStats, [Log; 2]) {
    let slave = SlaveThread::start(FailSafe::default());
    let proxy = Proxy::start(
        format!("127.0.0.1:{}", slave.port).parse().unwrap(),
        to_slave,
        to_master,
    );
    let mut m = master(&proxy, slave.port, OpMode::Nrt, Duration::from_millis(40));
    m.setup().unwrap();
    m.initialize(&[Value::Real(0.0)]).unwrap();
    m.start().unwrap();
    let mut ys = Vec::new();
    for n in 1..=steps {
        // An input that changes every step: the result depends on each one, in its step.
        let u = f64::from(n % 7) - 3.0;
        if let Err(e) = m.step(&[Value::Real(u)], 1) {
            let logs = proxy.finish();
            for (dir, log) in logs.iter().enumerate() {
                let t0 = log.deliveries.last().unwrap().before;
                for a in log.arrivals.iter().rev().take(25).rev() {
                    eprintln!("{dir} {:?} {:?}", a.fate, Pdu::decode(&a.bytes));
                }
                for d in log.deliveries.iter().rev().take(25).rev() {
                    eprintln!(
                        "{dir} deliv {} {:?} {:?}",
                        d.index,
                        t0.duration_since(d.before),
                        Pdu::decode(&d.bytes)
                    );
                }
            }
            panic!("step {n}: {e}");
        }
        ys.push(m.outputs()[0].as_f64().unwrap());
    }
    m.finish().unwrap();
    let stats = m.stats();
    let (ended, slave_stats) = slave.join();
    assert_eq!(ended, Ended::Deregistered);
    (ys, stats, slave_stats, proxy.finish())
}

#[test]
fn nrt_over_lost_duplicated_and_delayed_requests_and_answers_equals_a_clean_link() {
    // Control PDUs only: a lost DAT has no remedy in DCP (no retransmission of data).
    let control = |seed| {
        impair(seed, |i| {
            i.only = Only::Control;
            i.spare = 0;
            i.drop = 0.03;
            i.duplicate = 0.05;
            i.delay = 0.02;
            // Longer than the master's 40 ms timeout: the request goes again behind it.
            i.delay_by = Duration::from_millis(60);
        })
    };
    let (clean, clean_stats, clean_slave, _) = nrt(300, Impairments::none(0), Impairments::none(0));
    assert_eq!(clean_stats.resends, 0);
    assert_eq!(clean_slave.nacks, 0);
    let (lossy, stats, slave, logs) = nrt(300, control(83), control(84));
    assert_eq!(
        clean.iter().map(|y| y.to_bits()).collect::<Vec<_>>(),
        lossy.iter().map(|y| y.to_bits()).collect::<Vec<_>>()
    );
    let (nacks, accepted) = slave_answers(&logs[TO_SLAVE]);
    assert!(nacks > 10, "{nacks}");
    assert_eq!(slave.nacks, nacks);
    // Every request the master sent beyond the one the slave took was a resend.
    let sent = logs[TO_SLAVE]
        .arrivals
        .iter()
        .filter(|a| {
            Pdu::decode(&a.bytes)
                .ok()
                .and_then(|p| p.request_header())
                .is_some()
        })
        .count() as u64;
    assert!(stats.resends > 5, "{stats:?}");
    assert_eq!(stats.resends, sent - accepted);
    assert_eq!(stats.resyncs, 0);
    // No DAT was touched: every one came once, in order.
    assert_eq!(
        (slave.dat_received, slave.dat_gaps, slave.dat_stale),
        (301, 0, 0)
    );
    assert_eq!((stats.outputs_received, stats.gaps), (301, 0));
    let dup_nacks = logs[TO_MASTER]
        .deliveries
        .iter()
        .filter(|d| {
            matches!(Pdu::decode(&d.bytes), Ok(Pdu::Nack { error_code, .. })
                if ErrorCode(error_code) == ErrorCode::INVALID_SEQUENCE_ID)
        })
        .count();
    assert!(dup_nacks > 0);
}

#[test]
fn a_request_lost_three_times_ends_the_session_with_a_timeout_naming_it() {
    let slave = SlaveThread::start(FailSafe::default());
    let proxy = Proxy::start(
        format!("127.0.0.1:{}", slave.port).parse().unwrap(),
        impair(91, |i| {
            i.only = Only::Control;
            i.spare = 0;
            i.cut_after = Some(0);
        }),
        Impairments::none(92),
    );
    let mut m = master(&proxy, slave.port, OpMode::Nrt, Duration::from_millis(30));
    let error = m.setup().unwrap_err();
    assert!(
        matches!(error, MasterError::Timeout { ref request, attempts: 3, .. } if request == "STC_register"),
        "{error}"
    );
    assert_eq!(m.stats().resends, 2);
    let logs = proxy.finish();
    assert_eq!(logs[TO_SLAVE].count(Fate::Cut), 3);
    assert!(logs[TO_MASTER].arrivals.is_empty());
    drop(slave);
}

#[test]
fn lost_heartbeats_are_resynchronised_and_the_session_goes_on() {
    // The 15 requests of the set-up pass; then 30 % of the control PDUs to the slave are lost:
    // the heartbeats (INF_state every 20 ms, sent once each), STC_stop and STC_deregister.
    let slave = SlaveThread::start(FailSafe {
        stop: Duration::from_secs(60),
        ..FailSafe::default()
    });
    let proxy = Proxy::start(
        format!("127.0.0.1:{}", slave.port).parse().unwrap(),
        impair(101, |i| {
            i.only = Only::Control;
            i.spare = 15;
            i.drop = 0.3;
        }),
        Impairments::none(102),
    );
    let config = MasterConfig {
        slave: proxy.front(),
        uuid: UUID,
        op_mode: OpMode::Srt,
        dcp_id: 1,
        time_res: (1, 1000),
        inputs: vec![(1, DataType::Float64)],
        outputs: vec![(2, DataType::Float64)],
        source_port: slave.port,
        timeout: Duration::from_millis(100),
        heartbeat: Some(Duration::from_millis(20)),
    };
    let mut m = Session::new(UdpSocket::bind("127.0.0.1:0").unwrap(), config);
    m.setup().unwrap();
    m.initialize(&[Value::Real(0.0)]).unwrap();
    m.start().unwrap();
    let origin = m.run_origin().unwrap();
    for n in 1..=POINTS {
        let deadline = origin + TICK * u32::from(n) + TICK / 2;
        m.await_point(n, deadline).unwrap();
        m.send_inputs(&[Value::Real(1.0)]).unwrap();
    }
    m.finish().unwrap();
    let stats = m.stats();
    let (ended, slave_stats) = slave.join();
    let logs = proxy.finish();
    assert_eq!(ended, Ended::Deregistered);
    let heartbeats = |fate| {
        logs[TO_SLAVE]
            .arrivals
            .iter()
            .filter(|a| a.fate == fate)
            .filter(|a| matches!(Pdu::decode(&a.bytes), Ok(Pdu::InfState { .. })))
            .count()
    };
    assert!(heartbeats(Fate::Drop) > 0 && heartbeats(Fate::Pass) > 0);
    let (nacks, _) = slave_answers(&logs[TO_SLAVE]);
    assert_eq!(slave_stats.nacks, nacks);
    // The slave refused ids ahead of the one it expected, and the master took the id it asked
    // for (once per NACK, unless a stalled master sent the next heartbeat before reading it).
    let ahead = logs[TO_MASTER]
        .deliveries
        .iter()
        .filter(|d| {
            matches!(Pdu::decode(&d.bytes), Ok(Pdu::Nack { resp_seq, exp_seq, error_code, .. })
                if ErrorCode(error_code) == ErrorCode::INVALID_SEQUENCE_ID
                    && exp_seq != resp_seq.wrapping_add(1))
        })
        .count() as u64;
    assert!(ahead > 0);
    assert!(
        stats.resyncs >= 1 && stats.resyncs <= ahead,
        "{stats:?}, {ahead}"
    );
}
