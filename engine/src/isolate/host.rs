//! The child's side: `qcar __fmu-host --channel FILE --parent PID --started-for PATH` serves
//! the parent's requests until told to exit (or until the parent is gone): it builds each
//! participant the parent asks for ([`Op::Hello`] with a [`Build`]), then calls them as the
//! requests say, one at a time. `--started-for` only tells `ps` which FMU it was started for.
//! Whatever the FMUs do to this process, the parent lives on.

use std::ffi::OsString;
use std::fs::OpenOptions;
use std::os::unix::ffi::OsStrExt;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::Ordering;
use std::time::Duration;

use super::channel::{CAPACITY, Channel, Field, Side};
use super::os;
use super::protocol::{Build, COMPLETED, DISCARDED, Hello, Op, Status, TERMINATED, WireError};
use crate::importer::{Fmu, InstanceOptions};
use crate::participant::{Participant, ParticipantError, Snapshot, StepOutcome};

/// The hidden subcommand the parent starts its hosts with.
pub const SUBCOMMAND: &str = "__fmu-host";

/// How often an idle host looks whether its parent is still there.
const SLICE: Duration = Duration::from_millis(200);

/// Where to talk, and to whom.
#[derive(Debug, Default)]
struct HostArgs {
    channel: Option<PathBuf>,
    parent: Option<u32>,
}

/// What the host is asked to build for an FMI 2 instance of the unpacked FMU at `root`.
pub fn build_request(
    root: &std::path::Path,
    instance: &str,
    options: &InstanceOptions,
    strict: bool,
) -> Build {
    Build {
        root: root.as_os_str().as_bytes().to_vec(),
        instance: instance.to_owned(),
        logging_on: options.logging_on,
        tolerance: options.tolerance,
        strict,
    }
}

/// Runs the host with the arguments after the subcommand. Exits 0 when told to, 1 when it could
/// not start (the parent sees the exit and reports it).
pub fn main(args: impl Iterator<Item = OsString>) -> ExitCode {
    os::ignore_interrupt();
    match run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            crate::eprintln_or_drop!("qcar {SUBCOMMAND}: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: impl Iterator<Item = OsString>) -> Result<(), String> {
    let args = parse(args)?;
    let parent = args.parent.ok_or("--parent is missing")?;
    os::die_with_parent(parent).map_err(|e| e.to_string())?;
    let path = args.channel.as_ref().ok_or("--channel is missing")?;
    let file = OpenOptions::new()
        .read(true)
        .write(true)
        .open(path)
        .map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    let channel = Channel::open(&file, Side::Child).map_err(|e| e.to_string())?;
    drop(file);
    let alive = || std::os::unix::process::parent_id() == parent;
    let mut hosted = Vec::new();
    serve(&channel, &mut hosted, alive);
    drop(hosted);
    // Every participant is freed: now the parent may go on.
    channel.set(Field::Status, Status::Ok as u32);
    channel.send();
    Ok(())
}

fn parse(mut args: impl Iterator<Item = OsString>) -> Result<HostArgs, String> {
    let mut parsed = HostArgs::default();
    while let Some(flag) = args.next() {
        let flag = flag.to_string_lossy().into_owned();
        let mut value = || args.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--channel" => parsed.channel = Some(value()?.into()),
            "--parent" => parsed.parent = Some(number(&value()?)?),
            "--started-for" => {
                value()?;
            }
            other => return Err(format!("unknown argument {other}")),
        }
    }
    Ok(parsed)
}

fn number<T: std::str::FromStr>(text: &OsString) -> Result<T, String> {
    let text = text.to_string_lossy();
    text.parse()
        .map_err(|_| format!("{text:?} is not a number"))
}

