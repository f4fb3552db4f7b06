//! WeatherFlow Tempest local UDP broadcast (port 50222, firmware 171).
//!
//! One JSON object per datagram. Wind comes in two packet types:
//! - `rapid_wind` every 3 s: `"ob": [epoch_s, speed_mps, direction_deg]`;
//! - `obs_st` every minute: `"obs": [[epoch_s, lull_mps, avg_mps, gust_mps, direction_deg,
//!   sample_interval_s, …]]`, the direction a vector average.
//!
//! Every other type (`device_status`, `hub_status`, `evt_precip`, `evt_strike`, …) is ignored
//! and counted, as are packets of another station when a serial filter is set, and duplicates:
//! a packet whose (serial, type, epoch) was already seen, or older than the last by less than
//! [`REPLAY_WINDOW_S`] (the hub repeats; some networks deliver a broadcast twice). Directions
//! are from the station's north mark (aligned at installation): [`Reference::Sensor`].

use serde_json::Value;

use crate::{Event, Reading, Reference, Reject, check_direction, check_speed, excerpt};

/// Largest datagram parsed (bytes); an `obs_st` is about 300.
pub const MAX_DATAGRAM_LEN: usize = 4096;
/// An epoch at most this much older than the last one seen of the same kind is a duplicate (s).
pub const REPLAY_WINDOW_S: f64 = 600.0;
/// Stations remembered for duplicate detection.
const MAX_STATIONS: usize = 8;

#[derive(Clone, Debug)]
struct Seen {
    serial: String,
    rapid_epoch: Option<f64>,
    obs_epoch: Option<f64>,
}

/// Decodes datagrams, remembering the last epochs for duplicate detection.
#[derive(Clone, Debug, Default)]
pub struct TempestDecoder {
    /// Keep only packets whose `serial_number` is this (e.g. `ST-00055227`).
    pub serial: Option<String>,
    seen: Vec<Seen>,
}

impl TempestDecoder {
    /// A decoder, optionally for one station.
    pub fn new(serial: Option<String>) -> Self {
        Self {
            serial,
            seen: Vec::new(),
        }
    }

    /// One datagram.
    pub fn decode(&mut self, datagram: &[u8]) -> Event {
        match self.decode_inner(datagram) {
            Ok(r) => Event::Reading(r),
            Err(r) => Event::Reject(r),
        }
    }

    fn decode_inner(&mut self, datagram: &[u8]) -> Result<Reading, Reject> {
        if datagram.len() > MAX_DATAGRAM_LEN {
            return Err(Reject::invalid(format!(
                "datagram of {} bytes is over {MAX_DATAGRAM_LEN}",
                datagram.len()
            )));
        }
        let v: Value = serde_json::from_slice(datagram)
            .map_err(|e| Reject::invalid(format!("not JSON ({e}): {}", excerpt(datagram))))?;
        let obj = v
            .as_object()
            .ok_or_else(|| Reject::invalid("datagram is not a JSON object"))?;
        let kind = obj.get("type").and_then(Value::as_str).unwrap_or_default();
        let serial = obj
            .get("serial_number")
            .and_then(Value::as_str)
            .unwrap_or_default();
        if !matches!(kind, "rapid_wind" | "obs_st") {
            return Err(Reject::ignored(format!(
                "packet type {:?} is not wind",
                excerpt(kind.as_bytes())
            )));
        }
        if let Some(want) = &self.serial
            && serial != want
        {
            return Err(Reject::ignored(format!(
                "station {:?} is not {want}",
                excerpt(serial.as_bytes())
            )));
        }
        let reading = if kind == "rapid_wind" {
            let ob = obj
                .get("ob")
                .and_then(Value::as_array)
                .ok_or_else(|| Reject::invalid("rapid_wind without an \"ob\" array"))?;
            let epoch = num(ob, 0, "rapid_wind ob[0] (epoch)")?;
            let speed = check_speed("rapid_wind speed", num(ob, 1, "rapid_wind ob[1] (speed)")?)?;
            let dir = check_direction(
                "rapid_wind direction",
                num(ob, 2, "rapid_wind ob[2] (direction)")?,
            )?;
            let mut r = Reading::new(speed, Some(dir), Reference::Sensor);
            r.epoch_s = Some(epoch);
            r
        } else {
            let obs = obj
                .get("obs")
                .and_then(Value::as_array)
                .and_then(|o| o.first())
                .and_then(Value::as_array)
                .ok_or_else(|| Reject::invalid("obs_st without an \"obs\" array of arrays"))?;
            let epoch = num(obs, 0, "obs_st obs[0] (epoch)")?;
            let avg = check_speed("obs_st wind avg", num(obs, 2, "obs_st obs[2] (wind avg)")?)?;
            let gust = check_speed(
                "obs_st wind gust",
                num(obs, 3, "obs_st obs[3] (wind gust)")?,
            )?;
            let dir = check_direction(
                "obs_st wind direction",
                num(obs, 4, "obs_st obs[4] (wind direction)")?,
            )?;
            let mut r = Reading::new(avg, Some(dir), Reference::Sensor);
            r.gust_mps = Some(gust.max(avg));
            r.epoch_s = Some(epoch);
            r
        };
        self.check_fresh(serial, kind == "rapid_wind", reading.epoch_s.unwrap_or(0.0))?;
        Ok(reading)
    }

