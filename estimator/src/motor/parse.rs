//! Readers of the RASP `.eng` and RockSim `.rse` thrust-curve formats.
//!
//! Both return every motor of a file, or an [`Error::Parse`] naming the file, the 1-based line
//! and what is wrong with which value. They never panic on bad input.
//!
//! The `.rse` reader is a small tolerant scanner of XML tags and attributes written here rather
//! than an XML crate: the format uses only elements with quoted attributes, and the scanner
//! skips comments, processing instructions, text (including a stray `<` in a comment) and
//! unknown elements.

use super::repair::{RawPoint, Repairs, repair_points};
use super::{
    Motor, MotorInfo, ThrustCurve, canonical_manufacturer, common_name, propellant_of_manufacturer,
};
use crate::{Error, Result};

/// The motors of one file and the repairs made to their curves.
#[derive(Debug, Clone, PartialEq)]
pub struct ParsedFile {
    /// Every motor of the file, in file order.
    pub motors: Vec<Motor>,
    /// The points repaired (see [`super::repair`]).
    pub repairs: Repairs,
}

fn parse_error(file: &str, line: usize, message: impl Into<String>) -> Error {
    Error::Parse {
        file: file.to_string(),
        line,
        message: message.into(),
    }
}

/// Reads a motor file, choosing the format from the extension (`.eng` or `.rasp`: RASP;
/// `.rse`: RockSim; any case).
pub fn parse_file(text: &str, file_name: &str) -> Result<Vec<Motor>> {
    read_file(text, file_name).map(|p| p.motors)
}

/// [`parse_file`] with the count of the points repaired.
pub fn read_file(text: &str, file_name: &str) -> Result<ParsedFile> {
    let lower = file_name.to_ascii_lowercase();
    let mut repairs = Repairs::default();
    let motors = if lower.ends_with(".eng") || lower.ends_with(".rasp") {
        read_eng(text, file_name, &mut repairs)?
    } else if lower.ends_with(".rse") {
        read_rse(text, file_name, &mut repairs)?
    } else {
        return Err(parse_error(
            file_name,
            0,
            "unknown motor file type: expected a .eng or .rasp (RASP) or .rse (RockSim) file",
        ));
    };
    Ok(ParsedFile { motors, repairs })
}

/// Whether a file name is one [`read_file`] reads (`.eng`, `.rasp`, `.rse`, any case).
pub fn is_motor_file(file_name: &str) -> bool {
    let lower = file_name.to_ascii_lowercase();
    [".eng", ".rasp", ".rse"].iter().any(|e| lower.ends_with(e))
}

/// Header values common to both formats, in SI units.
struct Header {
    line: usize,
    designation: String,
    manufacturer: String,
    diameter_m: f64,
    length_m: f64,
    delays: String,
    propellant_mass_kg: f64,
    total_mass_kg: f64,
}

/// Builds and validates a motor after the repair of its points; errors are reported at the
/// header's line (a refused repeated time at its own line).
fn build_motor(
    file: &str,
    h: Header,
    points: Vec<RawPoint>,
    repairs: &mut Repairs,
) -> Result<Motor> {
    if points.is_empty() {
        return Err(parse_error(
            file,
            h.line,
            format!("motor '{}' has no thrust data points", h.designation),
        ));
    }
    let points = repair_points(points, repairs).map_err(|r| {
        parse_error(
            file,
            r.line,
            format!(
                "motor '{}': two points at {} s with different thrusts inside the burn (a repeated time is repaired only at t = 0 and at burnout)",
                h.designation, r.t_s
            ),
        )
    })?;
    let curve = ThrustCurve::new(points)
        .map_err(|e| parse_error(file, h.line, format!("motor '{}': {e}", h.designation)))?;
    let manufacturer = canonical_manufacturer(&h.manufacturer);
    let motor = Motor {
        common_name: common_name(&h.designation),
        propellant: propellant_of_manufacturer(&manufacturer),
        designation: h.designation,
        manufacturer,
        diameter_m: h.diameter_m,
        length_m: h.length_m,
        total_mass_kg: h.total_mass_kg,
        propellant_mass_kg: h.propellant_mass_kg,
        delays: h.delays,
        curve,
        source: file.to_string(),
        info: MotorInfo::default(),
    };
    motor
        .validate()
        .map_err(|e| parse_error(file, h.line, format!("motor '{}': {e}", motor.designation)))?;
    Ok(motor)
}

