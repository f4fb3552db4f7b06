//! Field anemometers read by this process: the device I/O around the pure decoders of
//! `tipoff-sensors`. A [`Driver`] opens its input, feeds the bytes to the decoder, turns readings
//! into [`WindSample`]s through the sensor's [`Mounting`] and sends them on a channel; it knows
//! nothing of Zenoh (the `tipoff anemometer` command and the node publish or consume them).
//!
//! Inputs: a serial device (NMEA or Gill; `serialport`, 8N1 at the given baud), a TCP client
//! (NMEA from a Signal K server or a serial-to-Ethernet adapter), a UDP socket (NMEA datagrams,
//! port 10110; Tempest broadcasts, port 50222, bound with `SO_REUSEADDR` so WeeWX and others
//! can listen too), and an HTTP listener (Ecowitt's custom server). A device or connection that
//! fails (a USB adapter unplugged: EIO, hang-up, end of file) is closed and reopened **by path**
//! with a backoff of [`BACKOFF_MIN`] doubling to [`BACKOFF_MAX`]; meanwhile no samples flow and
//! the node's wind goes stale.
//!
//! Every input is bounded: reads of [`READ_CHUNK`] bytes into decoders with bounded buffers,
//! datagrams of at most 4 KiB, HTTP requests of at most 12 KiB read within
//! [`HTTP_READ_TIMEOUT`].

use std::io::Read;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use tipoff_msgs::{Time, WindSample};
use tipoff_sensors::ecowitt::{self, Parsed};
use tipoff_sensors::gill::GillDecoder;
use tipoff_sensors::nmea::NmeaDecoder;
use tipoff_sensors::tempest::TempestDecoder;
use tipoff_sensors::{Event, Format, Mounting, SourceStats, StatsSnapshot};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::sync::{mpsc, watch};
use tracing::{debug, info, warn};

/// Bytes read at once from a stream.
pub const READ_CHUNK: usize = 512;
/// First wait before reopening a failed input.
pub const BACKOFF_MIN: Duration = Duration::from_millis(100);
/// Longest wait between reopen attempts.
pub const BACKOFF_MAX: Duration = Duration::from_secs(2);
/// Longest a station may take to send its whole HTTP request.
pub const HTTP_READ_TIMEOUT: Duration = Duration::from_secs(5);
/// A sensor timestamp further than this from our clock is not used as the stamp (s).
pub const MAX_SENSOR_CLOCK_SKEW_S: f64 = 30.0;
/// Serial read timeout: how often the reader thread checks for shutdown.
const SERIAL_POLL: Duration = Duration::from_millis(200);
/// Default NMEA baud (NMEA 0183: 4800 8N1).
pub const DEFAULT_NMEA_BAUD: u32 = 4800;
/// Default Gill baud (WindSonic: 9600 8N1).
pub const DEFAULT_GILL_BAUD: u32 = 9600;
/// Default Tempest listen address.
pub const DEFAULT_TEMPEST_ADDR: &str = "0.0.0.0:50222";

/// Where the bytes come from.
#[derive(Clone, Debug, PartialEq)]
pub enum Input {
    /// NMEA 0183 on a serial device.
    NmeaSerial {
        /// Device path, reopened by path after a failure (e.g. `/dev/ttyUSB0`).
        path: PathBuf,
        /// Baud rate (8N1).
        baud: u32,
    },
    /// NMEA 0183 from a TCP server.
    NmeaTcp(String),
    /// NMEA 0183 datagrams.
    NmeaUdp(SocketAddr),
    /// Gill polar continuous on a serial device.
    GillSerial {
        /// Device path.
        path: PathBuf,
        /// Baud rate (8N1).
        baud: u32,
    },
    /// Tempest UDP broadcasts, optionally from one station.
    Tempest {
        /// Address to bind (`0.0.0.0:50222`).
        addr: SocketAddr,
        /// Keep only this station (`ST-…`).
        serial: Option<String>,
    },
    /// Ecowitt custom-server HTTP uploads.
    Ecowitt(SocketAddr),
}

impl Input {
    /// The wire format.
    pub fn format(&self) -> Format {
        match self {
            Input::NmeaSerial { .. } | Input::NmeaTcp(_) | Input::NmeaUdp(_) => Format::Nmea,
            Input::GillSerial { .. } => Format::Gill,
            Input::Tempest { .. } => Format::Tempest,
            Input::Ecowitt(_) => Format::Ecowitt,
        }
    }

