//! The whole thrustcurve.org set as OpenRocket mirrors it (`../shared/motors/thrustcurve.org`,
//! see `../shared/motors/SOURCES.md`): every file loaded or skipped with its reason, the counts
//! pinned, and the repairs checked against the files' own points and thrustcurve.org's figures.

use std::collections::BTreeSet;
use std::path::PathBuf;

use tipoff_motors::{Loaded, load, read_text};

fn folder() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/motors/thrustcurve.org")
}

fn loaded() -> Loaded {
    load(&[folder()]).expect("the folder reads")
}

/// The files whose curves hold a step inside the burn (two points at one time with different
/// thrusts, not at t = 0 nor at burnout), which the repair rule refuses. Listed from a reading
/// of the files independent of tipoff's readers (a script over the raw points; the G101's
/// `0.02 63.97` / `0.02 78.09`, the L1115's three points at 0.01 s, ...).
const REFUSED: [&str; 25] = [
    "G101_5f4294d20002e90000000419.eng",
    "G101_5f4294d20002e90000000419.rasp",
    "K1440_5f4294d20002e90000000591.rse",
    "K1620_5f4294d20002e9000000051d.rse",
    "L1115_5f4294d20002e9000000014b.eng",
    "L1115_5f4294d20002e9000000014b.rasp",
    "L800_5f4294d20002e9000000014a.eng",
    "L800_5f4294d20002e9000000014a.rasp",
    "O5100_5f4294d20002e900000002f8.eng",
    "O5100_5f4294d20002e900000002f8.rasp",
    "O5100_5f4294d20002e900000005a3.rse",
    "I160_5f4294d20002e900000003f8.rse",
    "L1000_5f4294d20002e9000000055f.rse",
    "J160_5f4294d20002e9000000050a.eng",
    "J160_5f4294d20002e9000000050a.rasp",
    "H124_5f4294d20002e90000000150.eng",
    "H124_5f4294d20002e90000000150.rasp",
    "I117_5f4294d20002e90000000154.eng",
    "I117_5f4294d20002e90000000154.rasp",
    "I147_5f4294d20002e90000000153.eng",
    "I147_5f4294d20002e90000000153.rasp",
    "J144_5f4294d20002e90000000155.eng",
    "J144_5f4294d20002e90000000155.rasp",
    "K347_5f4294d20002e9000000043b.eng",
    "K347_5f4294d20002e9000000043b.rasp",
];

fn file_name(path: &str) -> &str {
    path.rsplit(['/', '\\']).next().unwrap_or(path)
}

#[test]
fn every_file_is_loaded_or_skipped_with_its_reason() {
    let Loaded { catalog, report } = loaded();
    // SOURCES.md: 2 981 data files (1 035 .eng, 1 033 .rasp, 913 .rse), 1 155 motors.
    assert_eq!(report.files_found, 2981, "{}", report.summary());
    assert_eq!(
        report.metadata_files.len(),
        2,
        "{:?}",
        report.metadata_files
    );
    assert_eq!(
        report.files_loaded + report.skipped.len(),
        report.files_found,
        "{}",
        report.summary()
    );
    let skipped: BTreeSet<&str> = report.skipped.iter().map(|s| file_name(&s.file)).collect();
    let expected: BTreeSet<&str> = REFUSED.into_iter().collect();
    assert_eq!(skipped, expected, "{:#?}", report.skipped);
    for s in &report.skipped {
        assert!(s.line > 0, "{s}: names its line");
        assert!(
            s.reason.contains("with different thrusts inside the burn"),
            "{s}"
        );
    }
    // One entry per motor: of the metadata's 1 155 motors, 1 075 have a data file in the folder
    // (the motor ids of simfile_to_motor.json's entries for the 1 948 simfile ids on disk); the
    // refused files are the only ones of 5 (AeroTech G101T, RATT J160, CTI 2440K1620-P and
    // 29990O5100-P, Sky Ripper K347B): 1 070. The bundled files join their motors (the two
    // without a simfile id, Cesaroni_M1670.eng and Estes_A8.rse, by manufacturer and
    // designation). The issue's 1 100 counted the 80 motors without data.
    assert_eq!(catalog.len(), 1070, "{}", report.summary());
    let ids: BTreeSet<&str> = catalog
        .motors()
        .iter()
        .map(|m| {
            m.info
                .motor_id
                .as_deref()
                .expect("every motor has its record")
        })
        .collect();
    assert_eq!(ids.len(), 1070);
    assert_eq!(report.motors, catalog.len());
    // The summary line names the counts.
    let summary = report.summary();
    assert!(summary.contains("2981 motor files found"), "{summary}");
    assert!(summary.contains("25 skipped"), "{summary}");
}

/// The points of a file's first curve in file order, read without tipoff's readers: RASP lines
/// of two numbers, RockSim `t=` and `f=` attributes of `<eng-data>`.
fn raw_points(text: &str, rse: bool) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    if rse {
        let first = text.split("</engine>").next().unwrap_or("");
        for tag in first.split("<eng-data").skip(1) {
            let tag = tag.split('>').next().unwrap_or("");
            let attr = |name: &str| -> f64 {
                let i = tag.find(&format!(" {name}=")).expect("attribute") + name.len() + 2;
                let rest = &tag[i..];
                let q = rest.chars().next().expect("quote");
                rest[1..]
                    .split(q)
                    .next()
                    .expect("value")
                    .parse()
                    .expect("number")
            };
            out.push((attr("t"), attr("f")));
        }
    } else {
        let mut in_curve = false;
        for line in text.lines() {
            let content = line.split(';').next().unwrap_or("").trim();
            let tokens: Vec<&str> = content.split_whitespace().collect();
            let nums: Vec<f64> = tokens.iter().filter_map(|t| t.parse().ok()).collect();
            if tokens.len() == 2 && nums.len() == 2 {
                if in_curve {
                    out.push((nums[0], nums[1]));
                }
            } else if !content.is_empty() {
                if in_curve {
                    break;
                }
                in_curve = true;
            }
        }
    }
    out
}