/// Parses a number field, naming it and the bad text on failure.
fn number(file: &str, line: usize, field: &str, text: &str) -> Result<f64> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(parse_error(
            file,
            line,
            format!("{field} must be a number, got '{text}'"),
        )),
    }
}

/// Parses a number that must be `> 0`.
fn positive(file: &str, line: usize, field: &str, text: &str) -> Result<f64> {
    let v = number(file, line, field, text)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(parse_error(
            file,
            line,
            format!("{field} must be > 0, got {v}"),
        ))
    }
}

/// Checks one data point: time and thrust not negative (their order is the repair's).
fn check_point(file: &str, line: usize, t: f64, f: f64) -> Result<()> {
    if t < 0.0 {
        return Err(parse_error(
            file,
            line,
            format!("time must be >= 0 s, got {t}"),
        ));
    }
    if f < 0.0 {
        return Err(parse_error(
            file,
            line,
            format!("thrust must be >= 0 N, got {f} at t = {t} s"),
        ));
    }
    Ok(())
}

/// Whether a token reads as a number (a data line rather than a header).
fn is_number(token: &str) -> bool {
    token.parse::<f64>().is_ok()
}

/// The RASP header fields, in order.
const ENG_HEADER: &str = "name diameter_mm length_mm delays propellant_kg total_kg manufacturer";

fn parse_eng_header(file: &str, line: usize, tokens: &[&str]) -> Result<Header> {
    if tokens.len() < 7 {
        return Err(parse_error(
            file,
            line,
            format!(
                "RASP header needs 7 fields ({ENG_HEADER}), got {}: '{}'",
                tokens.len(),
                tokens.join(" ")
            ),
        ));
    }
    if is_number(tokens[0]) {
        return Err(parse_error(
            file,
            line,
            format!(
                "expected a RASP header line ({ENG_HEADER}), got a line starting with the number '{}'",
                tokens[0]
            ),
        ));
    }
    let propellant_kg = positive(file, line, "propellant_kg", tokens[4])?;
    let total_kg = positive(file, line, "total_kg", tokens[5])?;
    if propellant_kg >= total_kg {
        return Err(parse_error(
            file,
            line,
            format!("propellant_kg {propellant_kg} must be less than total_kg {total_kg}"),
        ));
    }
    Ok(Header {
        line,
        designation: tokens[0].to_string(),
        diameter_m: positive(file, line, "diameter_mm", tokens[1])? / 1000.0,
        length_m: positive(file, line, "length_mm", tokens[2])? / 1000.0,
        // Dash-separated like every other source (`7,10,13` → `7-10-13`).
        delays: tokens[3].replace(',', "-"),
        propellant_mass_kg: propellant_kg,
        total_mass_kg: total_kg,
        manufacturer: tokens[6..].join(" "),
    })
}

/// Parses a RASP `.eng` file: `;` starts a comment (whole line or trailing), a header line
/// `name diameter_mm length_mm delays propellant_kg total_kg manufacturer`, then `t_s thrust_n`
/// lines, ended by a point with zero thrust after `t = 0` or by the end of the file. Several
/// motors may follow one another. The implicit `(0, 0)` start is added when absent; repeated
/// and backward times are repaired (see [`super::repair`]).
pub fn parse_eng(text: &str, file_name: &str) -> Result<Vec<Motor>> {
    read_eng(text, file_name, &mut Repairs::default())
}