    /// Parses `DEVICE`, `tcp:HOST:PORT` or `udp:ADDR:PORT` for NMEA (`baud` for a device).
    pub fn nmea(spec: &str, baud: u32) -> crate::Result<Input> {
        if let Some(hp) = spec.strip_prefix("tcp:") {
            if hp
                .rsplit_once(':')
                .is_none_or(|(h, p)| h.is_empty() || p.parse::<u16>().is_err())
            {
                return Err(bad("--nmea", spec, "tcp:HOST:PORT"));
            }
            Ok(Input::NmeaTcp(hp.to_string()))
        } else if let Some(a) = spec.strip_prefix("udp:") {
            Ok(Input::NmeaUdp(addr("--nmea", a)?))
        } else {
            Ok(Input::NmeaSerial {
                path: device("--nmea", spec)?,
                baud: check_baud(baud)?,
            })
        }
    }

    /// A Gill device path.
    pub fn gill(spec: &str, baud: u32) -> crate::Result<Input> {
        Ok(Input::GillSerial {
            path: device("--gill", spec)?,
            baud: check_baud(baud)?,
        })
    }

    /// `udp:ADDR:PORT` for Tempest.
    pub fn tempest(spec: &str, serial: Option<String>) -> crate::Result<Input> {
        let a = spec
            .strip_prefix("udp:")
            .ok_or_else(|| bad("--tempest", spec, "udp:ADDR:PORT"))?;
        Ok(Input::Tempest {
            addr: addr("--tempest", a)?,
            serial,
        })
    }

    /// `http:ADDR:PORT` for Ecowitt.
    pub fn ecowitt(spec: &str) -> crate::Result<Input> {
        let a = spec
            .strip_prefix("http:")
            .ok_or_else(|| bad("--ecowitt", spec, "http:ADDR:PORT"))?;
        Ok(Input::Ecowitt(addr("--ecowitt", a)?))
    }
}

fn bad(field: &str, value: &str, want: &str) -> crate::Error {
    crate::Error::Anemometer(format!("{field} must be {want}, got {value:?}"))
}

fn addr(field: &str, a: &str) -> crate::Result<SocketAddr> {
    a.parse()
        .map_err(|_| bad(field, a, "an address ADDR:PORT such as 0.0.0.0:50222"))
}

fn device(field: &str, p: &str) -> crate::Result<PathBuf> {
    if p.is_empty() {
        return Err(bad(field, p, "a device path such as /dev/ttyUSB0"));
    }
    Ok(PathBuf::from(p))
}

fn check_baud(baud: u32) -> crate::Result<u32> {
    if (300..=921_600).contains(&baud) {
        Ok(baud)
    } else {
        Err(crate::Error::Anemometer(format!(
            "--baud must be within 300 ..= 921600, got {baud}"
        )))
    }
}

/// One sensor: input, decoder options, mounting and the source name samples carry.
#[derive(Clone, Debug)]
pub struct SensorSpec {
    /// Where the bytes come from.
    pub input: Input,
    /// NMEA: accept sentences without a checksum.
    pub allow_no_checksum: bool,
    /// North offset, declination, height.
    pub mounting: Mounting,
    /// `source` of every sample, e.g. `anemometer-1`.
    pub source: String,
}

/// Counters of a running driver, shared with whoever reports them.
#[derive(Clone, Debug, Default)]
pub struct SharedStats(Arc<Mutex<(SourceStats, Option<Instant>)>>);

impl SharedStats {
    fn with<R>(&self, f: impl FnOnce(&mut SourceStats, Instant) -> R) -> R {
        let mut g = self
            .0
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        let origin = *g.1.get_or_insert_with(Instant::now);
        f(&mut g.0, origin)
    }

    /// The counters now.
    pub fn snapshot(&self) -> StatsSnapshot {
        self.with(|s, origin| s.snapshot(origin.elapsed().as_secs_f64()))
    }
}

/// Turns decoder events into samples and counts; what every input shares.
struct Sink {
    spec: Arc<SensorSpec>,
    stats: SharedStats,
    tx: mpsc::Sender<WindSample>,
}

