//! The `.msg` files, `FIELDS`, the serde structs and the two encodings agree.

use super::*;
use serde::de::{IgnoredAny, MapAccess, Visitor};
use std::fmt;

/// Fields of a `.msg` text: `(name, type)` in order, comments, blank lines and constants skipped.
fn parse_msg(text: &str) -> Vec<(String, String)> {
    text.lines()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .filter(|l| !l.is_empty())
        .filter_map(|l| {
            let mut parts = l.split_whitespace();
            let ty = parts.next().expect("a type").to_string();
            let rest = parts.collect::<Vec<_>>().join(" ");
            // `type NAME=value` is a constant, not a field
            if rest.contains('=') {
                return None;
            }
            let name = rest
                .split_whitespace()
                .next()
                .unwrap_or_else(|| panic!("a name after {ty}"));
            Some((name.to_string(), ty))
        })
        .collect()
}

/// The top-level keys of a JSON object in the order they appear, with their JSON kinds.
fn json_keys(json: &str) -> Vec<(String, &'static str)> {
    struct Keys;
    impl<'de> Visitor<'de> for Keys {
        type Value = Vec<(String, &'static str)>;
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("an object")
        }
        fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
            let mut keys = Vec::new();
            while let Some(k) = map.next_key::<String>()? {
                let v: serde_json::Value = map.next_value()?;
                let kind = match v {
                    serde_json::Value::Null => "null",
                    serde_json::Value::Bool(_) => "bool",
                    serde_json::Value::Number(_) => "number",
                    serde_json::Value::String(_) => "string",
                    serde_json::Value::Array(_) => "array",
                    serde_json::Value::Object(_) => "object",
                };
                keys.push((k, kind));
            }
            let _ = IgnoredAny;
            Ok(keys)
        }
    }
    use serde::Deserializer as _;
    serde_json::Deserializer::from_str(json)
        .deserialize_map(Keys)
        .expect("a JSON object")
}

/// The JSON kinds a ROS type may take (an optional `T[<=1]` is `null` or the element's kind).
fn json_kinds(ros_type: &str) -> &'static [&'static str] {
    match ros_type {
        "float64" | "float32" | "uint8" | "uint32" | "uint64" | "int32" => &["number"],
        "bool" => &["bool"],
        "string" => &["string"],
        "float64[<=1]" => &["null", "number"],
        "string[<=1]" => &["null", "string"],
        t if t.ends_with(']') => &["array"],
        _ => &["object"],
    }
}

fn check<T: Message>(value: &T) {
    // .msg file == FIELDS
    let from_file = parse_msg(T::DEFINITION);
    let fields: Vec<(String, String)> = T::FIELDS
        .iter()
        .map(|(n, t)| (n.to_string(), t.to_string()))
        .collect();
    assert_eq!(
        from_file,
        fields,
        "{}: .msg file and FIELDS differ",
        T::NAME
    );
    // JSON keys in struct order == FIELDS, with kinds that fit the ROS types
    let json = serde_json::to_string(value).expect("serializes");
    let keys = json_keys(&json);
    let names: Vec<&str> = keys.iter().map(|(k, _)| k.as_str()).collect();
    let field_names: Vec<&str> = T::FIELDS.iter().map(|(n, _)| *n).collect();
    assert_eq!(
        names,
        field_names,
        "{}: struct field order differs from the .msg file",
        T::NAME
    );
    for ((k, kind), (_, ty)) in keys.iter().zip(T::FIELDS) {
        assert!(
            json_kinds(ty).contains(kind),
            "{}.{k}: JSON {kind} does not fit ROS type {ty}",
            T::NAME
        );
    }
    // both encodings round-trip, CDR with the CDR_LE header
    for enc in [Encoding::Json, Encoding::Cdr] {
        let bytes = enc.encode(value).expect("encodes");
        if enc == Encoding::Cdr {
            assert_eq!(bytes[..4], encoding::CDR_LE_HEADER, "{}", T::NAME);
        }
        let back: T = enc.decode(&bytes).expect("decodes");
        assert_eq!(
            format!("{back:?}"),
            format!("{value:?}"),
            "{} via {enc}",
            T::NAME
        );
    }
}

fn wind() -> WindSample {
    WindSample {
        stamp: Time { sec: 1, nanosec: 2 },
        speed_mps: 4.5,
        direction_from_deg: 270.0,
        gust_mps: Some(6.0),
        source: "a".into(),
    }
}