fn read_eng(text: &str, file_name: &str, repairs: &mut Repairs) -> Result<Vec<Motor>> {
    let mut motors = Vec::new();
    let mut current: Option<(Header, Vec<RawPoint>)> = None;
    // Line at which the last motor was closed by a zero-thrust point, for a clearer error.
    let mut closed_at: Option<usize> = None;
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let content = raw.split(';').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let tokens: Vec<&str> = content.split_whitespace().collect();
        match current.take() {
            None => {
                if tokens.len() == 2 && tokens.iter().all(|t| is_number(t)) {
                    let message = match closed_at {
                        Some(at) => format!(
                            "data line '{content}' after the curve ended with zero thrust at line {at} (RASP ends a curve at its first zero thrust)"
                        ),
                        None => format!(
                            "data line '{content}' before any RASP header line ({ENG_HEADER})"
                        ),
                    };
                    return Err(parse_error(file_name, line, message));
                }
                current = Some((parse_eng_header(file_name, line, &tokens)?, Vec::new()));
            }
            Some((header, mut points)) => {
                if tokens.len() >= 7 && !is_number(tokens[0]) {
                    // A new header without a zero-thrust point closing the previous curve.
                    motors.push(build_motor(file_name, header, points, repairs)?);
                    current = Some((parse_eng_header(file_name, line, &tokens)?, Vec::new()));
                    continue;
                }
                if tokens.len() != 2 {
                    return Err(parse_error(
                        file_name,
                        line,
                        format!(
                            "expected a data line 't_s thrust_n' (2 numbers), got {} fields: '{content}'",
                            tokens.len()
                        ),
                    ));
                }
                let t = number(file_name, line, "time", tokens[0])?;
                let f = number(file_name, line, "thrust", tokens[1])?;
                check_point(file_name, line, t, f)?;
                points.push(RawPoint {
                    t_s: t,
                    thrust_n: f,
                    line,
                });
                if f == 0.0 && t > 0.0 {
                    motors.push(build_motor(file_name, header, points, repairs)?);
                    closed_at = Some(line);
                } else {
                    current = Some((header, points));
                }
            }
        }
    }
    if let Some((header, points)) = current {
        motors.push(build_motor(file_name, header, points, repairs)?);
    }
    if motors.is_empty() {
        return Err(parse_error(
            file_name,
            0,
            format!("no motor found: expected a RASP header line ({ENG_HEADER})"),
        ));
    }
    Ok(motors)
}

/// One XML start, end or empty-element tag.
struct Tag<'a> {
    /// Element name, e.g. `engine`, `eng-data`.
    name: &'a str,
    /// `</name>`.
    closing: bool,
    attributes: Vec<(&'a str, String)>,
    /// 1-based line of the `<`.
    line: usize,
}

impl Tag<'_> {
    /// An attribute by name, ignoring case (`Type` and `type` are both seen in the wild).
    fn get(&self, name: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| k.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.as_str())
    }
}

/// A forward-only scanner of tags, counting lines.
struct Scanner<'a> {
    text: &'a str,
    pos: usize,
    line: usize,
    file: &'a str,
}