impl Sink {
    fn event(&self, e: Event) {
        match e {
            Event::Reading(r) => {
                let now = Time::from_system(std::time::SystemTime::now());
                match self
                    .spec
                    .mounting
                    .apply(&r, &self.spec.source, now, MAX_SENSOR_CLOCK_SKEW_S)
                {
                    Ok(sample) => {
                        self.stats
                            .with(|s, origin| s.sample(origin.elapsed().as_secs_f64()));
                        // Latest value wins: a full channel (a stalled consumer) drops.
                        if self.tx.try_send(sample).is_err() {
                            debug!(source = %self.spec.source, "sample dropped: consumer behind");
                        }
                    }
                    Err(rej) => self.reject(&rej),
                }
            }
            Event::Reject(rej) => self.reject(&rej),
        }
    }

    fn reject(&self, r: &tipoff_sensors::Reject) {
        self.stats.with(|s, _| s.reject(r.kind, &r.reason));
        debug!(source = %self.spec.source, kind = r.kind.as_str(), reason = %r.reason, "input dropped");
    }
}

/// A running driver.
#[derive(Debug)]
pub struct Driver {
    /// Its counters.
    pub stats: SharedStats,
    /// Source name.
    pub source: String,
    stop: watch::Sender<bool>,
    stop_flag: Arc<AtomicBool>,
    task: tokio::task::JoinHandle<()>,
}

impl Driver {
    /// Starts reading `spec` on the current runtime; samples go to `tx`. Binding errors (a UDP
    /// port or HTTP listener taken) are returned at once; device errors are retried.
    pub async fn start(spec: SensorSpec, tx: mpsc::Sender<WindSample>) -> crate::Result<Driver> {
        let stats = SharedStats::default();
        let _ = stats.snapshot();
        let (stop, stop_rx) = watch::channel(false);
        let stop_flag = Arc::new(AtomicBool::new(false));
        let source = spec.source.clone();
        let sink = Sink {
            spec: Arc::new(spec),
            stats: stats.clone(),
            tx,
        };
        let input = sink.spec.input.clone();
        info!(source = %source, input = ?input, "anemometer starting");
        let task = match input {
            Input::NmeaSerial { path, baud } | Input::GillSerial { path, baud } => {
                let flag = Arc::clone(&stop_flag);
                let gill = sink.spec.input.format() == Format::Gill;
                tokio::task::spawn_blocking(move || serial_loop(&path, baud, gill, &sink, &flag))
            }
            Input::NmeaTcp(hp) => tokio::spawn(tcp_loop(hp, sink, stop_rx)),
            Input::NmeaUdp(a) => {
                let sock = bind_udp(a)?;
                tokio::spawn(udp_loop(sock, sink, stop_rx, false))
            }
            Input::Tempest { addr, .. } => {
                let sock = bind_udp(addr)?;
                tokio::spawn(udp_loop(sock, sink, stop_rx, true))
            }
            Input::Ecowitt(a) => {
                let l = tokio::net::TcpListener::bind(a).await.map_err(|e| {
                    crate::Error::Anemometer(format!("--ecowitt cannot listen on {a}: {e}"))
                })?;
                tokio::spawn(http_loop(l, sink, stop_rx))
            }
        };
        Ok(Driver {
            stats,
            source,
            stop,
            stop_flag,
            task,
        })
    }

    /// Stops the driver and waits for it.
    pub async fn stop(self) {
        self.stop_flag.store(true, Ordering::Relaxed);
        let _ = self.stop.send(true);
        let _ = self.task.await;
    }
}

/// The local address a UDP input or the HTTP listener is bound to (tests bind port 0).
pub fn bind_udp(a: SocketAddr) -> crate::Result<tokio::net::UdpSocket> {
    use socket2::{Domain, Protocol, Socket, Type};
    let err =
        |e: std::io::Error| crate::Error::Anemometer(format!("cannot listen on udp {a}: {e}"));
    let s = Socket::new(Domain::for_address(a), Type::DGRAM, Some(Protocol::UDP)).map_err(err)?;
    // Tempest broadcasts are shared with WeeWX and others on the same host.
    s.set_reuse_address(true).map_err(err)?;
    s.set_nonblocking(true).map_err(err)?;
    s.bind(&a.into()).map_err(err)?;
    tokio::net::UdpSocket::from_std(s.into()).map_err(err)
}