    fn check_fresh(&mut self, serial: &str, rapid: bool, epoch: f64) -> Result<(), Reject> {
        if epoch <= 0.0 {
            return Err(Reject::invalid(format!("epoch must be > 0, got {epoch}")));
        }
        let i = match self.seen.iter().position(|s| s.serial == serial) {
            Some(i) => i,
            None => {
                if self.seen.len() >= MAX_STATIONS {
                    self.seen.remove(0);
                }
                self.seen.push(Seen {
                    serial: serial.chars().take(32).collect(),
                    rapid_epoch: None,
                    obs_epoch: None,
                });
                self.seen.len() - 1
            }
        };
        let slot = if rapid {
            &mut self.seen[i].rapid_epoch
        } else {
            &mut self.seen[i].obs_epoch
        };
        if let Some(last) = *slot
            && epoch <= last
            && last - epoch < REPLAY_WINDOW_S
        {
            return Err(Reject::ignored(format!(
                "duplicate or late packet (epoch {epoch}, last {last})"
            )));
        }
        *slot = Some(epoch);
        Ok(())
    }
}

fn num(a: &[Value], i: usize, name: &str) -> Result<f64, Reject> {
    match a.get(i) {
        Some(Value::Number(n)) => n
            .as_f64()
            .filter(|v| v.is_finite())
            .ok_or_else(|| Reject::invalid(format!("{name} is not a finite number"))),
        Some(Value::Null) => Err(Reject::invalid(format!("{name} is null (sensor failed)"))),
        Some(_) => Err(Reject::invalid(format!("{name} is not a number"))),
        None => Err(Reject::invalid(format!("{name} is missing"))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::RejectKind;

    /// As WeatherFlow's UDP reference documents them.
    const RAPID: &str = r#"{"serial_number":"ST-00055227","type":"rapid_wind","hub_sn":"HB-00069665","ob":[1677182716,0.61,306]}"#;
    const OBS: &str = r#"{"serial_number":"ST-00055227","type":"obs_st","hub_sn":"HB-00069665","obs":[[1677182716,0,0.13,0.89,308,3,1012.51,-6.01,81.98,6983,0.08,58,0,0,0,0,2.8,1]],"firmware_revision":171}"#;
    const HUB: &str = r#"{"serial_number":"HB-00069665","type":"hub_status","firmware_revision":"171","uptime":1670133,"rssi":-62,"timestamp":1677182716,"reset_flags":"BOR,PIN,POR","seq":48}"#;

    fn reject_kind(e: &Event) -> Option<RejectKind> {
        match e {
            Event::Reject(r) => Some(r.kind),
            Event::Reading(_) => None,
        }
    }

    #[test]
    fn reference_packets() {
        let mut d = TempestDecoder::new(None);
        let Event::Reading(r) = d.decode(RAPID.as_bytes()) else {
            panic!("rapid_wind")
        };
        assert_eq!(
            (r.speed_mps, r.direction_deg, r.epoch_s),
            (0.61, Some(306.0), Some(1677182716.0))
        );
        let Event::Reading(r) = d.decode(OBS.as_bytes()) else {
            panic!("obs_st")
        };
        assert_eq!(
            (r.speed_mps, r.gust_mps, r.direction_deg),
            (0.13, Some(0.89), Some(308.0))
        );
        assert_eq!(
            reject_kind(&d.decode(HUB.as_bytes())),
            Some(RejectKind::Ignored)
        );
    }

    #[test]
    fn duplicates_and_other_stations_dropped() {
        let mut d = TempestDecoder::new(Some("ST-00055227".into()));
        assert_eq!(reject_kind(&d.decode(RAPID.as_bytes())), None);
        assert_eq!(
            reject_kind(&d.decode(RAPID.as_bytes())),
            Some(RejectKind::Ignored)
        );
        let next = RAPID.replace("1677182716", "1677182719");
        assert_eq!(reject_kind(&d.decode(next.as_bytes())), None);
        let other = next.replace("ST-00055227", "ST-00000001");
        assert_eq!(
            reject_kind(&d.decode(other.as_bytes())),
            Some(RejectKind::Ignored)
        );
        // Without the filter the other station is a sample of its own.
        let mut d = TempestDecoder::new(None);
        assert_eq!(reject_kind(&d.decode(next.as_bytes())), None);
        assert_eq!(reject_kind(&d.decode(other.as_bytes())), None);
    }

    #[test]
    fn bad_packets_invalid() {
        let mut d = TempestDecoder::new(None);
        for bad in [
            "",
            "{",
            "[1,2]",
            r#"{"type":"rapid_wind"}"#,
            r#"{"type":"rapid_wind","ob":[1677182716,null,306]}"#,
            r#"{"type":"rapid_wind","ob":[1677182716,0.61]}"#,
            r#"{"type":"rapid_wind","ob":[1677182716,-1,306]}"#,
            r#"{"type":"rapid_wind","ob":[1677182716,1,361]}"#,
            r#"{"type":"rapid_wind","ob":[1677182716,"1",36]}"#,
            r#"{"type":"rapid_wind","ob":[0,1,36]}"#,
            r#"{"type":"obs_st","obs":[1677182716,0,0.13,0.89,308]}"#,
            r#"{"type":"obs_st","obs":[[1677182716,0,0.13,null,308]]}"#,
        ] {
            assert_eq!(
                reject_kind(&d.decode(bad.as_bytes())),
                Some(RejectKind::Invalid),
                "{bad}"
            );
        }
        let huge = vec![b' '; MAX_DATAGRAM_LEN + 1];
        assert_eq!(reject_kind(&d.decode(&huge)), Some(RejectKind::Invalid));
    }
}