fn unescape(value: &str) -> String {
    if !value.contains('&') {
        return value.to_string();
    }
    value
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

impl<'a> Scanner<'a> {
    fn advance_to(&mut self, new_pos: usize) {
        self.line += self.text[self.pos..new_pos]
            .bytes()
            .filter(|&b| b == b'\n')
            .count();
        self.pos = new_pos;
    }

    /// Skips past `end` (used for comments and the like); false when `end` never comes.
    fn skip_past(&mut self, end: &str) -> bool {
        match self.text[self.pos..].find(end) {
            Some(i) => {
                self.advance_to(self.pos + i + end.len());
                true
            }
            None => {
                self.advance_to(self.text.len());
                false
            }
        }
    }

    fn skip_whitespace(&mut self) {
        let rest = &self.text[self.pos..];
        let n = rest.len() - rest.trim_start().len();
        self.advance_to(self.pos + n);
    }

    /// The next tag, `None` at the end of the text.
    fn next_tag(&mut self) -> Result<Option<Tag<'a>>> {
        loop {
            let Some(i) = self.text[self.pos..].find('<') else {
                self.advance_to(self.text.len());
                return Ok(None);
            };
            self.advance_to(self.pos + i);
            let rest = &self.text[self.pos..];
            let start_line = self.line;
            if rest.starts_with("<!--") {
                if !self.skip_past("-->") {
                    return Err(parse_error(
                        self.file,
                        start_line,
                        "comment '<!--' is never closed",
                    ));
                }
                continue;
            }
            if rest.starts_with("<?") || rest.starts_with("<!") {
                self.skip_past(">");
                continue;
            }
            let after = &rest[1..];
            let closing = after.starts_with('/');
            let name_start = self.pos + 1 + usize::from(closing);
            let name_len = self.text[name_start..]
                .find(|c: char| {
                    !(c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == ':' || c == '.')
                })
                .unwrap_or(self.text.len() - name_start);
            if name_len == 0
                || !self.text[name_start..].starts_with(|c: char| c.is_ascii_alphabetic())
            {
                // Not a tag (a stray '<' in text): move on.
                self.advance_to(self.pos + 1);
                continue;
            }
            let name = &self.text[name_start..name_start + name_len];
            self.advance_to(name_start + name_len);
            let mut attributes = Vec::new();
            loop {
                self.skip_whitespace();
                let rest = &self.text[self.pos..];
                if rest.is_empty() {
                    return Err(parse_error(
                        self.file,
                        start_line,
                        format!("tag <{name}> is never closed with '>'"),
                    ));
                }
                if rest.starts_with("/>") {
                    self.advance_to(self.pos + 2);
                    break;
                }
                if rest.starts_with('>') {
                    self.advance_to(self.pos + 1);
                    break;
                }
                let key_len = rest
                    .find(|c: char| c == '=' || c == '>' || c == '/' || c.is_whitespace())
                    .unwrap_or(rest.len());
                if key_len == 0 {
                    return Err(parse_error(
                        self.file,
                        self.line,
                        format!(
                            "unexpected '{}' in tag <{name}>",
                            rest.chars().next().unwrap_or(' ')
                        ),
                    ));
                }
                let key = &self.text[self.pos..self.pos + key_len];
                self.advance_to(self.pos + key_len);
                self.skip_whitespace();
                if !self.text[self.pos..].starts_with('=') {
                    return Err(parse_error(
                        self.file,
                        self.line,
                        format!("attribute '{key}' of <{name}> has no '=value'"),
                    ));
                }
                self.advance_to(self.pos + 1);
                self.skip_whitespace();
                let rest = &self.text[self.pos..];
                let Some(quote) = rest.chars().next().filter(|&c| c == '"' || c == '\'') else {
                    return Err(parse_error(
                        self.file,
                        self.line,
                        format!("attribute '{key}' of <{name}> has an unquoted value"),
                    ));
                };
                let Some(end) = rest[1..].find(quote) else {
                    return Err(parse_error(
                        self.file,
                        self.line,
                        format!("attribute '{key}' of <{name}> has an unterminated value"),
                    ));
                };
                let value = unescape(&rest[1..1 + end]);
                self.advance_to(self.pos + end + 2);
                attributes.push((key, value));
            }
            return Ok(Some(Tag {
                name,
                closing,
                attributes,
                line: start_line,
            }));
        }
    }
}

fn required<'t>(file: &str, tag: &'t Tag<'_>, attribute: &str, what: &str) -> Result<&'t str> {
    tag.get(attribute).ok_or_else(|| {
        parse_error(
            file,
            tag.line,
            format!("<{}{what}> lacks the attribute '{attribute}'", tag.name),
        )
    })
}

