//! The Zenoh side: subscribers on `tipoff/<site>/*/{advice,status,preview,wind}` and the site's
//! wind `tipoff/<site>/wind` (key expressions from `tipoff_msgs::keys` only). Read-only: the dashboard declares no publisher
//! and no queryable, and puts nothing.

use std::sync::Arc;
use std::time::Instant;

use tipoff_msgs::{Encoding, Topic, WindSample, keys};
use tokio::sync::watch;
use tokio::task::JoinHandle;
use zenoh::Session;
use zenoh::bytes::Encoding as ZEncoding;
use zenoh::sample::Sample;

use crate::error::{Error, Result};
use crate::hub::{Event, Hub};

/// The topics the dashboard reads.
pub const TOPICS: [Topic; 4] = [Topic::Advice, Topic::Status, Topic::Preview, Topic::Wind];

/// A sink for every accepted message besides the hub (the Foxglove server).
pub trait Sink: Send + Sync + 'static {
    /// Called for each accepted message of `pad`, in arrival order.
    fn log(&self, pad: &str, event: &Event);
    /// Called for each accepted sample of the site's wind (`tipoff/<site>/wind`).
    fn log_site_wind(&self, _wind: &WindSample) {}
}

/// The tipoff encoding a Zenoh encoding names; JSON when it names none (`zenoh/bytes`, the
/// default of a publisher that sets none).
pub fn payload_encoding(z: &ZEncoding) -> Result<Encoding> {
    Ok(Encoding::from_payload_mime(&z.to_string(), Encoding::Json)?)
}

fn on_sample(hub: &Hub, sinks: &[Arc<dyn Sink>], sample: &Sample) {
    let decoded = payload_encoding(sample.encoding()).and_then(|enc| {
        hub.decode(
            sample.key_expr().as_str(),
            &sample.payload().to_bytes(),
            enc,
        )
    });
    match decoded {
        Ok((pad, event)) => {
            for s in sinks {
                s.log(&pad, &event);
            }
            hub.apply(&pad, event, Instant::now());
        }
        Err(e) => hub.refuse(&e),
    }
}

fn on_site_sample(hub: &Hub, sinks: &[Arc<dyn Sink>], sample: &Sample) {
    let decoded = payload_encoding(sample.encoding()).and_then(|enc| {
        hub.decode_site_wind(
            sample.key_expr().as_str(),
            &sample.payload().to_bytes(),
            enc,
        )
    });
    match decoded {
        Ok(w) => {
            for s in sinks {
                s.log_site_wind(&w);
            }
            hub.apply_site_wind(w, Instant::now());
        }
        Err(e) => hub.refuse(&e),
    }
}

/// The routers and peers `session` is connected to now (Zenoh's session info), for
/// [`Hub::set_link`].
pub async fn link_counts(session: &Session) -> (usize, usize) {
    let info = session.info();
    let routers = info.routers_zid().await.count();
    let peers = info.peers_zid().await.count();
    (routers, peers)
}

/// Declares the subscribers on `session` and spawns the task that feeds `hub` (and `sinks`)
/// until `stop` turns true.
///
/// Advice, status and wind (at most [`crate::hub::MAX_PAYLOAD_BYTES`] each) are applied in the
/// subscriber's callback, on the Zenoh thread that received them: the range view is rebuilt
/// before the next sample is read, and a sample never waits in our runtime's queue behind the
/// browsers' push tasks (the load bench: wind put to push received). A preview may be 4 MiB of
/// JSON, too long to decode on Zenoh's receiving thread: it goes through a channel to a task.
pub async fn spawn(
    session: &Session,
    hub: Arc<Hub>,
    sinks: Vec<Arc<dyn Sink>>,
    mut stop: watch::Receiver<bool>,
) -> Result<JoinHandle<()>> {
    let sinks: Arc<[Arc<dyn Sink>]> = sinks.into();
    let declare_error = |key: &str, e: zenoh::Error| Error::Zenoh {
        what: format!("declaring the subscriber on {key}"),
        message: e.to_string(),
    };
    let mut inline = Vec::new();
    for topic in [Topic::Advice, Topic::Status, Topic::Wind] {
        let key = keys::all_pads(hub.site(), topic);
        let (hub, sinks) = (Arc::clone(&hub), Arc::clone(&sinks));
        let sub = session
            .declare_subscriber(key.clone())
            .callback(move |sample| on_sample(&hub, &sinks, &sample))
            .await
            .map_err(|e| declare_error(&key, e))?;
        inline.push(sub);
    }
    // The site's wind (the field's one anemometer for every pad), `tipoff/<site>/wind`.
    let key = keys::site_wind(hub.site());
    let (site_hub, site_sinks) = (Arc::clone(&hub), Arc::clone(&sinks));
    let sub = session
        .declare_subscriber(key.clone())
        .callback(move |sample| on_site_sample(&site_hub, &site_sinks, &sample))
        .await
        .map_err(|e| declare_error(&key, e))?;
    inline.push(sub);
    let key = keys::all_pads(hub.site(), Topic::Preview);
    let preview = session
        .declare_subscriber(key.clone())
        .await
        .map_err(|e| declare_error(&key, e))?;
    Ok(tokio::spawn(async move {
        loop {
            tokio::select! {
                _ = stop.changed() => break,
                s = preview.recv_async() => match s {
                    Ok(s) => on_sample(&hub, &sinks, &s),
                    Err(_) => break,
                },
            }
        }
        // Dropping a subscriber undeclares it: no callback runs after this.
        drop((inline, preview));
    }))
}
