//! A test-only UDP proxy between a DCP master and a slave on 127.0.0.1 that drops, duplicates,
//! reorders, delays and corrupts datagrams, each direction with its own rates and fixed seed,
//! and logs what it did to every datagram and when it delivered what. Tests compare the
//! master's and the slave's counts with this log, so every expectation follows from the seed
//! and the protocol, not from timing.
//!
//! The master talks to `front` as if it were the slave's control endpoint; the proxy sends to
//! the slave from `back`, so the slave answers (and sends its NTFs) to `back`. The output DAT
//! would go straight to the master's socket (CFG_target_network_information names it), so the
//! proxy rewrites that one PDU to name `back`, as a DCP-aware NAT would.
//!
//! Impairments apply to the DAT only, to the control PDUs only, or to every datagram ([`Only`]).
//! A datagram left alone is never overtaken: one held for reordering goes out before it, and
//! delays are first in, first out, so the stream that is left alone keeps its order.

use std::collections::VecDeque;
use std::net::{SocketAddr, SocketAddrV4, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use dcp::constants::pdu_type;
use dcp::pdu::Pdu;

/// What the proxy does to one direction, as probabilities per impaired datagram (tried in
/// this order, from one draw).
#[derive(Debug, Clone)]
pub struct Impairments {
    pub seed: u64,
    pub drop: f64,
    pub duplicate: f64,
    /// Held back and sent after the next datagram of the direction (or after `hold_limit`).
    pub reorder: f64,
    /// Held for `delay_by`; the datagrams behind it wait too (the order is kept).
    pub delay: f64,
    pub delay_by: Duration,
    /// Truncated or extended by 1 to 7 bytes: a length no layout of 8-byte values has.
    pub corrupt: f64,
    /// Which datagrams are impaired.
    pub only: Only,
    /// Leave the first this many impairable datagrams alone (the initialisation's DAT).
    pub spare: u64,
    /// The link is cut after this many impairable datagrams: every later one is dropped.
    pub cut_after: Option<u64>,
    /// How long a datagram held for reordering waits for a next one.
    pub hold_limit: Duration,
}

impl Impairments {
    /// Everything passes.
    pub fn none(seed: u64) -> Self {
        Self {
            seed,
            drop: 0.0,
            duplicate: 0.0,
            reorder: 0.0,
            delay: 0.0,
            delay_by: Duration::ZERO,
            corrupt: 0.0,
            only: Only::Data,
            spare: 1,
            cut_after: None,
            hold_limit: Duration::from_millis(5),
        }
    }
}

/// Which datagrams the impairments apply to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Only {
    /// DAT_input_output.
    Data,
    /// Requests, answers and notifications: everything but the DAT.
    Control,
    All,
}

/// What happened to one datagram.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fate {
    /// Not subject to impairment (not of the kind impaired, or spared).
    Exempt,
    Pass,
    Drop,
    Duplicate,
    Reorder,
    Delay,
    Corrupt,
    /// Dropped because the link was cut.
    Cut,
}

/// One datagram as it arrived at the proxy.
#[derive(Debug, Clone)]
pub struct Arrival {
    pub bytes: Vec<u8>,
    pub fate: Fate,
}

/// One datagram as the proxy sent it on.
#[derive(Debug, Clone)]
pub struct Delivery {
    /// Index into the direction's arrivals.
    pub index: usize,
    pub bytes: Vec<u8>,
    pub corrupted: bool,
    /// Just before the send and just after it (the datagram is queued at the receiver between
    /// the two on loopback).
    pub before: Instant,
    pub after: Instant,
}

/// The log of one direction.
#[derive(Debug, Clone, Default)]
pub struct Log {
    pub arrivals: Vec<Arrival>,
    pub deliveries: Vec<Delivery>,
}

impl Log {
    /// How many impairable datagrams met `fate`.
    pub fn count(&self, fate: Fate) -> usize {
        self.arrivals.iter().filter(|a| a.fate == fate).count()
    }
}

/// A running proxy.
pub struct Proxy {
    front: SocketAddr,
    stop: Arc<AtomicBool>,
    threads: Vec<JoinHandle<()>>,
    logs: [Arc<Mutex<Log>>; 2],
}

/// Master to slave, and slave to master.
pub const TO_SLAVE: usize = 0;
pub const TO_MASTER: usize = 1;