fn rse_header(file: &str, tag: &Tag<'_>) -> Result<Header> {
    let code = required(file, tag, "code", "")?.trim().to_string();
    if code.is_empty() {
        return Err(parse_error(file, tag.line, "<engine> has an empty 'code'"));
    }
    let what = format!(" code=\"{code}\"");
    let num = |attribute: &str| -> Result<f64> {
        let text = required(file, tag, attribute, &what)?;
        positive(
            file,
            tag.line,
            &format!("<engine{what}> attribute '{attribute}'"),
            text,
        )
    };
    let propellant_g = num("propWt")?;
    let total_g = num("initWt")?;
    if propellant_g >= total_g {
        return Err(parse_error(
            file,
            tag.line,
            format!("<engine{what}> propWt {propellant_g} g must be less than initWt {total_g} g"),
        ));
    }
    Ok(Header {
        line: tag.line,
        manufacturer: required(file, tag, "mfg", &what)?.to_string(),
        diameter_m: num("dia")? / 1000.0,
        length_m: num("len")? / 1000.0,
        delays: tag
            .get("delays")
            .unwrap_or("")
            .replace(',', "-")
            .replace(' ', ""),
        propellant_mass_kg: propellant_g / 1000.0,
        total_mass_kg: total_g / 1000.0,
        designation: code,
    })
}

/// Parses a RockSim `.rse` file: `<engine code= mfg= dia= len= initWt= propWt= delays= ...>`
/// elements (dimensions in mm, masses in g) with `<eng-data t= f= .../>` points. The `m` and
/// `cg` columns are not used: propellant burns in proportion to impulse. Trailing zero-thrust
/// points after the first one are dropped so the burn time is where thrust ends; repeated and
/// backward times are repaired (see [`super::repair`]).
pub fn parse_rse(text: &str, file_name: &str) -> Result<Vec<Motor>> {
    read_rse(text, file_name, &mut Repairs::default())
}

