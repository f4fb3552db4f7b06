//! The same topics over the Foxglove WebSocket protocol, with Foxglove's own SDK.
//!
//! Every accepted message of a pad goes out on a channel named as its ROS 2 topic,
//! `/tipoff/<pad>/{advice,status,preview,wind}` ([`tipoff_msgs::ros2::topic`]), and the site's
//! wind on [`ros2::SITE_WIND_TOPIC`] (`/tipoff/wind`), JSON-encoded,
//! with a JSON schema built from the message's `.msg` fields ([`Message::FIELDS`]). The field
//! names are the ROS 2 ones, so a Foxglove layout made here also reads a ROS 2 source through
//! `foxglove_bridge` (`launch-scripts/tipoff.foxglove.json`). The SDK queues a bounded backlog
//! per client and drops for a slow one: a viewer never holds up the dashboard.

use std::collections::HashMap;
use std::net::SocketAddr;
use std::sync::{Arc, Mutex};

use foxglove::{Context, RawChannel, Schema, WebSocketServerHandle};
use serde_json::{Value, json};
use tipoff_msgs::{
    Field, LaunchAdvice, Message, NodeStatus, Topic, TrajectoryPreview, TrajectorySample,
    TrajectorySummary, WindSample, WindSourceStatus, ros2,
};
use tracing::warn;

use crate::error::{Error, Result};
use crate::hub::{Event, MAX_PADS};
use crate::subscriber::Sink;

/// The message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "json";
/// The schema encoding of every channel.
pub const SCHEMA_ENCODING: &str = "jsonschema";

/// The JSON schema of one field type as written in a `.msg` file (as the JSON encoding carries
/// it: optional `T[<=1]` fields are a value or `null`).
fn field_schema(ty: &str) -> Value {
    if let Some(inner) = ty.strip_suffix("[<=1]") {
        let mut s = field_schema(inner);
        if let Some(t) = s.get("type").and_then(Value::as_str).map(str::to_string) {
            s["type"] = json!([t, "null"]);
        }
        return s;
    }
    if let Some(inner) = ty.strip_suffix("[]") {
        return json!({ "type": "array", "items": field_schema(inner) });
    }
    if let Some((inner, bound)) = ty.strip_suffix(']').and_then(|t| t.split_once("[<="))
        && let Ok(max) = bound.parse::<u64>()
    {
        return json!({ "type": "array", "items": field_schema(inner), "maxItems": max });
    }
    match ty {
        "float32" | "float64" => json!({ "type": "number" }),
        "bool" => json!({ "type": "boolean" }),
        "string" => json!({ "type": "string" }),
        "int8" | "int16" | "int32" | "int64" | "uint8" | "uint16" | "uint32" | "uint64" => {
            json!({ "type": "integer" })
        }
        "builtin_interfaces/Time" => object_schema(&[("sec", "int32"), ("nanosec", "uint32")]),
        "TrajectorySummary" => object_schema(TrajectorySummary::FIELDS),
        "TrajectorySample" => object_schema(TrajectorySample::FIELDS),
        "WindSourceStatus" => object_schema(WindSourceStatus::FIELDS),
        other => {
            // Every field type of tipoff_msgs is listed above; a test checks it.
            warn!(ty = other, "no JSON schema for a field type");
            json!({})
        }
    }
}

fn object_schema(fields: &[Field]) -> Value {
    let properties: serde_json::Map<String, Value> = fields
        .iter()
        .map(|(name, ty)| ((*name).to_string(), field_schema(ty)))
        .collect();
    let required: Vec<&str> = fields.iter().map(|(name, _)| *name).collect();
    json!({ "type": "object", "properties": properties, "required": required })
}

/// The JSON schema of message `T`.
pub fn json_schema<T: Message>() -> Value {
    let mut s = object_schema(T::FIELDS);
    s["title"] = json!(T::TYPE_NAME);
    s["$schema"] = json!("https://json-schema.org/draft/2020-12/schema");
    s
}

fn schema<T: Message>() -> Schema {
    let text = serde_json::to_vec(&json_schema::<T>()).expect("a JSON value serializes");
    Schema::new(T::TYPE_NAME, SCHEMA_ENCODING, text)
}

/// The Foxglove WebSocket server and its channels.
pub struct FoxgloveServer {
    ctx: Arc<Context>,
    channels: Mutex<HashMap<(String, Topic), Arc<RawChannel>>>,
    handle: Mutex<Option<WebSocketServerHandle>>,
    port: u16,
}

impl std::fmt::Debug for FoxgloveServer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FoxgloveServer")
            .field("port", &self.port)
            .finish_non_exhaustive()
    }
}