fn advice() -> LaunchAdvice {
    LaunchAdvice {
        stamp: Time {
            sec: 1_700_000_000,
            nanosec: 5,
        },
        site: "field".into(),
        pad: "pad1".into(),
        seq: 7,
        motor: "C6".into(),
        tilt_deg: 3.2,
        tilt_azimuth_deg: 90.0,
        go: false,
        reasons: vec!["wind data stale".into()],
        ..Default::default()
    }
}

fn preview() -> TrajectoryPreview {
    TrajectoryPreview {
        site: "field".into(),
        pad: "pad1".into(),
        summary: TrajectorySummary {
            apogee_m: 100.0,
            outcome: "apogee".into(),
            ..Default::default()
        },
        samples: vec![
            TrajectorySample {
                t_s: 0.1,
                y_m: 1.0,
                ..Default::default()
            };
            3
        ],
        ..Default::default()
    }
}

#[test]
fn msg_files_fields_and_serde_order_agree() {
    check(&wind());
    check(&WindSample {
        gust_mps: None,
        ..wind()
    });
    check(&MotorSelection::new("C6"));
    check(&MotorSelection {
        manufacturer: Some("Estes".into()),
        ..MotorSelection::new("C6")
    });
    check(&FlightCard::new("A. Flyer", "r.ork", vec![0x50, 0x4b, 3, 4]).with_motor("C6-5"));
    check(&FlightCard {
        motor_manufacturer: Some("Estes".into()),
        source: "range-safety".into(),
        ..FlightCard::new("F", "r.toml", b"name = 1".to_vec())
    });
    check(&advice());
    check(&preview());
    check(&preview().summary);
    check(&preview().samples[0]);
    check(&NodeStatus {
        site: "field".into(),
        pad: "pad1".into(),
        state: NodeState::Stale,
        ..Default::default()
    });
    check(&NodeStatus {
        site: "field".into(),
        pad: "pad1".into(),
        rocket: "Estes Alpha III".into(),
        card_id: "pub-1-2".into(),
        card_verdict: "refused".into(),
        card_error: "motor: D12 is 24 mm".into(),
        card_warning: "w".into(),
        ..Default::default()
    });
    check(&FlightCard::new("F", "r.toml", b"x".to_vec()).with_card_id("pub-1-2"));
    check(&NodeStatus {
        site: "field".into(),
        pad: "pad1".into(),
        wind_sources: vec![
            WindSourceStatus {
                source: "mast".into(),
                origin: "site".into(),
                in_use: true,
                samples: 40,
                rate_hz: 4.0,
                last_sample_age_s: 0.25,
                bad_checksum: 2,
                invalid: 1,
                ignored: 3,
            },
            WindSourceStatus {
                origin: "pad".into(),
                last_sample_age_s: -1.0,
                ..Default::default()
            },
        ],
        ..Default::default()
    });
    check(&WindSourceStatus {
        source: "pad-vane".into(),
        origin: "pad".into(),
        rate_hz: 10.0,
        ..Default::default()
    });
    check(&LaunchAdvice {
        wind_source: "mast".into(),
        wind_origin: "site".into(),
        ..advice()
    });
}

/// The pad's field and site limit in the status (issue 23): round trips in JSON and CDR, and
/// every bad shape refused naming the field.
#[test]
fn status_field_and_site_limit_checked() {
    let base = NodeStatus {
        site: "f".into(),
        pad: "p".into(),
        ..Default::default()
    };
    let circle = NodeStatus {
        field_radius_m: Some(300.0),
        site_wind_limit_mps: Some(8.94),
        ..base.clone()
    };
    let polygon = NodeStatus {
        field_polygon_east_m: vec![-100.0, 100.0, 0.0],
        field_polygon_north_m: vec![-50.0, -50.0, 200.0],
        ..base.clone()
    };
    for s in [&base, &circle, &polygon] {
        check(s);
        for enc in [Encoding::Json, Encoding::Cdr] {
            let back: NodeStatus = enc
                .decode_valid(&enc.encode(s).expect("encodes"))
                .expect("decodes");
            assert_eq!(&back, s, "{enc:?}");
        }
    }
    let bad = |s: NodeStatus, field: &str| {
        let e = s.validate().expect_err(field).to_string();
        assert!(e.starts_with(field), "{field}: {e}");
    };
    bad(
        NodeStatus {
            field_radius_m: Some(-1.0),
            ..base.clone()
        },
        "field_radius_m",
    );
    bad(
        NodeStatus {
            field_radius_m: Some(10.0),
            ..polygon.clone()
        },
        "field_polygon_east_m",
    );
    bad(
        NodeStatus {
            field_polygon_north_m: vec![1.0, 2.0],
            ..polygon.clone()
        },
        "field_polygon_north_m",
    );
    bad(
        NodeStatus {
            field_polygon_east_m: vec![1.0, 2.0],
            field_polygon_north_m: vec![1.0, 2.0],
            ..base.clone()
        },
        "field_polygon_east_m",
    );
    bad(
        NodeStatus {
            field_polygon_east_m: vec![1.0, f64::NAN, 3.0],
            ..polygon.clone()
        },
        "field_polygon_east_m",
    );
    bad(
        NodeStatus {
            site_wind_limit_mps: Some(0.0),
            ..base.clone()
        },
        "site_wind_limit_mps",
    );
}