fn read_rse(text: &str, file_name: &str, repairs: &mut Repairs) -> Result<Vec<Motor>> {
    let mut scanner = Scanner {
        text,
        pos: 0,
        line: 1,
        file: file_name,
    };
    let mut motors = Vec::new();
    let mut current: Option<(Header, Vec<RawPoint>)> = None;
    while let Some(tag) = scanner.next_tag()? {
        let name = tag.name.to_ascii_lowercase();
        match (name.as_str(), tag.closing) {
            ("engine", false) => {
                if let Some((h, _)) = &current {
                    return Err(parse_error(
                        file_name,
                        tag.line,
                        format!(
                            "<engine> inside <engine code=\"{}\"> of line {} (missing </engine>)",
                            h.designation, h.line
                        ),
                    ));
                }
                current = Some((rse_header(file_name, &tag)?, Vec::new()));
            }
            ("eng-data", false) => {
                let Some((header, points)) = current.as_mut() else {
                    return Err(parse_error(
                        file_name,
                        tag.line,
                        "<eng-data> outside an <engine> element",
                    ));
                };
                let what = format!(" of engine '{}'", header.designation);
                let t = number(
                    file_name,
                    tag.line,
                    &format!("<eng-data> t{what}"),
                    required(file_name, &tag, "t", &what)?,
                )?;
                let f = number(
                    file_name,
                    tag.line,
                    &format!("<eng-data> f{what}"),
                    required(file_name, &tag, "f", &what)?,
                )?;
                check_point(file_name, tag.line, t, f)?;
                points.push(RawPoint {
                    t_s: t,
                    thrust_n: f,
                    line: tag.line,
                });
            }
            ("engine", true) => {
                let Some((header, mut points)) = current.take() else {
                    return Err(parse_error(
                        file_name,
                        tag.line,
                        "</engine> without an <engine>",
                    ));
                };
                while points.len() >= 2
                    && points[points.len() - 1].thrust_n == 0.0
                    && points[points.len() - 2].thrust_n == 0.0
                {
                    points.pop();
                }
                motors.push(build_motor(file_name, header, points, repairs)?);
            }
            _ => {}
        }
    }
    if let Some((h, _)) = current {
        return Err(parse_error(
            file_name,
            h.line,
            format!(
                "<engine code=\"{}\"> is never closed (missing </engine>)",
                h.designation
            ),
        ));
    }
    if motors.is_empty() {
        return Err(parse_error(file_name, 0, "no <engine> element found"));
    }
    Ok(motors)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motor::PropellantKind;

    const ENG: &str = "; a comment\n;\nX7 18 70 3-5 0.0033 0.0163 Estes ; trailing comment\n0.1 5.0\n0.2 8\n0.5 0\n";

    fn parse_err(result: Result<Vec<Motor>>) -> (usize, String) {
        match result {
            Err(Error::Parse { line, message, .. }) => (line, message),
            other => panic!("expected a parse error, got {other:?}"),
        }
    }

    #[test]
    fn eng_good_snippet() {
        let motors = parse_eng(ENG, "x.eng").expect("parses");
        assert_eq!(motors.len(), 1);
        let m = &motors[0];
        assert_eq!(m.designation, "X7");
        assert_eq!(m.common_name, "X7");
        assert_eq!(m.manufacturer, "Estes Industries");
        assert_eq!(m.propellant, PropellantKind::BlackPowder);
        assert_eq!(m.delays, "3-5");
        assert!((m.diameter_m - 0.018).abs() < 1e-15 && (m.length_m - 0.070).abs() < 1e-15);
        assert!(
            (m.total_mass_kg - 0.0163).abs() < 1e-15
                && (m.propellant_mass_kg - 0.0033).abs() < 1e-15
        );
        assert_eq!(
            m.curve.points(),
            &[(0.0, 0.0), (0.1, 5.0), (0.2, 8.0), (0.5, 0.0)]
        );
        assert_eq!(m.source, "x.eng");
        assert!((m.total_impulse_ns() - (0.25 + 0.65 + 1.2)).abs() < 1e-12);
    }

    #[test]
    fn eng_several_motors_crlf_and_explicit_zero_start() {
        let text = "A1 18 70 0 0.002 0.01 AT\r\n0 0\r\n0.1 2\r\n0.2 0\r\nB2 18 70 0 0.002 0.01 CTI\r\n0.0 3\r\n0.3 3\r\n";
        let motors = parse_eng(text, "two.eng").expect("parses");
        assert_eq!(motors.len(), 2);
        assert_eq!(
            motors[0].curve.points().len(),
            3,
            "explicit (0,0) kept once"
        );
        assert_eq!(motors[1].manufacturer, "Cesaroni Technology");
        assert_eq!(motors[1].propellant, PropellantKind::Composite);
        assert_eq!(motors[1].burn_time_s(), 0.3, "EOF ends the last curve");
        // A header right after data also closes the previous curve.
        let text =
            "A1 18 70 0 0.002 0.01 AT\n0.1 2\n0.2 1\nB2 18 70 0 0.002 0.01 AT\n0.1 3\n0.3 0\n";
        assert_eq!(parse_eng(text, "t.eng").expect("parses").len(), 2);
    }

    #[test]
    fn eng_broken_snippets_name_line_and_value() {
        let cases: [(&str, usize, &str); 10] = [
            ("X7 18 70 3-5 0.0033 Estes\n0.1 5\n", 1, "needs 7 fields"),
            (
                "X7 abc 70 3-5 0.0033 0.0163 Estes\n0.1 5\n",
                1,
                "diameter_mm must be a number, got 'abc'",
            ),
            (
                "X7 18 -70 3-5 0.0033 0.0163 Estes\n0.1 5\n",
                1,
                "length_mm must be > 0, got -70",
            ),
            (
                "X7 18 70 3-5 0.02 0.0163 Estes\n0.1 5\n",
                1,
                "propellant_kg 0.02 must be less than total_kg 0.0163",
            ),
            (
                ";c\nX7 18 70 3-5 0.0033 0.0163 Estes\n0.1 5\n0.2 -3\n",
                4,
                "thrust must be >= 0 N, got -3",
            ),
            (
                "X7 18 70 3-5 0.0033 0.0163 Estes\n0.1 5\n0.2 5\n0.2 3\n0.3 1\n",
                4,
                "two points at 0.2 s with different thrusts inside the burn",
            ),
            (
                "X7 18 70 3-5 0.0033 0.0163 Estes\n0.1 five\n",
                2,
                "thrust must be a number, got 'five'",
            ),
            (
                "X7 18 70 3-5 0.0033 0.0163 Estes\n0.1 5 7\n",
                2,
                "expected a data line",
            ),
            ("0.1 5\n", 1, "before any RASP header"),
            (
                "X7 18 70 3-5 0.0033 0.0163 Estes\n0.1 5\n0.2 0\n0.3 4\n",
                4,
                "after the curve ended with zero thrust at line 3",
            ),
        ];
        for (text, line, needle) in cases {
            let (got_line, message) = parse_err(parse_eng(text, "bad.eng"));
            assert_eq!(got_line, line, "{text:?}: {message}");
            assert!(
                message.contains(needle),
                "{text:?}: {message:?} lacks {needle:?}"
            );
        }
        let (line, message) = parse_err(parse_eng("; only comments\n\n", "empty.eng"));
        assert_eq!(line, 0);
        assert!(message.contains("no motor found"), "{message}");
        let (line, message) = parse_err(parse_eng(
            "X7 18 70 3-5 0.0033 0.0163 Estes\n",
            "nodata.eng",
        ));
        assert_eq!(line, 1);
        assert!(message.contains("no thrust data"), "{message}");
        let err = parse_eng("X7 18 70 3-5 0.0033 0.0163 Estes\n0.1 0\n", "zero.eng")
            .expect_err("zero impulse");
        assert!(
            err.to_string().starts_with("zero.eng:1: motor 'X7'"),
            "{err}"
        );
    }

    const RSE: &str = r#"<engine-database>
 <engine-list>
<engine code="K5W" mfg="AT" dia="29." len="124." initWt="121.4" propWt="36.6" delays="5,8" Type="reloadable">
  <comments>thrust < 10 N at the end; "quotes" & such</comments>
  <data>
    <eng-data t="0." f="0." m="36.6" cg="62."/>
    <eng-data t="0.1" f="50." m="30" cg="62."/>
    <!-- a comment <eng-data t="0.15" f="999"/> -->
    <eng-data t='0.5' f='40.' m="5" cg="62."/>
    <eng-data t="0.6" f="0." m="0" cg="62."/>
    <eng-data t="0.7" f="0." m="0" cg="62."/>
  </data>
</engine>
 </engine-list>
</engine-database>"#;

    #[test]
    fn rse_good_snippet() {
        let motors = parse_rse(RSE, "q.rse").expect("parses");
        assert_eq!(motors.len(), 1);
        let m = &motors[0];
        assert_eq!(m.designation, "K5W");
        assert_eq!(m.common_name, "K5");
        assert_eq!(m.manufacturer, "AeroTech");
        assert_eq!(m.delays, "5-8");
        assert!(
            (m.total_mass_kg - 0.1214).abs() < 1e-15
                && (m.propellant_mass_kg - 0.0366).abs() < 1e-15
        );
        assert!((m.diameter_m - 0.029).abs() < 1e-15 && (m.length_m - 0.124).abs() < 1e-15);
        assert_eq!(
            m.curve.points(),
            &[(0.0, 0.0), (0.1, 50.0), (0.5, 40.0), (0.6, 0.0)],
            "comment skipped, trailing zero dropped"
        );
        assert_eq!(m.burn_time_s(), 0.6);
    }

    #[test]
    fn rse_broken_snippets_name_line_and_value() {
        let good = RSE;
        let cases: [(String, usize, &str); 9] = [
            (
                good.replace(r#"dia="29.""#, r#"dia="2x9""#),
                3,
                "attribute 'dia' must be a number, got '2x9'",
            ),
            (
                good.replace(r#"propWt="36.6""#, ""),
                3,
                "lacks the attribute 'propWt'",
            ),
            (
                good.replace(r#"propWt="36.6""#, r#"propWt="200""#),
                3,
                "propWt 200 g must be less than initWt 121.4 g",
            ),
            (
                good.replace(r#"t='0.5'"#, r#"t='0.1'"#),
                9,
                "two points at 0.1 s with different thrusts inside the burn",
            ),
            (
                good.replace(r#"f="50.""#, r#"f="-5""#),
                7,
                "thrust must be >= 0 N, got -5",
            ),
            (
                good.replace(r#"f="50.""#, r#"f="fifty""#),
                7,
                "<eng-data> f of engine 'K5W' must be a number, got 'fifty'",
            ),
            (
                good.replace("</engine>", ""),
                3,
                "never closed (missing </engine>)",
            ),
            (
                "<engine code=\"X\" len=\"12".to_string(),
                1,
                "unterminated value",
            ),
            (
                good.replace(r#"<engine code"#, r#"<engineX code"#),
                6,
                "<eng-data> outside an <engine>",
            ),
        ];
        for (text, line, needle) in cases {
            let (got_line, message) = parse_err(parse_rse(&text, "bad.rse"));
            assert_eq!(got_line, line, "{needle}: {message}");
            assert!(message.contains(needle), "{message:?} lacks {needle:?}");
        }
        let (line, message) =
            parse_err(parse_rse("<engine-database></engine-database>", "none.rse"));
        assert_eq!(line, 0);
        assert!(message.contains("no <engine>"), "{message}");
        let (_, message) = parse_err(parse_rse("", "empty.rse"));
        assert!(message.contains("no <engine>"), "{message}");
    }

    #[test]
    fn real_files_repeated_and_backward_times_are_repaired_and_counted() {
        // A backward point (0.2 after 0.3), two points at t = 0, and a zero-thrust point at the
        // burnout time after the last thrust, with CRLF: as thrustcurve.org's files carry them.
        let text = "X7 18 70 3-5 0.0033 0.0163 Estes\r\n0 0\r\n0 4\r\n0.1 5\r\n0.3 6\r\n0.2 5.5\r\n0.4 2\r\n0.4 0\r\n";
        let parsed = read_file(text, "r.eng").expect("repaired");
        assert_eq!(
            parsed.motors[0].curve.points(),
            &[(0.0, 4.0), (0.1, 5.0), (0.2, 5.5), (0.3, 6.0), (0.4, 2.0)]
        );
        assert_eq!(
            parsed.repairs,
            Repairs {
                reordered: 1,
                duplicates: 0,
                zero_time: 1,
                final_zero: 1
            }
        );
        // The same in RockSim, and a .rasp file is RASP.
        let rse = RSE.replace(r#"t="0.6" f="0.""#, r#"t="0.5" f="0.""#);
        let parsed = read_file(&rse, "r.rse").expect("repaired");
        assert_eq!(parsed.repairs.final_zero, 1, "{:?}", parsed.motors[0].curve);
        assert_eq!(parsed.motors[0].burn_time_s(), 0.5);
        assert_eq!(parse_file(ENG, "x.rasp").expect("rasp").len(), 1);
        assert!(is_motor_file("A/B/K828_x.RASP") && !is_motor_file("notes.txt"));
    }

    #[test]
    fn parse_file_dispatches_on_extension() {
        assert_eq!(parse_file(ENG, "X.ENG").expect("eng").len(), 1);
        assert_eq!(parse_file(RSE, "q.Rse").expect("rse").len(), 1);
        let (line, message) = parse_err(parse_file(ENG, "notes.txt"));
        assert_eq!(line, 0);
        assert!(message.contains("unknown motor file type"), "{message}");
    }

    #[test]
    fn garbage_never_panics() {
        let samples = [
            "<",
            "<<>>",
            "<engine",
            "<engine code=",
            "<engine code=\"x",
            "<engine code=\"x\"",
            "</engine>",
            "<eng-data t=\"1\"/>",
            "\u{feff}X 1 1 1 1 2 E\n1 1",
            "X 1 1 1 0.5 1 E\n1e400 1",
            "X 1 1 1 0.5 1 E\nNaN 1",
            "é;ü\n",
            "X 1 1 1 1 2 E\n-0 0\n",
        ];
        for s in samples {
            let _ = parse_eng(s, "g.eng");
            let _ = parse_rse(s, "g.rse");
        }
        // Truncations of real files: every prefix parses or errors, never panics.
        for cut in (0..RSE.len()).step_by(7) {
            if RSE.is_char_boundary(cut) {
                let _ = parse_rse(&RSE[..cut], "cut.rse");
            }
        }
        for cut in 0..ENG.len() {
            let _ = parse_eng(&ENG[..cut], "cut.eng");
        }
    }
}