impl FoxgloveServer {
    /// Starts the server on `addr` (port 0: any free port), in a context of its own.
    pub async fn start(addr: SocketAddr) -> Result<Arc<Self>> {
        let ctx = Context::new();
        let handle = ctx
            .websocket_server()
            .name("tipoff dashboard")
            .bind(addr.ip().to_string(), addr.port())
            .start()
            .await
            .map_err(|e| Error::Io {
                what: format!("starting the Foxglove server on {addr}"),
                source: std::io::Error::other(e.to_string()),
            })?;
        let port = handle.port();
        Ok(Arc::new(Self {
            ctx,
            channels: Mutex::new(HashMap::new()),
            handle: Mutex::new(Some(handle)),
            port,
        }))
    }

    /// The bound port.
    pub fn port(&self) -> u16 {
        self.port
    }

    /// Stops the server and waits for its tasks.
    pub async fn stop(&self) {
        let handle = self.handle.lock().unwrap_or_else(|p| p.into_inner()).take();
        if let Some(h) = handle {
            h.stop().wait().await;
        }
    }

    /// The channel of `topic` of `pad`; `pad` `None`: the site's wind.
    fn channel(&self, pad: Option<&str>, topic: Topic) -> Option<Arc<RawChannel>> {
        let mut channels = self.channels.lock().unwrap_or_else(|p| p.into_inner());
        // The site's channel is keyed by the empty name, which no pad has.
        let key = (pad.unwrap_or_default().to_string(), topic);
        if let Some(c) = channels.get(&key) {
            return Some(Arc::clone(c));
        }
        if channels.len() > 4 * MAX_PADS {
            return None;
        }
        let schema = match topic {
            Topic::Advice => schema::<LaunchAdvice>(),
            Topic::Status => schema::<NodeStatus>(),
            Topic::Preview => schema::<TrajectoryPreview>(),
            Topic::Wind => schema::<WindSample>(),
            Topic::Motor | Topic::Rocket => return None,
        };
        let built = self
            .ctx
            .channel_builder(match pad {
                Some(pad) => ros2::topic(pad, topic),
                None => ros2::SITE_WIND_TOPIC.to_string(),
            })
            .message_encoding(MESSAGE_ENCODING)
            .schema(schema)
            .build_raw();
        match built {
            Ok(c) => {
                channels.insert(key, Arc::clone(&c));
                Some(c)
            }
            Err(e) => {
                warn!(error = %e, pad, %topic, "Foxglove channel refused");
                None
            }
        }
    }
}

impl Sink for FoxgloveServer {
    fn log(&self, pad: &str, event: &Event) {
        let (topic, bytes) = match event {
            Event::Advice(a) => (Topic::Advice, serde_json::to_vec(a)),
            Event::Status(s) => (Topic::Status, serde_json::to_vec(s)),
            Event::Preview(p) => (Topic::Preview, serde_json::to_vec(p)),
            Event::Wind(w) => (Topic::Wind, serde_json::to_vec(w)),
        };
        let Ok(bytes) = bytes else { return };
        if let Some(c) = self.channel(Some(pad), topic) {
            c.log(&bytes);
        }
    }

    fn log_site_wind(&self, wind: &WindSample) {
        let Ok(bytes) = serde_json::to_vec(wind) else {
            return;
        };
        if let Some(c) = self.channel(None, Topic::Wind) {
            c.log(&bytes);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_types(v: &Value) {
        assert_ne!(v, &json!({}), "a field type without schema");
        if let Some(p) = v.get("properties").and_then(Value::as_object) {
            p.values().for_each(check_types);
        }
        if let Some(i) = v.get("items") {
            check_types(i);
        }
    }

    #[test]
    fn json_schemas_cover_every_field_and_match_the_json() {
        let advice = LaunchAdvice {
            reasons: vec!["x".into()],
            ..LaunchAdvice::default()
        };
        for (schema, value) in [
            (
                json_schema::<LaunchAdvice>(),
                serde_json::to_value(&advice).expect("json"),
            ),
            (
                json_schema::<WindSample>(),
                serde_json::to_value(WindSample::new(1.0, 2.0)).expect("json"),
            ),
            (
                json_schema::<NodeStatus>(),
                serde_json::to_value(NodeStatus {
                    wind_sources: vec![WindSourceStatus::default()],
                    ..NodeStatus::default()
                })
                .expect("json"),
            ),
            (
                json_schema::<TrajectoryPreview>(),
                serde_json::to_value(TrajectoryPreview {
                    samples: vec![TrajectorySample::default()],
                    ..TrajectoryPreview::default()
                })
                .expect("json"),
            ),
        ] {
            check_types(&schema);
            let props = schema["properties"].as_object().expect("properties");
            let obj = value.as_object().expect("object");
            assert_eq!(
                props.keys().collect::<Vec<_>>().len(),
                obj.len(),
                "{schema}"
            );
            for k in obj.keys() {
                assert!(props.contains_key(k), "{k} not in {}", schema["title"]);
            }
        }
        let w = json_schema::<WindSample>();
        assert_eq!(
            w["properties"]["gust_mps"]["type"],
            json!(["number", "null"])
        );
        assert_eq!(w["title"], "tipoff_msgs/msg/WindSample");
    }
}
