//! Finding motors: `tipoff motors --search K8 --class K --diameter 54 --manufacturer AeroTech`.

use tipoff_estimator::motor::{Catalog, Motor, impulse_class, manufacturer_matches};

/// What to look for; every criterion given must hold.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Filter {
    /// Part of the designation, an alias or the common name, any case (`K8`, `m1520`).
    pub text: Option<String>,
    /// Impulse class (`K`, `1/2A`), any case.
    pub class: Option<String>,
    /// Casing diameter, mm (within 0.5 mm: files write 54, 54.0 or 53.9).
    pub diameter_mm: Option<f64>,
    /// Manufacturer, matched tolerantly (`AT`, `CTI`, `Loki`).
    pub manufacturer: Option<String>,
}

/// The impulse class of a motor as it is named: the class of its common name (`K828` → `K`,
/// `1/2A3` → `1/2A`), else the class of its curve's total impulse.
pub fn motor_class(motor: &Motor) -> String {
    let name = &motor.common_name;
    for frac in ["1/8A", "1/4A", "1/2A"] {
        if name.starts_with(frac) {
            return frac.to_string();
        }
    }
    match name.chars().next() {
        Some(c)
            if c.is_ascii_uppercase() && name[1..].starts_with(|d: char| d.is_ascii_digit()) =>
        {
            c.to_string()
        }
        _ => impulse_class(motor.total_impulse_ns()),
    }
}

impl Filter {
    /// Whether `motor` meets every criterion.
    pub fn matches(&self, motor: &Motor) -> bool {
        let text_ok = self.text.as_deref().is_none_or(|t| {
            let t = t.trim().to_ascii_lowercase();
            std::iter::once(&motor.designation)
                .chain(std::iter::once(&motor.common_name))
                .chain(&motor.info.aliases)
                .any(|n| n.to_ascii_lowercase().contains(&t))
        });
        let class_ok = self
            .class
            .as_deref()
            .is_none_or(|c| motor_class(motor).eq_ignore_ascii_case(c.trim()));
        let diameter_ok = self
            .diameter_mm
            .is_none_or(|d| (motor.diameter_m * 1e3 - d).abs() <= 0.5);
        let maker_ok = self
            .manufacturer
            .as_deref()
            .is_none_or(|m| manufacturer_matches(m, &motor.manufacturer));
        text_ok && class_ok && diameter_ok && maker_ok
    }
}

/// The catalog's motors that meet `filter`, in catalog order.
pub fn search<'a>(catalog: &'a Catalog, filter: &Filter) -> Vec<&'a Motor> {
    catalog
        .motors()
        .iter()
        .filter(|m| filter.matches(m))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_criterion_narrows_the_bundled_catalog() {
        let c = Catalog::bundled();
        let names = |f: Filter| -> Vec<String> {
            search(&c, &f)
                .iter()
                .map(|m| format!("{} {}", m.manufacturer, m.designation))
                .collect()
        };
        let g80 = names(Filter {
            text: Some("g80".into()),
            ..Filter::default()
        });
        // The G80NBT and G80-SK by designation, the G78 file by its OpenRocket name G80T.
        assert_eq!(
            g80,
            [
                "AeroTech G80NBT",
                "Cesaroni Technology G80-SK",
                "AeroTech G78"
            ]
        );
        let cti = names(Filter {
            text: Some("G80".into()),
            manufacturer: Some("CTI".into()),
            ..Filter::default()
        });
        assert_eq!(cti, ["Cesaroni Technology G80-SK"]);
        // The bundled H motors: H128W 29 mm, H242T, H669N, H999N 38 mm (their headers).
        let h = names(Filter {
            class: Some("h".into()),
            diameter_mm: Some(38.0),
            ..Filter::default()
        });
        assert_eq!(h, ["AeroTech H242T", "AeroTech H669N", "AeroTech H999N"]);
        let half_a = names(Filter {
            class: Some("1/2A".into()),
            ..Filter::default()
        });
        assert_eq!(half_a, ["Estes Industries 1/2A3T"]);
        assert!(
            names(Filter {
                diameter_mm: Some(98.0),
                ..Filter::default()
            })
            .is_empty()
        );
    }
}