/// The participant the parent asked for: an FMI 2 instance of the (unpacked) FMU. The parent
/// validated it and showed its warnings already.
fn build(request: &Build) -> Result<Box<dyn Participant>, String> {
    let path = std::path::Path::new(std::ffi::OsStr::from_bytes(&request.root));
    let fmu = Fmu::open(path)
        .map_err(|e| e.to_string())?
        .for_run(request.strict);
    let options = InstanceOptions {
        logging_on: request.logging_on,
        tolerance: request.tolerance,
        ..InstanceOptions::default()
    };
    let participant = fmu
        .instantiate(&request.instance, &options)
        .map_err(|e| e.to_string())?;
    Ok(Box::new(participant))
}

/// Builds the participant a Hello asks for as number `target` and describes it.
fn welcome(
    channel: &Channel,
    hosted: &mut Vec<Option<Box<dyn Participant>>>,
    target: usize,
) -> Result<Status, Refusal> {
    if target != hosted.len() {
        return Err(Refusal(format!(
            "participant {target} asked for where {} was next",
            hosted.len()
        )));
    }
    let request: Build = postcard::from_bytes(&channel.read_bytes())
        .map_err(|e| Refusal(format!("unreadable build request: {e}")))?;
    let participant = build(&request).map_err(Refusal)?;
    describe(channel, participant.as_ref())?;
    hosted.push(Some(participant));
    Ok(Status::Ok)
}

fn describe(channel: &Channel, participant: &dyn Participant) -> Result<(), Refusal> {
    let ports = participant.ports().to_vec();
    let enumerations = (0..ports.len())
        .filter_map(|i| participant.enumeration(i).map(|items| (i, items.to_vec())))
        .collect();
    let hello = Hello {
        name: participant.name().to_owned(),
        ports,
        enumerations,
        can_save_state: participant.can_save_state(),
    };
    match postcard::to_allocvec(&hello) {
        Ok(bytes) if channel.write_bytes(&bytes).is_ok() => Ok(()),
        _ => Err(Refusal(
            "the FMU's description does not fit the shared memory".to_owned(),
        )),
    }
}

/// Answers requests until [`Op::Exit`] or until the parent is gone.
fn serve(
    channel: &Channel,
    hosted: &mut Vec<Option<Box<dyn Participant>>>,
    alive: impl Fn() -> bool,
) {
    let mut buffers = Buffers::default();
    loop {
        if !channel.receive(None, SLICE, &alive) {
            return;
        }
        let op = Op::from_code(channel.get(Field::Op));
        let target = channel.get(Field::Target) as usize;
        let result = match op {
            Some(Op::Exit) => return,
            Some(Op::Hello) => welcome(channel, hosted, target),
            Some(Op::Free) => {
                // Dropping frees the FMU instance: a crash there is FreeInstance's.
                if let Some(slot) = hosted.get_mut(target) {
                    *slot = None;
                }
                Ok(Status::Ok)
            }
            Some(op) => match hosted.get_mut(target).and_then(Option::as_mut) {
                Some(participant) => request(channel, participant.as_mut(), op, &mut buffers),
                None => Err(Refusal(format!("no participant {target} here"))),
            },
            None => Err(Refusal("unknown operation".to_owned())),
        };
        match result {
            Ok(status) => channel.set(Field::Status, status as u32),
            Err(Refusal(message)) => {
                let _ = channel.write_bytes(message.as_bytes());
                channel.set(Field::Status, Status::Refused as u32);
            }
        }
        channel.send();
    }
}

/// One request for a participant: the communication point and the sets it carries, then the
/// call itself.
fn request(
    channel: &Channel,
    participant: &mut dyn Participant,
    op: Op,
    buffers: &mut Buffers,
) -> Result<Status, Refusal> {
    if let Some(time) = channel.point() {
        participant.communication_point(time);
    }
    match carried_sets(channel, participant, buffers)? {
        None => {
            channel.set(Field::Current, op as u32);
            answer(channel, participant, op, buffers)
        }
        Some(error) => failed(channel, &error),
    }
}

