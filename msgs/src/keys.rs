//! Key expressions of tipoff: the only place they are spelled.
//!
//! Every pad has six keys, `tipoff/<site>/<pad>/{wind,motor,rocket,advice,preview,status}`.
//! Inputs: `wind` ([`WindSample`](crate::WindSample)), `motor`
//! ([`MotorSelection`](crate::MotorSelection)), `rocket` ([`FlightCard`](crate::FlightCard)).
//! Outputs: `advice` ([`LaunchAdvice`](crate::LaunchAdvice), also a queryable), `preview`
//! ([`TrajectoryPreview`](crate::TrajectoryPreview), also a queryable), `status`
//! ([`NodeStatus`](crate::NodeStatus)). A dashboard for a whole site subscribes to
//! [`all_pads`]`(site, Topic::Advice)` = `tipoff/<site>/*/advice`.
//!
//! A site has one key of its own, [`site_wind`] = `tipoff/<site>/wind`: the field's anemometer,
//! for every pad (a pad's own `wind` key, when fresh, wins over it).

use std::fmt;

use crate::error::{Error, Result};

/// First chunk of every tipoff key.
pub const ROOT: &str = "tipoff";

/// The topics of one pad.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Topic {
    /// Wind samples in.
    Wind,
    /// Motor selections in.
    Motor,
    /// Flight cards (rocket, motor, flyer) in.
    Rocket,
    /// Launch advice out (and queryable).
    Advice,
    /// 3DOF trajectory preview out (and queryable).
    Preview,
    /// Node status out.
    Status,
}

impl Topic {
    /// All topics, inputs first.
    pub const ALL: [Topic; 6] = [
        Topic::Wind,
        Topic::Motor,
        Topic::Rocket,
        Topic::Advice,
        Topic::Preview,
        Topic::Status,
    ];

    /// The last chunk of the key, e.g. `"advice"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Topic::Wind => "wind",
            Topic::Motor => "motor",
            Topic::Rocket => "rocket",
            Topic::Advice => "advice",
            Topic::Preview => "preview",
            Topic::Status => "status",
        }
    }

    /// Parses `"wind"`, `"motor"`, `"rocket"`, `"advice"`, `"preview"` or `"status"`.
    pub fn parse(s: &str) -> Option<Topic> {
        Topic::ALL.into_iter().find(|t| t.as_str() == s)
    }
}

impl fmt::Display for Topic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Checks that `value` can be a site or pad name: it must be one chunk of a key expression and a
/// valid ROS 2 topic token, so `[A-Za-z][A-Za-z0-9_]*`.
pub fn validate_name(field: &'static str, value: &str) -> Result<()> {
    let mut chars = value.chars();
    match chars.next() {
        None => {
            return Err(Error::KeyChunk {
                field,
                value: value.into(),
                reason: "must not be empty",
            });
        }
        Some(c) if !c.is_ascii_alphabetic() => {
            return Err(Error::KeyChunk {
                field,
                value: value.into(),
                reason: "must start with a letter",
            });
        }
        Some(_) => {}
    }
    if chars.all(|c| c.is_ascii_alphanumeric() || c == '_') {
        Ok(())
    } else {
        Err(Error::KeyChunk {
            field,
            value: value.into(),
            reason: "may hold only ASCII letters, digits and '_'",
        })
    }
}

/// The key of one topic of one pad: `tipoff/<site>/<pad>/<topic>`.
pub fn key(site: &str, pad: &str, topic: Topic) -> String {
    format!("{ROOT}/{site}/{pad}/{topic}")
}

/// Last chunk of the site-wide wind key.
pub const SITE_WIND: &str = "wind";

/// The site-wide wind key `tipoff/<site>/wind`: samples of the field's anemometer, for every
/// pad of the site. Three chunks, so no pad key (four chunks) or `all_pads` pattern matches it.
pub fn site_wind(site: &str) -> String {
    format!("{ROOT}/{site}/{SITE_WIND}")
}

/// `Some(site)` when `key` is a site-wide wind key `tipoff/<site>/wind`.
pub fn parse_site_wind(key: &str) -> Option<&str> {
    let mut it = key.split('/');
    let (root, site, topic) = (it.next()?, it.next()?, it.next()?);
    (root == ROOT && topic == SITE_WIND && it.next().is_none()).then_some(site)
}

/// The key expression matching one topic of every pad of a site: `tipoff/<site>/*/<topic>`.
pub fn all_pads(site: &str, topic: Topic) -> String {
    format!("{ROOT}/{site}/*/{topic}")
}

/// The pad and topic of a concrete key `tipoff/<site>/<pad>/<topic>`, or `None` for any other key.
pub fn parse_key(key: &str) -> Option<(&str, &str, Topic)> {
    let mut it = key.split('/');
    let (root, site, pad, topic) = (it.next()?, it.next()?, it.next()?, it.next()?);
    if root != ROOT || it.next().is_some() {
        return None;
    }
    Some((site, pad, Topic::parse(topic)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_round_trips_through_parse_key() {
        for t in Topic::ALL {
            let k = key("field", "pad1", t);
            assert_eq!(parse_key(&k), Some(("field", "pad1", t)));
        }
        assert_eq!(
            key("field", "pad1", Topic::Advice),
            "tipoff/field/pad1/advice"
        );
        assert_eq!(all_pads("field", Topic::Advice), "tipoff/field/*/advice");
        assert_eq!(
            key("field", "pad1", Topic::Rocket),
            "tipoff/field/pad1/rocket"
        );
        assert_eq!(parse_key("tipoff/field/pad1/nope"), None);
        assert_eq!(parse_key("other/field/pad1/wind"), None);
        assert_eq!(parse_key("tipoff/field/pad1/wind/x"), None);
    }

    #[test]
    fn site_wind_key_is_no_pad_key() {
        let k = site_wind("field");
        assert_eq!(k, "tipoff/field/wind");
        assert_eq!(parse_key(&k), None);
        assert_eq!(parse_site_wind(&k), Some("field"));
        assert_eq!(parse_site_wind("tipoff/field/pad1/wind"), None);
        assert_eq!(parse_site_wind("tipoff/field/advice"), None);
    }

    #[test]
    fn validate_name_bad_chunks_named_errors() {
        assert!(validate_name("pad", "pad_1").is_ok());
        for bad in ["", "1pad", "pad/1", "pad*", "pad 1", "pad-1", "$pad"] {
            let e = validate_name("pad", bad).expect_err(bad);
            assert!(e.to_string().starts_with("pad "), "{e}");
        }
    }
}