impl Proxy {
    /// A proxy in front of the slave at `slave`, with the impairments of each direction.
    pub fn start(slave: SocketAddr, to_slave: Impairments, to_master: Impairments) -> Self {
        let front = UdpSocket::bind("127.0.0.1:0").unwrap();
        let back = UdpSocket::bind("127.0.0.1:0").unwrap();
        let front_addr = front.local_addr().unwrap();
        let back_addr = match back.local_addr().unwrap() {
            SocketAddr::V4(a) => a,
            SocketAddr::V6(_) => unreachable!("bound to 127.0.0.1"),
        };
        let master: Arc<Mutex<Option<SocketAddr>>> = Arc::default();
        let stop = Arc::new(AtomicBool::new(false));
        let logs = [Arc::default(), Arc::default()];
        let downstream = Direction {
            input: front.try_clone().unwrap(),
            output: back.try_clone().unwrap(),
            target: Target::Fixed(slave),
            master: master.clone(),
            learn_master: true,
            rewrite_target: Some(back_addr),
            impairments: to_slave,
            log: Arc::clone(&logs[TO_SLAVE]),
            stop: stop.clone(),
        };
        let upstream = Direction {
            input: back,
            output: front,
            target: Target::Master,
            master,
            learn_master: false,
            rewrite_target: None,
            impairments: to_master,
            log: Arc::clone(&logs[TO_MASTER]),
            stop: stop.clone(),
        };
        let threads = vec![
            std::thread::spawn(move || downstream.run()),
            std::thread::spawn(move || upstream.run()),
        ];
        Self {
            front: front_addr,
            stop,
            threads,
            logs,
        }
    }

    /// Where the master sends (in place of the slave's control endpoint).
    pub fn front(&self) -> SocketAddr {
        self.front
    }

    /// Stops the proxy (after sending what it still holds) and returns both logs.
    pub fn finish(mut self) -> [Log; 2] {
        self.stop.store(true, Ordering::Relaxed);
        for t in self.threads.drain(..) {
            t.join().unwrap();
        }
        [
            self.logs[TO_SLAVE].lock().unwrap().clone(),
            self.logs[TO_MASTER].lock().unwrap().clone(),
        ]
    }
}

enum Target {
    Fixed(SocketAddr),
    /// The master's endpoint, learnt from its first datagram.
    Master,
}

struct Direction {
    input: UdpSocket,
    output: UdpSocket,
    target: Target,
    master: Arc<Mutex<Option<SocketAddr>>>,
    learn_master: bool,
    rewrite_target: Option<SocketAddrV4>,
    impairments: Impairments,
    log: Arc<Mutex<Log>>,
    stop: Arc<AtomicBool>,
}

/// A datagram waiting to be sent.
struct Pending {
    release: Instant,
    index: usize,
    bytes: Vec<u8>,
    corrupted: bool,
}