#[test]
fn wind_sources_bounded_and_origins_checked() {
    let src = |origin: &str| WindSourceStatus {
        origin: origin.into(),
        ..Default::default()
    };
    let status = |n: usize, origin: &str| NodeStatus {
        site: "f".into(),
        pad: "p".into(),
        wind_sources: vec![src(origin); n],
        ..Default::default()
    };
    assert!(status(status::MAX_WIND_SOURCES, "site").validate().is_ok());
    let e = status(status::MAX_WIND_SOURCES + 1, "site")
        .validate()
        .expect_err("17 sources");
    assert!(
        e.to_string()
            .starts_with("wind_sources must hold at most 16"),
        "{e}"
    );
    let e = status(1, "mast").validate().expect_err("a bad origin");
    assert!(
        e.to_string().contains("origin must be \"pad\" or \"site\""),
        "{e}"
    );
    // CDR: a sequence longer than its bound is refused before decoding.
    let mut long = status(status::MAX_WIND_SOURCES, "pad");
    long.wind_sources.push(src("pad"));
    let bytes = Encoding::Cdr.encode(&long).expect("encodes");
    assert!(Encoding::Cdr.decode::<NodeStatus>(&bytes).is_err());
    let a = LaunchAdvice {
        wind_origin: "elsewhere".into(),
        ..advice()
    };
    assert!(
        a.validate()
            .expect_err("origin")
            .to_string()
            .starts_with("wind_origin")
    );
}

#[test]
fn cmakelists_lists_every_msg_file() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/ros2/tipoff_msgs");
    let cmake = std::fs::read_to_string(format!("{dir}/CMakeLists.txt")).expect("CMakeLists.txt");
    let mut n = 0;
    for entry in std::fs::read_dir(format!("{dir}/msg")).expect("msg dir") {
        let name = entry
            .expect("entry")
            .file_name()
            .into_string()
            .expect("utf-8");
        assert!(
            cmake.contains(&format!("\"msg/{name}\"")),
            "CMakeLists.txt misses msg/{name}"
        );
        n += 1;
    }
    assert_eq!(n, rihs::TIPOFF_DEFINITIONS.len());
}

#[test]
fn wind_cdr_bytes_match_ros2_layout() {
    let bytes = Encoding::Cdr.encode(&wind()).expect("encodes");
    #[rustfmt::skip]
    let expected: Vec<u8> = vec![
        0x00, 0x01, 0x00, 0x00,                          // CDR_LE encapsulation
        0x01, 0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00,  // stamp.sec, stamp.nanosec
        0, 0, 0, 0, 0, 0, 0x12, 0x40,                    // speed_mps 4.5
        0, 0, 0, 0, 0, 0xe0, 0x70, 0x40,                 // direction_from_deg 270
        0x01, 0x00, 0x00, 0x00, 0, 0, 0, 0,              // gust_mps: length 1, pad to 8
        0, 0, 0, 0, 0, 0, 0x18, 0x40,                    // 6.0
        0x02, 0x00, 0x00, 0x00, b'a', 0x00,              // source "a" with terminating NUL
    ];
    assert_eq!(bytes, expected);
}