enum Decoder {
    Nmea(NmeaDecoder),
    Gill(GillDecoder),
}

impl Decoder {
    fn feed(&mut self, bytes: &[u8], sink: &Sink) {
        match self {
            Decoder::Nmea(d) => d.feed(bytes, &mut |e| sink.event(e)),
            Decoder::Gill(d) => d.feed(bytes, &mut |e| sink.event(e)),
        }
    }
}

fn backoff_next(d: Duration) -> Duration {
    (d * 2).min(BACKOFF_MAX)
}

/// Opens the serial device by path, reads until it fails, reopens with backoff.
fn serial_loop(path: &std::path::Path, baud: u32, gill: bool, sink: &Sink, stop: &AtomicBool) {
    let mut backoff = BACKOFF_MIN;
    let mut buf = [0u8; READ_CHUNK];
    let mut logged_down = false;
    while !stop.load(Ordering::Relaxed) {
        let port = serialport::new(path.to_string_lossy(), baud)
            .data_bits(serialport::DataBits::Eight)
            .parity(serialport::Parity::None)
            .stop_bits(serialport::StopBits::One)
            .flow_control(serialport::FlowControl::None)
            .timeout(SERIAL_POLL)
            .open();
        let mut port = match port {
            Ok(p) => p,
            Err(e) => {
                if !logged_down {
                    warn!(source = %sink.spec.source, path = %path.display(), error = %e, "cannot open the anemometer; retrying");
                    logged_down = true;
                }
                std::thread::sleep(backoff);
                backoff = backoff_next(backoff);
                continue;
            }
        };
        // What the path resolved to when opened: a device node that goes away (a USB adapter
        // unplugged, a pty whose other side closed) is noticed even when reads only time out.
        let node = std::fs::canonicalize(path).ok();
        info!(source = %sink.spec.source, path = %path.display(), baud, "anemometer open");
        logged_down = false;
        let mut dec = if gill {
            Decoder::Gill(GillDecoder::new())
        } else {
            Decoder::Nmea(NmeaDecoder::new(sink.spec.allow_no_checksum))
        };
        loop {
            if stop.load(Ordering::Relaxed) {
                return;
            }
            match port.read(&mut buf) {
                Ok(0) => {
                    warn!(source = %sink.spec.source, path = %path.display(), "anemometer: end of file; reopening");
                    break;
                }
                Ok(n) => {
                    backoff = BACKOFF_MIN;
                    dec.feed(&buf[..n], sink);
                }
                Err(e) if e.kind() == std::io::ErrorKind::TimedOut => {
                    if std::fs::canonicalize(path).ok() != node {
                        warn!(source = %sink.spec.source, path = %path.display(), "anemometer device gone; reopening");
                        break;
                    }
                }
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => {
                    warn!(source = %sink.spec.source, path = %path.display(), error = %e, "anemometer vanished; reopening");
                    break;
                }
            }
        }
        drop(port);
        std::thread::sleep(backoff);
        backoff = backoff_next(backoff);
    }
}

async fn tcp_loop(hp: String, sink: Sink, mut stop: watch::Receiver<bool>) {
    let mut backoff = BACKOFF_MIN;
    let mut buf = [0u8; READ_CHUNK];
    loop {
        let conn = tokio::select! {
            _ = stop.changed() => return,
            c = tokio::net::TcpStream::connect(&hp) => c,
        };
        match conn {
            Ok(mut s) => {
                info!(source = %sink.spec.source, server = %hp, "NMEA TCP connected");
                let mut dec = NmeaDecoder::new(sink.spec.allow_no_checksum);
                loop {
                    let r = tokio::select! {
                        _ = stop.changed() => return,
                        r = s.read(&mut buf) => r,
                    };
                    match r {
                        Ok(0) => {
                            warn!(source = %sink.spec.source, server = %hp, "NMEA server closed; reconnecting");
                            break;
                        }
                        Ok(n) => {
                            backoff = BACKOFF_MIN;
                            dec.feed(&buf[..n], &mut |e| sink.event(e));
                        }
                        Err(e) => {
                            warn!(source = %sink.spec.source, server = %hp, error = %e, "NMEA TCP failed; reconnecting");
                            break;
                        }
                    }
                }
            }
            Err(e) => {
                debug!(source = %sink.spec.source, server = %hp, error = %e, "NMEA TCP connect failed")
            }
        }
        tokio::select! {
            _ = stop.changed() => return,
            _ = tokio::time::sleep(backoff) => {}
        }
        backoff = backoff_next(backoff);
    }
}