/// Applies the sets carried with the request (reals, integers, booleans), before the request;
/// a set that fails is the answer.
fn carried_sets(
    channel: &Channel,
    participant: &mut dyn Participant,
    buffers: &mut Buffers,
) -> Result<Option<ParticipantError>, Refusal> {
    let reals = channel.get(Field::PresetReals) as usize;
    let integers = channel.get(Field::PresetIntegers) as usize;
    let booleans = channel.get(Field::PresetBooleans) as usize;
    if reals + integers + booleans > CAPACITY {
        return Err(Refusal(format!("more than {CAPACITY} carried sets")));
    }
    let refs = channel.preset_refs();
    let values = channel.preset_values();
    let load = |slots: &[std::sync::atomic::AtomicU64], i: usize| slots[i].load(Ordering::Relaxed);
    let mut start = 0;
    for (count, op) in [
        (reals, Op::SetReal),
        (integers, Op::SetInteger),
        (booleans, Op::SetBoolean),
    ] {
        if count == 0 {
            continue;
        }
        let range = start..start + count;
        start += count;
        buffers.refs.clear();
        buffers
            .refs
            .extend(range.clone().map(|i| load(refs, i) as u32));
        channel.set(Field::Current, op as u32);
        let result = match op {
            Op::SetReal => {
                buffers.reals.clear();
                buffers
                    .reals
                    .extend(range.map(|i| f64::from_bits(load(values, i))));
                participant.set_real(&buffers.refs, &buffers.reals)
            }
            Op::SetInteger => {
                buffers.integers.clear();
                buffers
                    .integers
                    .extend(range.map(|i| load(values, i) as u32 as i32));
                participant.set_integer(&buffers.refs, &buffers.integers)
            }
            _ => {
                buffers.booleans.clear();
                buffers.booleans.extend(range.map(|i| load(values, i) != 0));
                participant.set_boolean(&buffers.refs, &buffers.booleans)
            }
        };
        if let Err(error) = result {
            return Ok(Some(error));
        }
    }
    Ok(None)
}

/// A request that made no sense.
struct Refusal(String);

/// The participant failed: its error goes back as the answer (not a refusal).
fn failed(channel: &Channel, error: &ParticipantError) -> Result<Status, Refusal> {
    let bytes = postcard::to_allocvec(&WireError::from(error))
        .map_err(|e| Refusal(format!("cannot encode the error: {e}")))?;
    channel
        .write_bytes(&bytes)
        .map_err(|_| Refusal(error.to_string()))?;
    Ok(Status::Failed)
}

/// Reused between requests, so the hot path does not allocate.
#[derive(Default)]
struct Buffers {
    refs: Vec<u32>,
    reals: Vec<f64>,
    integers: Vec<i32>,
    booleans: Vec<bool>,
}