impl Direction {
    fn run(self) {
        let mut rng = fastrand::Rng::with_seed(self.impairments.seed);
        let mut queue: VecDeque<Pending> = VecDeque::new();
        let mut held: Option<(Instant, Pending)> = None;
        let mut impairable = 0u64;
        let mut buffer = vec![0u8; 65536];
        loop {
            let now = Instant::now();
            if let Some((since, _)) = &held
                && now.duration_since(*since) >= self.impairments.hold_limit
                && let Some((_, p)) = held.take()
            {
                queue.push_back(Pending { release: now, ..p });
            }
            self.send_due(&mut queue);
            let stopping = self.stop.load(Ordering::Relaxed);
            if stopping && queue.is_empty() && held.is_none() {
                return;
            }
            let wait = queue
                .front()
                .map(|p| p.release.saturating_duration_since(Instant::now()))
                .unwrap_or(Duration::from_millis(2))
                .clamp(Duration::from_micros(50), Duration::from_millis(2));
            self.input.set_read_timeout(Some(wait)).unwrap();
            let Ok((n, from)) = self.input.recv_from(&mut buffer) else {
                continue;
            };
            if self.learn_master {
                *self.master.lock().unwrap() = Some(from);
            }
            let mut bytes = buffer[..n].to_vec();
            self.rewrite(&mut bytes);
            let data = bytes.first() == Some(&pdu_type::DAT_INPUT_OUTPUT);
            let impaired = match self.impairments.only {
                Only::Data => data,
                Only::Control => !data,
                Only::All => true,
            };
            let fate = if !impaired {
                Fate::Exempt
            } else {
                impairable += 1;
                self.fate(impairable, &mut rng)
            };
            let index = {
                let mut log = self.log.lock().unwrap();
                log.arrivals.push(Arrival {
                    bytes: bytes.clone(),
                    fate,
                });
                log.arrivals.len() - 1
            };
            let now = Instant::now();
            // FIFO: nothing overtakes a delayed datagram.
            let after_queue = queue.back().map_or(now, |p| p.release.max(now));
            let pending = |bytes: Vec<u8>, corrupted: bool, release: Instant| Pending {
                release,
                index,
                bytes,
                corrupted,
            };
            match fate {
                Fate::Drop | Fate::Cut => {}
                Fate::Exempt | Fate::Pass => {
                    queue.push_back(pending(bytes, false, after_queue));
                }
                Fate::Duplicate => {
                    queue.push_back(pending(bytes.clone(), false, after_queue));
                    queue.push_back(pending(bytes, false, after_queue));
                }
                Fate::Delay => {
                    let release = (now + self.impairments.delay_by).max(after_queue);
                    queue.push_back(pending(bytes, false, release));
                }
                Fate::Corrupt => {
                    corrupt(&mut bytes, &mut rng);
                    queue.push_back(pending(bytes, true, after_queue));
                }
                Fate::Reorder => {
                    // A second one while one is held: the first goes now.
                    if let Some((_, p)) = held.take() {
                        queue.push_back(Pending {
                            release: after_queue,
                            ..p
                        });
                    }
                    held = Some((now, pending(bytes, false, now)));
                    continue;
                }
            }
            // The held datagram goes after the one that just came, unless that one is exempt
            // (a control PDU is never overtaken): then before it.
            if let Some((_, p)) = held.take() {
                let release = queue.back().map_or(now, |b| b.release);
                let p = Pending { release, ..p };
                if fate == Fate::Exempt {
                    let last = queue.len().saturating_sub(1);
                    queue.insert(last, p);
                } else {
                    queue.push_back(p);
                }
            }
        }
    }

    fn fate(&self, n: u64, rng: &mut fastrand::Rng) -> Fate {
        let imp = &self.impairments;
        // One draw per impairable datagram, whatever its fate, so the fates follow the seed.
        let x = rng.f64();
        if n <= imp.spare {
            return Fate::Exempt;
        }
        if imp.cut_after.is_some_and(|c| n > c) {
            return Fate::Cut;
        }
        let mut edge = 0.0;
        for (p, fate) in [
            (imp.drop, Fate::Drop),
            (imp.duplicate, Fate::Duplicate),
            (imp.reorder, Fate::Reorder),
            (imp.delay, Fate::Delay),
            (imp.corrupt, Fate::Corrupt),
        ] {
            edge += p;
            if x < edge {
                return fate;
            }
        }
        Fate::Pass
    }

    /// CFG_target_network_information: the slave's outputs go to the proxy's back socket.
    fn rewrite(&self, bytes: &mut Vec<u8>) {
        let Some(back) = self.rewrite_target else {
            return;
        };
        if let Ok(Pdu::NetworkInfo {
            target: true,
            seq,
            receiver,
            data_id,
            transport_protocol,
            ..
        }) = Pdu::decode(bytes)
        {
            *bytes = Pdu::NetworkInfo {
                target: true,
                seq,
                receiver,
                data_id,
                transport_protocol,
                port: back.port(),
                ip: *back.ip(),
            }
            .encode();
        }
    }

    fn send_due(&self, queue: &mut VecDeque<Pending>) {
        while queue.front().is_some_and(|p| p.release <= Instant::now()) {
            let Some(p) = queue.pop_front() else { break };
            let to = match self.target {
                Target::Fixed(to) => Some(to),
                Target::Master => *self.master.lock().unwrap(),
            };
            let Some(to) = to else { continue };
            let before = Instant::now();
            let _ = self.output.send_to(&p.bytes, to);
            let after = Instant::now();
            self.log.lock().unwrap().deliveries.push(Delivery {
                index: p.index,
                bytes: p.bytes,
                corrupted: p.corrupted,
                before,
                after,
            });
        }
    }
}

/// Truncates or extends by 1 to 7 bytes (never below the 5 bytes of a DAT header).
fn corrupt(bytes: &mut Vec<u8>, rng: &mut fastrand::Rng) {
    let k = rng.usize(1..8);
    if rng.bool() && bytes.len() >= 5 + k {
        bytes.truncate(bytes.len() - k);
    } else {
        bytes.extend((0..k).map(|_| rng.u8(..)));
    }
}