async fn udp_loop(
    sock: tokio::net::UdpSocket,
    sink: Sink,
    mut stop: watch::Receiver<bool>,
    tempest: bool,
) {
    let mut buf = vec![0u8; tipoff_sensors::tempest::MAX_DATAGRAM_LEN + 1];
    let mut nmea = NmeaDecoder::new(sink.spec.allow_no_checksum);
    let mut temp = TempestDecoder::new(match &sink.spec.input {
        Input::Tempest { serial, .. } => serial.clone(),
        _ => None,
    });
    loop {
        let r = tokio::select! {
            _ = stop.changed() => return,
            r = sock.recv_from(&mut buf) => r,
        };
        match r {
            Ok((n, _from)) => {
                let d = &buf[..n];
                if tempest {
                    sink.event(temp.decode(d));
                } else {
                    // A datagram holds whole sentences; the last may lack its CR/LF.
                    nmea.feed(d, &mut |e| sink.event(e));
                    nmea.flush(&mut |e| sink.event(e));
                }
            }
            Err(e) => {
                warn!(source = %sink.spec.source, error = %e, "UDP receive failed");
                tokio::time::sleep(BACKOFF_MIN).await;
            }
        }
    }
}

async fn http_loop(l: tokio::net::TcpListener, sink: Sink, mut stop: watch::Receiver<bool>) {
    let sink = Arc::new(sink);
    loop {
        let c = tokio::select! {
            _ = stop.changed() => return,
            c = l.accept() => c,
        };
        match c {
            Ok((s, peer)) => {
                let sink = Arc::clone(&sink);
                tokio::spawn(async move {
                    if tokio::time::timeout(HTTP_READ_TIMEOUT, http_conn(s, &sink))
                        .await
                        .is_err()
                    {
                        sink.reject(&tipoff_sensors::Reject::invalid(format!(
                            "HTTP request from {peer} not complete within {} s",
                            HTTP_READ_TIMEOUT.as_secs()
                        )));
                    }
                });
            }
            Err(e) => {
                warn!(error = %e, "HTTP accept failed");
                tokio::time::sleep(BACKOFF_MIN).await;
            }
        }
    }
}

async fn http_conn(mut s: tokio::net::TcpStream, sink: &Sink) {
    let mut buf = Vec::with_capacity(2048);
    let mut chunk = [0u8; 1024];
    let limit = ecowitt::MAX_HEAD_LEN + ecowitt::MAX_BODY_LEN;
    loop {
        match s.read(&mut chunk).await {
            Ok(0) | Err(_) => return,
            Ok(n) => buf.extend_from_slice(&chunk[..n.min(limit + 1 - buf.len().min(limit))]),
        }
        match ecowitt::parse_request(&buf) {
            Ok(Parsed::Partial) if buf.len() <= limit => continue,
            Ok(Parsed::Partial) => {
                sink.reject(&tipoff_sensors::Reject::invalid("HTTP request too long"));
                let _ = s.write_all(ecowitt::RESPONSE_BAD_REQUEST).await;
                return;
            }
            Ok(Parsed::Complete(req)) if req.method == "POST" => {
                sink.event(ecowitt::decode_body(&req.body));
                let _ = s.write_all(ecowitt::RESPONSE_OK).await;
                return;
            }
            Ok(Parsed::Complete(req)) => {
                sink.reject(&tipoff_sensors::Reject::ignored(format!(
                    "HTTP {} is not an upload",
                    tipoff_sensors::excerpt(req.method.as_bytes())
                )));
                let _ = s.write_all(ecowitt::RESPONSE_BAD_REQUEST).await;
                return;
            }
            Err(r) => {
                sink.reject(&r);
                let _ = s.write_all(ecowitt::RESPONSE_BAD_REQUEST).await;
                return;
            }
        }
    }
}