fn answer(
    channel: &Channel,
    participant: &mut dyn Participant,
    op: Op,
    buffers: &mut Buffers,
) -> Result<Status, Refusal> {
    let count = channel.get(Field::Count) as usize;
    if count > CAPACITY {
        return Err(Refusal(format!("{count} references exceed {CAPACITY}")));
    }
    let refs = &mut buffers.refs;
    refs.clear();
    refs.extend(
        channel.refs()[..count]
            .iter()
            .map(|s| s.load(Ordering::Relaxed) as u32),
    );
    let values = &channel.values()[..count];
    let load = |i: usize| values[i].load(Ordering::Relaxed);
    let result: Result<(), ParticipantError> = match op {
        Op::Initialize => {
            let (start, stop) = channel.time();
            participant.initialize(start, (count == 1).then_some(stop))
        }
        Op::SetReal => {
            buffers.reals.clear();
            buffers
                .reals
                .extend((0..count).map(|i| f64::from_bits(load(i))));
            participant.set_real(refs, &buffers.reals)
        }
        Op::GetReal => {
            buffers.reals.clear();
            buffers.reals.resize(count, 0.0);
            let r = participant.get_real(refs, &mut buffers.reals);
            store(values, buffers.reals.iter().map(|v| v.to_bits()));
            r
        }
        Op::SetInteger => {
            buffers.integers.clear();
            buffers
                .integers
                .extend((0..count).map(|i| load(i) as u32 as i32));
            participant.set_integer(refs, &buffers.integers)
        }
        Op::GetInteger => {
            buffers.integers.clear();
            buffers.integers.resize(count, 0);
            let r = participant.get_integer(refs, &mut buffers.integers);
            store(
                values,
                buffers.integers.iter().map(|v| u64::from(*v as u32)),
            );
            r
        }
        Op::SetBoolean => {
            buffers.booleans.clear();
            buffers.booleans.extend((0..count).map(|i| load(i) != 0));
            participant.set_boolean(refs, &buffers.booleans)
        }
        Op::GetBoolean => {
            buffers.booleans.clear();
            buffers.booleans.resize(count, false);
            let r = participant.get_boolean(refs, &mut buffers.booleans);
            store(values, buffers.booleans.iter().map(|v| u64::from(*v)));
            r
        }
        Op::SetString => {
            let texts: Vec<String> = postcard::from_bytes(&channel.read_bytes())
                .map_err(|e| Refusal(format!("unreadable strings: {e}")))?;
            let texts: Vec<&str> = texts.iter().map(String::as_str).collect();
            participant.set_string(refs, &texts)
        }
        Op::GetString => {
            let mut texts = vec![String::new(); count];
            let r = participant.get_string(refs, &mut texts);
            if r.is_ok() {
                let bytes = postcard::to_allocvec(&texts).map_err(|e| Refusal(e.to_string()))?;
                channel
                    .write_bytes(&bytes)
                    .map_err(|room| Refusal(format!("the strings exceed {room} bytes")))?;
            }
            r
        }
        Op::DoStep => {
            let (time, step) = channel.time();
            let follow = channel.get(Field::Follow) != 0;
            channel.set(Field::Follow, 0);
            participant.do_step(time, step).map(|outcome| {
                let code = match outcome {
                    StepOutcome::Completed => {
                        if follow {
                            read_ahead(channel, participant, refs, &mut buffers.reals);
                        }
                        COMPLETED
                    }
                    StepOutcome::Discarded => DISCARDED,
                    StepOutcome::Terminated { at } => {
                        channel.set_result(at);
                        TERMINATED
                    }
                };
                channel.set(Field::Count, code);
            })
        }
        Op::Terminate => participant.terminate(),
        Op::SaveState => participant.save_state().and_then(|snapshot| {
            channel
                .write_bytes(&snapshot.0)
                .map_err(|room| ParticipantError::Other {
                    participant: participant.name().to_owned(),
                    message: format!("the saved state exceeds the {room} bytes of shared memory"),
                })
        }),
        Op::RestoreState => participant.restore_state(&Snapshot(channel.read_bytes())),
        Op::CommunicationPoint => Ok(()),
        Op::Hello | Op::Free | Op::Exit => return Err(Refusal("out of order".to_owned())),
    };
    match result {
        Ok(()) => Ok(Status::Ok),
        Err(error) => failed(channel, &error),
    }
}

/// Reads the outputs `refs` right after a completed step into the value slots, so the parent's
/// next `get_real` of them needs no exchange of its own. The parent asks only for what it read
/// after the last step, and the values are those its own call would get now: an FMU's outputs
/// change only with a set or a step (and a set makes the parent forget them). A read that
/// fails says nothing: the parent's own call then repeats it and gets the error.
fn read_ahead(
    channel: &Channel,
    participant: &mut dyn Participant,
    refs: &[u32],
    reals: &mut Vec<f64>,
) {
    channel.set(Field::Current, Op::GetReal as u32);
    reals.clear();
    reals.resize(refs.len(), 0.0);
    if participant.get_real(refs, reals).is_ok() {
        store(channel.values(), reals.iter().map(|v| v.to_bits()));
        channel.set(Field::Follow, 1);
    }
}

fn store(slots: &[std::sync::atomic::AtomicU64], bits: impl Iterator<Item = u64>) {
    for (slot, b) in slots.iter().zip(bits) {
        slot.store(b, Ordering::Relaxed);
    }
}
