//! The slave on UDP: one control socket that receives requests (and DAT) and sends everything,
//! as DCPLib's slave does, plus the DAT sockets CFG_source_network_information asks for. Each
//! socket has a reader thread that stamps every datagram with its arrival time; the state
//! machine runs on the calling thread, woken by a datagram or by its next deadline (an SRT
//! tick, the fail-safe, the heartbeat).

use std::io;
use std::net::{SocketAddr, UdpSocket};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::machine::{Action, Slave};
use crate::constants::State;

/// How a served session ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Ended {
    /// The master deregistered.
    Deregistered,
    /// The slave went to ERROR_HANDLING and no master came back for it.
    Error(String),
    /// [`Server::stop`] was called.
    Stopped,
}

/// One datagram and when it arrived.
type Datagram = (Vec<u8>, SocketAddr, Instant);

/// A running slave server.
pub struct Server {
    control: UdpSocket,
    sender: Sender<Datagram>,
    receiver: Receiver<Datagram>,
    stop: Arc<AtomicBool>,
    readers: Vec<JoinHandle<()>>,
    /// How long to wait after an error for the master to reset or deregister.
    pub error_grace: Duration,
}

impl Server {
    /// Serves on `control` (already bound).
    pub fn new(control: UdpSocket) -> io::Result<Self> {
        let (sender, receiver) = mpsc::channel();
        let mut server = Self {
            control,
            sender,
            receiver,
            stop: Arc::new(AtomicBool::new(false)),
            readers: Vec::new(),
            error_grace: Duration::from_secs(1),
        };
        let socket = server.control.try_clone()?;
        server.listen(socket)?;
        Ok(server)
    }

    /// A flag that ends [`Server::serve`] when set (from another thread).
    pub fn stop_flag(&self) -> Arc<AtomicBool> {
        self.stop.clone()
    }

    pub fn local_addr(&self) -> io::Result<SocketAddr> {
        self.control.local_addr()
    }

    fn listen(&mut self, socket: UdpSocket) -> io::Result<()> {
        socket.set_read_timeout(Some(Duration::from_millis(50)))?;
        let sender = self.sender.clone();
        let stop = self.stop.clone();
        self.readers.push(std::thread::spawn(move || {
            let mut buffer = vec![0u8; 65536];
            while !stop.load(Ordering::Relaxed) {
                match socket.recv_from(&mut buffer) {
                    Ok((n, from)) => {
                        if sender
                            .send((buffer[..n].to_vec(), from, Instant::now()))
                            .is_err()
                        {
                            return;
                        }
                    }
                    Err(e)
                        if matches!(
                            e.kind(),
                            io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut
                        ) => {}
                    // ICMP port unreachable from an earlier send shows up here on Linux.
                    Err(e) if e.kind() == io::ErrorKind::ConnectionRefused => {}
                    Err(_) => std::thread::sleep(Duration::from_millis(1)),
                }
            }
        }));
        Ok(())
    }

    /// Runs `slave` until a session ends (with `once`) or [`Server::stop_flag`] is set; `log`
    /// gets every report.
    pub fn serve(&mut self, slave: &mut Slave, once: bool, log: &mut dyn FnMut(&str)) -> Ended {
        let mut error_since: Option<Instant> = None;
        loop {
            if self.stop.load(Ordering::Relaxed) {
                return Ended::Stopped;
            }
            let now = Instant::now();
            let wait = slave
                .next_deadline()
                .map_or(Duration::from_millis(50), |d| {
                    d.saturating_duration_since(now)
                })
                .min(Duration::from_millis(50));
            let actions = match self.receiver.recv_timeout(wait) {
                Ok((bytes, from, at)) => {
                    let mut actions = slave.poll(at);
                    actions.extend(slave.handle(&bytes, from, at));
                    actions
                }
                Err(RecvTimeoutError::Timeout) => slave.poll(Instant::now()),
                Err(RecvTimeoutError::Disconnected) => return Ended::Stopped,
            };
            for action in actions {
                match action {
                    Action::Send(to, bytes) => {
                        let _ = self.control.send_to(&bytes, to);
                    }
                    Action::BindData(endpoint) => match UdpSocket::bind(endpoint) {
                        Ok(socket) => {
                            if let Err(e) = self.listen(socket) {
                                log(&format!("cannot listen on {endpoint}: {e}"));
                            }
                        }
                        Err(e) => log(&format!("cannot bind the DAT endpoint {endpoint}: {e}")),
                    },
                    Action::Report(message) => log(&message),
                    Action::Deregistered if once => return Ended::Deregistered,
                    Action::Deregistered => {}
                }
            }
            match slave.state() {
                State::ErrorResolved => {
                    let since = *error_since.get_or_insert_with(Instant::now);
                    if once && since.elapsed() > self.error_grace {
                        return Ended::Error(slave.error().unwrap_or("error").to_owned());
                    }
                }
                _ => error_since = None,
            }
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        for reader in self.readers.drain(..) {
            let _ = reader.join();
        }
    }
}