/// Trapezoid integral of points in the order given, from an implicit (0, 0).
fn trapezoid(points: &[(f64, f64)]) -> f64 {
    let mut prev = (0.0, 0.0);
    let mut sum = 0.0;
    for &p in points {
        sum += 0.5 * (p.0 - prev.0) * (p.1 + prev.1);
        prev = p;
    }
    sum
}

#[test]
fn repaired_files_keep_their_impulse() {
    let Loaded { catalog, .. } = loaded();
    let meta: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(folder().join("motors_metadata.json")).expect("metadata"),
    )
    .expect("json");
    let mut repaired = 0;
    let mut near_thrustcurve = 0;
    for entry in walkdir::WalkDir::new(folder()).sort_by_file_name() {
        let entry = entry.expect("entry");
        let name = entry.file_name().to_string_lossy().into_owned();
        if !tipoff_estimator::motor::is_motor_file(&name) || REFUSED.contains(&name.as_str()) {
            continue;
        }
        let bytes = std::fs::read(entry.path()).expect("read");
        let text: String = bytes.iter().map(|&b| char::from(b)).collect();
        let (motors, repairs) = read_text(&text, &name).expect("loads");
        if repairs.is_empty() {
            continue;
        }
        repaired += 1;
        let ours = motors[0].total_impulse_ns();
        // The repair moves a point back in order, drops a duplicate, a zero-thrust start or a
        // zero-thrust burnout: each changes the integral of the file's own points by little.
        // Worst seen 0.13 % (a RockSim K828FJ); 1 % is the issue's bound.
        let raw = trapezoid(&raw_points(&text, name.ends_with(".rse")));
        assert!(
            (ours - raw).abs() <= 0.01 * raw,
            "{name}: ours {ours} N·s, its points in file order {raw}"
        );
        // And against thrustcurve.org's own figure: within 1 %, or the file's own points are off
        // by as much (user data differing from the certified motor, e.g. the user RockSim
        // G75 at +19 %: docs/validation.md), which the repair does not change.
        let motor = catalog.find_file(&name).expect("in the catalog");
        let id = motor.info.motor_id.as_deref().expect("metadata");
        let tc = meta["motors"][id]["totImpulseNs"]
            .as_f64()
            .expect("impulse");
        if (ours - tc).abs() <= 0.01 * tc {
            near_thrustcurve += 1;
        } else {
            assert!(
                ((ours - tc) - (raw - tc)).abs() <= 0.01 * tc,
                "{name}: ours {ours}, raw {raw}, thrustcurve.org {tc}"
            );
        }
    }
    // 101 repaired files (the same independent reading as REFUSED), 50 of them within 1 % of
    // thrustcurve.org's impulse.
    assert_eq!(repaired, 101);
    assert_eq!(near_thrustcurve, 50);
}

#[test]
fn the_motors_of_the_issue_resolve_by_the_names_flyers_use() {
    let Loaded { catalog, .. } = loaded();
    for (name, manufacturer, designation) in [
        ("AeroTech K828FJ-6", "AeroTech", "K828FJ"),
        ("K828FJ-6", "AeroTech", "K828FJ"),
        ("CTI 7579M1520-P", "Cesaroni Technology", "M1520-BS"),
        ("Loki G66-LR", "Loki Research", "G66LR"),
    ] {
        let m = catalog
            .find(name, None)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(m.manufacturer, manufacturer, "{name}");
        assert_eq!(
            m.designation, designation,
            "{name}: the header's designation"
        );
    }
    // The bundled motors stay as they were chosen.
    let c6 = catalog.find("C6", Some("Estes")).expect("C6");
    assert_eq!(file_name(&c6.source), "C6_69eb2379c7d63000021d8c29.eng");
}

#[test]
fn our_curves_against_thrustcurve_orgs_own_figures() {
    // For every motor (its chosen file), our total impulse and burn time against the metadata's
    // totImpulseNs and burnTimeS, within 2 %. The counts were found first by a script reading
    // the files and the JSON apart from tipoff (same choice of file: certification first, public
    // domain first, the bundled files first, then the folder in name order): 866 and 501 of
    // 1 070, the same file chosen for every motor. The metadata's figures are the
    // motor's (certification or catalogue) and its burn time is thrustcurve.org's own
    // definition, not the time of a file's last point: docs/validation.md.
    let Loaded { catalog, .. } = loaded();
    let within = |ours: f64, theirs: f64| (ours - theirs).abs() <= 0.02 * theirs;
    let (mut impulse, mut burn, mut both) = (0, 0, 0);
    for m in catalog.motors() {
        let tc_i = m.info.tc_total_impulse_ns.expect("impulse in the metadata");
        let tc_t = m.info.tc_burn_time_s.expect("burn time in the metadata");
        let i = within(m.total_impulse_ns(), tc_i);
        let t = within(m.burn_time_s(), tc_t);
        impulse += usize::from(i);
        burn += usize::from(t);
        both += usize::from(i && t);
    }
    assert_eq!(catalog.len(), 1070);
    assert_eq!((impulse, burn), (866, 501), "both {both}");
}