#[test]
fn wind_json_minimal_accepted_unknown_field_refused() {
    let w: WindSample = Encoding::Json
        .decode_valid(br#"{"speed_mps": 3, "direction_from_deg": 90}"#)
        .expect("minimal sample");
    assert_eq!(
        (w.speed_mps, w.direction_from_deg, w.gust_mps, w.stamp),
        (3.0, 90.0, None, Time::ZERO)
    );
    let e = Encoding::Json
        .decode::<WindSample>(br#"{"speed": 3, "direction_from_deg": 90}"#)
        .expect_err("typo");
    assert!(e.to_string().contains("speed"), "{e}");
    let e = Encoding::Json
        .decode::<WindSample>(b"{\"speed_mps\": NaN, \"direction_from_deg\": 0}")
        .expect_err("NaN");
    assert!(
        e.to_string()
            .starts_with("cannot decode tipoff_msgs/msg/WindSample from application/json"),
        "{e}"
    );
    let m: MotorSelection = Encoding::Json
        .decode_valid(br#"{"motor": "C6"}"#)
        .expect("minimal motor");
    assert_eq!(m, MotorSelection::new("C6"));
}

#[test]
fn cdr_payload_without_header_is_a_decode_error() {
    let e = Encoding::Cdr
        .decode::<WindSample>(&[1, 2])
        .expect_err("short");
    assert!(e.to_string().contains("encapsulation header"), "{e}");
    let e = Encoding::Cdr
        .decode::<WindSample>(&[0x00, 0x01, 0x00, 0x00, 1])
        .expect_err("truncated");
    assert!(e.to_string().starts_with("cannot decode"), "{e}");
}

#[test]
fn validate_bad_fields_named_errors() {
    let cases: Vec<(WindSample, &str)> = vec![
        (
            WindSample::new(f64::NAN, 0.0),
            "speed_mps must be finite and >= 0, got NaN",
        ),
        (
            WindSample::new(-1.0, 0.0),
            "speed_mps must be finite and >= 0, got -1",
        ),
        (
            WindSample::new(80.0, 0.0),
            "speed_mps must be <= 75 m/s, got 80",
        ),
        (
            WindSample::new(1.0, 361.0),
            "direction_from_deg must be <= 360 deg, got 361",
        ),
        (
            WindSample::new(1.0, f64::INFINITY),
            "direction_from_deg must be finite and >= 0, got inf",
        ),
        (
            WindSample {
                gust_mps: Some(f64::NAN),
                ..WindSample::new(1.0, 0.0)
            },
            "gust_mps must be finite and >= 0, got NaN",
        ),
        (
            WindSample {
                stamp: Time {
                    sec: 0,
                    nanosec: 2_000_000_000,
                },
                ..WindSample::new(1.0, 0.0)
            },
            "stamp nanosec must be < 1000000000, got 2000000000",
        ),
    ];
    for (w, msg) in cases {
        assert_eq!(w.validate().expect_err(msg).to_string(), msg);
    }
    assert!(WindSample::new(0.0, 360.0).validate().is_ok());
    let m = MotorSelection {
        count: 0,
        ..MotorSelection::new("C6")
    };
    assert_eq!(
        m.validate().expect_err("count").to_string(),
        "count must be >= 1, got 0"
    );
    let m = MotorSelection::new(" ");
    assert_eq!(
        m.validate().expect_err("empty").to_string(),
        "motor must not be empty, got \" \""
    );
    let a = LaunchAdvice {
        tilt_deg: f64::NAN,
        ..advice()
    };
    assert_eq!(
        a.validate().expect_err("nan").to_string(),
        "tilt_deg must be finite, got NaN"
    );
    let a = LaunchAdvice {
        reasons: vec![],
        ..advice()
    };
    assert!(a.validate().is_err());
    assert!(advice().validate().is_ok());
}

#[test]
fn encoding_from_mime_accepts_schema_suffix() {
    assert_eq!(
        Encoding::from_mime("application/json").ok(),
        Some(Encoding::Json)
    );
    assert_eq!(
        Encoding::from_mime("application/cdr;tipoff_msgs/msg/WindSample").ok(),
        Some(Encoding::Cdr)
    );
    assert!(Encoding::from_mime("zenoh/bytes").is_err());
}

#[test]
fn encoding_from_payload_mime_falls_back_only_where_none_is_named() {
    for none in [
        "",
        "zenoh/bytes",
        "zenoh/string",
        "text/plain",
        "zenoh/bytes;anything",
    ] {
        assert_eq!(
            Encoding::from_payload_mime(none, Encoding::Cdr).ok(),
            Some(Encoding::Cdr),
            "{none:?}"
        );
    }
    assert_eq!(
        Encoding::from_payload_mime("application/json;tipoff_msgs/msg/WindSample", Encoding::Cdr)
            .ok(),
        Some(Encoding::Json)
    );
    assert!(Encoding::from_payload_mime("image/png", Encoding::Json).is_err());
}

#[test]
fn ros2_names() {
    assert_eq!(
        ros2::type_name::<LaunchAdvice>(),
        "tipoff_msgs/msg/LaunchAdvice"
    );
    assert_eq!(LaunchAdvice::TYPE_NAME, "tipoff_msgs/msg/LaunchAdvice");
    assert_eq!(
        ros2::dds_type_name::<LaunchAdvice>(),
        "tipoff_msgs::msg::dds_::LaunchAdvice_"
    );
    assert_eq!(
        ros2::dds_topic("pad1", Topic::Advice),
        "rt/tipoff/pad1/advice"
    );
    assert_eq!(ros2::topic("pad1", Topic::Wind), "/tipoff/pad1/wind");
    assert_eq!(ros2::Qos::of(Topic::Advice), ros2::Qos::advice());
}

#[test]
fn time_conversions() {
    let t = Time::from_secs_f64(12.25);
    assert_eq!(
        t,
        Time {
            sec: 12,
            nanosec: 250_000_000
        }
    );
    assert!((t.as_secs_f64() - 12.25).abs() < 1e-12);
    assert!(
        (t.seconds_since(Time {
            sec: 10,
            nanosec: 500_000_000
        }) - 1.75)
            .abs()
            < 1e-12
    );
    assert_eq!(Time::from_secs_f64(f64::NAN), Time::ZERO);
}

#[test]
fn node_state_as_string_in_both_encodings() {
    let s = NodeStatus {
        site: "f".into(),
        pad: "p".into(),
        state: NodeState::Error,
        ..Default::default()
    };
    let j = String::from_utf8(Encoding::Json.encode(&s).expect("json")).expect("utf8");
    assert!(j.contains(r#""state":"error""#), "{j}");
    let c = Encoding::Cdr.encode(&s).expect("cdr");
    assert!(c.windows(6).any(|w| w == b"error\0"));
    let bad = j.replace(r#""state":"error""#, r#""state":"bogus""#);
    assert!(Encoding::Json.decode::<NodeStatus>(bad.as_bytes()).is_err());
}

#[test]
fn json_floats_round_trip_to_the_same_bits() {
    // serde_json's default float parser may land one ulp off (2.5262 did); the workspace turns
    // on its float_roundtrip feature so a sample's values arrive as they were sent.
    for i in 0..5000 {
        let speed = 2.0 + f64::from(i) * 1e-4;
        let w = WindSample {
            gust_mps: Some(speed + 0.5),
            ..WindSample::new(speed, 270.0)
        };
        let back: WindSample = Encoding::Json
            .decode(&Encoding::Json.encode(&w).expect("json"))
            .expect("decodes");
        assert_eq!(
            back.gust_mps.map(f64::to_bits),
            w.gust_mps.map(f64::to_bits),
            "{:?}",
            w.gust_mps
        );
        assert_eq!(back.speed_mps.to_bits(), w.speed_mps.to_bits());
    }
}

#[test]
fn time_seconds_since_extremes_no_overflow() {
    // Found by the ecowitt fuzz target (an upload dated 9999 against a zero clock).
    let a = Time {
        sec: i32::MAX,
        nanosec: 0,
    };
    let b = Time {
        sec: i32::MIN,
        nanosec: 0,
    };
    assert_eq!(a.seconds_since(b), 4_294_967_295.0);
    assert_eq!(b.seconds_since(a), -4_294_967_295.0);
}

#[test]
fn status_card_verdict_is_accepted_refused_or_empty() {
    let s = |v: &str| NodeStatus {
        site: "f".into(),
        pad: "p".into(),
        card_verdict: v.into(),
        ..Default::default()
    };
    for ok in ["", "accepted", "refused"] {
        assert!(s(ok).validate().is_ok(), "{ok}");
    }
    assert_eq!(
        s("maybe").validate().expect_err("maybe").to_string(),
        "card_verdict must be \"accepted\", \"refused\" or empty, got \"maybe\""
    );
    // A status from before the card fields decodes, with them empty.
    let old = r#"{"stamp":{"sec":0,"nanosec":0},"site":"f","pad":"p","state":"ok","last_error":"",
        "last_error_stamp":{"sec":0,"nanosec":0},"uptime_s":1.0,"advice_age_s":-1.0,
        "wind_age_s":-1.0,"motor":"C6","wind_received":0,"motor_received":0,"bad_inputs":0,
        "estimate_errors":0,"advice_published":0,"preview_published":0,"heap_live_bytes":0,
        "rss_bytes":0}"#;
    let st: NodeStatus = Encoding::Json
        .decode_valid(old.as_bytes())
        .expect("old status");
    assert_eq!((st.card_id.as_str(), st.card_verdict.as_str()), ("", ""));
}
