//! The design-procedure CLI as a user runs it: the `tipoff` binary as its own process, its
//! `--json` contracts and its errors on bad input (non-zero exit, the flag or field and the
//! value named, never a panic).

use serde_json::Value;

use crate::common::{repo as root, run_tipoff as tipoff, scratch, tipoff_ok};

const VALIDATION: &str = "config/rockets/report-validation.toml";

fn json(args: &[&str]) -> Value {
    serde_json::from_slice(&tipoff_ok(args).stdout).expect("stdout is one JSON value")
}

/// Runs a command that must fail and returns its stderr.
fn fails(args: &[&str]) -> String {
    let out = tipoff(args);
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!out.status.success(), "{args:?} should fail");
    assert_ne!(out.status.code(), Some(101), "{args:?} panicked: {stderr}");
    assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
    stderr
}

#[test]
fn stability_json_has_the_contract_fields() {
    let v = json(&["stability", "--rocket", VALIDATION, "--json"]);
    for key in [
        "cna_per_rad",
        "cp_m",
        "cg_m",
        "static_margin_cal",
        "zs_m",
        "alpha_crit_deg",
        "dmc",
        "components",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    let margin = v["static_margin_cal"].as_f64().expect("number");
    assert!((margin - 0.361).abs() < 0.005, "margin {margin}");
    assert!(v["zs_m"].as_f64().expect("number") < 0.0);
    let components = v["components"].as_array().expect("array");
    assert_eq!(components.len(), 2);
    for c in components {
        assert!(c["name"].is_string() && c["cna_per_rad"].is_number() && c["cp_m"].is_number());
    }
}

#[test]
fn stability_with_a_catalog_motor_recomputes_the_cg() {
    let reference = json(&["stability", "--rocket", VALIDATION, "--json"]);
    // The catalog ½A3T weighs and measures what the reference motor does: same CG.
    let same = json(&[
        "stability",
        "--rocket",
        VALIDATION,
        "--motor",
        "1/2A3T",
        "--json",
    ]);
    let (a, b) = (reference["cg_m"].as_f64(), same["cg_m"].as_f64());
    assert!((a.expect("cg") - b.expect("cg")).abs() < 1e-9);
    // An A8 (16.4 g, 70 mm) ending at the same nozzle station: heavier, and its own CG sits
    // at 0.1132 − 0.035 = 0.0782 m, ahead of the loaded CG, so the CG moves forward.
    let a8 = json(&[
        "stability",
        "--rocket",
        VALIDATION,
        "--motor",
        "A8",
        "--json",
    ]);
    assert!(a8["mass_kg"].as_f64() > reference["mass_kg"].as_f64());
    assert!(a8["cg_m"].as_f64() < reference["cg_m"].as_f64());
    let wider = json(&[
        "stability",
        "--rocket",
        VALIDATION,
        "--fin-span",
        "0.03",
        "--json",
    ]);
    assert!(wider["static_margin_cal"].as_f64() > reference["static_margin_cal"].as_f64());
}

#[test]
fn estimate_json_has_the_contract_fields() {
    let v = json(&[
        "estimate",
        "--rocket",
        VALIDATION,
        "--wind",
        "5",
        "--wind-from",
        "270",
        "--gust",
        "6",
        "--json",
    ]);
    for key in [
        "v_tip_mps",
        "v_burnout_mps",
        "y_burnout_m",
        "y_coast_m",
        "apogee_m",
        "time_to_apogee_s",
        "natural_freq_rad_s",
        "damping_ratio",
        "damping_ratio_mandell",
        "alpha_wind_rad",
        "alpha_airframe_rad",
        "alpha_thrust_rad",
        "alpha_peak_rad",
        "vx_wind_mps",
        "vx_airframe_mps",
        "vx_thrust_mps",
        "gamma_wind_rad",
        "gamma_rad",
        "turn_loss_m",
        "ymax_m",
        "ymax_tilted_m",
        "tilt_deg",
        "tilt_azimuth_deg",
        "critical_wind_mps",
        "go",
        "reasons",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["tilt_azimuth_deg"].as_f64(), Some(90.0));
    assert!(v["go"].is_boolean() && v["reasons"].is_array());
}

#[test]
fn estimate_bad_flags_name_the_flag_and_value() {
    for (args, needle) in [
        (vec!["--wind", "-3"], "--wind must be >= 0 m/s, got -3"),
        (vec!["--wind", "NaN"], "--wind must be >= 0 m/s, got NaN"),
        (
            vec!["--wind-from", "400"],
            "--wind-from must be within 0–360 deg, got 400",
        ),
        (vec!["--launcher", "0"], "--launcher must be > 0 m, got 0"),
        (vec!["--motor", "Z9000"], "unknown motor"),
        (
            vec!["--fin-span", "-0.02"],
            "--fin-span must be > 0 m, got -0.02",
        ),
    ] {
        let mut all = vec!["estimate", "--rocket", VALIDATION];
        all.extend(args.iter());
        let err = fails(&all);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn bad_rocket_files_name_the_field() {
    let dir = scratch("cli", "rockets");
    let text = std::fs::read_to_string(root().join(VALIDATION)).expect("validation rocket");
    for (name, edit, needle) in [
        (
            "neg.toml",
            ("length_m = 0.080", "length_m = -0.08"),
            "body.length_m must be > 0 m, got -0.08",
        ),
        (
            "fit.toml",
            ("position_m = 0.094", "position_m = 0.105"),
            "fins.position_m",
        ),
        ("shape.toml", ("\"parabolic\"", "\"bullet\""), "bullet"),
        (
            "key.toml",
            ("[fins]", "[fins]\nwingspan_m = 1"),
            "wingspan_m",
        ),
        (
            "cg.toml",
            ("loaded_cg_m = 0.0832", "loaded_cg_m = 0.5"),
            "mass.loaded_cg_m must lie inside the body",
        ),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text.replace(edit.0, edit.1)).expect("write");
        let err = fails(&["stability", "--rocket", path.to_str().expect("utf-8")]);
        assert!(err.contains(needle), "{name}: {err}");
        assert!(
            err.contains(name) || !needle.contains("bullet"),
            "{name}: {err}"
        );
    }
    let err = fails(&["stability", "--rocket", VALIDATION, "--cg", "0.3"]);
    assert!(err.contains("--cg must lie inside the body"), "{err}");
}

#[test]
fn malformed_motor_file_is_skipped_naming_file_and_line() {
    // A folder as flyers have one: a good file one folder down, a broken one beside it. The
    // broken one is skipped with one warning naming the file, the line and why; the rest loads.
    let dir = scratch("cli", "motors");
    std::fs::create_dir_all(dir.join("Acme")).expect("mkdir");
    std::fs::write(
        dir.join("broken.eng"),
        "; a broken file\nX9 13 45 0 0.002 0.0066 Test\n0.1 1.0\n0.2 oops\n",
    )
    .expect("write");
    std::fs::write(
        dir.join("Acme/K9.rasp"),
        "K9Z 54 400 P 1.0 2.0 Acme\r\n0 0\r\n0 900\r\n1.5 800\r\n2.0 0\r\n",
    )
    .expect("write");
    let dir = dir.to_str().expect("utf-8");
    let out = tipoff_ok(&["motors", "--motor-dir", dir, "--json"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("broken.eng:4"), "{err}");
    assert!(err.contains("oops"), "{err}");
    assert!(
        err.contains("2 motor files found: 1 loaded (1 curves), 1 repaired")
            && err.contains("1 skipped"),
        "{err}"
    );
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let k9 = v
        .as_array()
        .expect("array")
        .iter()
        .find(|m| m["designation"] == "K9Z")
        .expect("the file one folder down");
    assert_eq!(k9["manufacturer"], "Acme");
    // A folder that does not exist fails, naming it.
    let err = fails(&["motors", "--motor-dir", "no/such/folder"]);
    assert!(err.contains("no/such/folder"), "{err}");
}

#[test]
fn motors_json_lists_the_catalog() {
    let v = json(&["motors", "--json"]);
    let list = v.as_array().expect("array");
    assert!(list.len() >= 10);
    let c6 = list
        .iter()
        .find(|m| m["designation"] == "C6")
        .expect("C6 in the catalog");
    for key in [
        "manufacturer",
        "diameter_m",
        "total_impulse_ns",
        "average_thrust_n",
        "burn_time_s",
        "total_mass_kg",
        "propellant_mass_kg",
    ] {
        assert!(c6.get(key).is_some(), "missing {key}");
    }
    let shown = json(&["motor", "show", "H128W", "--json"]);
    assert!(shown["thrust_curve"].as_array().expect("curve").len() > 3);
    let err = fails(&["motor", "show", "G80"]);
    assert!(
        err.contains("AeroTech") && err.contains("Cesaroni"),
        "{err}"
    );
    // The whole thrustcurve.org folder: the motors of the issue by the names flyers use.
    let folder = "../shared/motors/thrustcurve.org";
    let list = json(&["motors", "--motor-dir", folder, "--json"]);
    assert_eq!(list.as_array().expect("array").len(), 1070);
    for (name, manufacturer) in [
        ("AeroTech K828FJ-6", "AeroTech"),
        ("CTI 7579M1520-P", "Cesaroni Technology"),
        ("Loki G66-LR", "Loki Research"),
    ] {
        let shown = json(&["motor", "show", name, "--motor-dir", folder, "--json"]);
        assert_eq!(shown["manufacturer"], manufacturer, "{name}");
    }
}

#[test]
fn motors_search_and_show_with_a_plot() {
    let folder = "../shared/motors/thrustcurve.org";
    // --search K8 --class K --diameter 54 --manufacturer AT: the motors thrustcurve.org's own
    // metadata gives for those criteria (designation or common name holding "k8", class K,
    // 54 mm, AeroTech, with a data file), read here from the JSON, not from tipoff.
    let meta: Value = serde_json::from_str(
        &std::fs::read_to_string(root().join(folder).join("motors_metadata.json"))
            .expect("metadata"),
    )
    .expect("json");
    let mut expected: Vec<String> = meta["motors"]
        .as_object()
        .expect("motors")
        .iter()
        .filter(|(_, m)| {
            let holds = |k: &str| m[k].as_str().unwrap_or("").to_lowercase().contains("k8");
            (holds("designation") || holds("commonName"))
                && m["impulseClass"] == "K"
                && m["diameter"].as_f64() == Some(54.0)
                && m["manufacturer"] == "AeroTech"
                && m["dataFiles"].as_u64().unwrap_or(0) > 0
        })
        .map(|(id, _)| id.clone())
        .collect();
    expected.sort();
    assert!(expected.len() >= 3, "{expected:?}");
    let found = json(&[
        "motors",
        "--motor-dir",
        folder,
        "--search",
        "K8",
        "--class",
        "K",
        "--diameter",
        "54",
        "--manufacturer",
        "AT",
        "--json",
    ]);
    let mut ids: Vec<String> = found
        .as_array()
        .expect("array")
        .iter()
        .map(|m| m["motor_id"].as_str().expect("motor_id").to_string())
        .collect();
    ids.sort();
    assert_eq!(ids, expected);
    let err = fails(&["motors", "--diameter=-3"]);
    assert!(err.contains("--diameter") && err.contains("-3"), "{err}");

    // motor show: delays, case, propellant, source, the other files, and a plot.
    let dir = scratch("cli", "motor-show");
    let svg = dir.join("k828.svg");
    let out = tipoff_ok(&[
        "motor",
        "show",
        "AeroTech K828FJ-6",
        "--motor-dir",
        folder,
        "--plot",
        svg.to_str().expect("utf-8"),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    for needle in [
        "case: RMS-54/2560",
        "propellant: Black Max",
        "type: reload",
        "data: certification",
        "other file: ",
        "K828_5f4294d20002e9000000042a",
    ] {
        assert!(text.contains(needle), "{needle} missing in {text}");
    }
    let drawn = std::fs::read_to_string(&svg).expect("the plot");
    assert!(
        drawn.starts_with("<svg") || drawn.contains("<svg"),
        "an SVG"
    );
    assert!(drawn.contains("K828FJ"), "titled with the motor");
    let shown = json(&["motor", "show", "K828FJ", "--motor-dir", folder, "--json"]);
    assert_eq!(shown["other_files"].as_array().expect("others").len(), 2);
    // A file not chosen is shown by its simfile id.
    let other = json(&[
        "motor",
        "show",
        "5f4294d20002e90000000442",
        "--motor-dir",
        folder,
        "--json",
    ]);
    assert!(
        other["source"]
            .as_str()
            .expect("source")
            .ends_with("K828_5f4294d20002e90000000442.rse"),
        "{other}"
    );
}

/// `tipoff run --pads`: a bad list is refused before any session opens, naming the pad.
#[test]
fn run_pads_bad_lists_refused_naming_the_pad() {
    for (args, part) in [
        (&["--pads", "pad1,no way"][..], "\"no way\""),
        (
            &["--pads", "pad1,pad2,pad1"][..],
            "pads: \"pad1\" is given twice",
        ),
        (
            &["--pads", "pad1,pad2", "--pad", "pad3"][..],
            "cannot be used with",
        ),
    ] {
        let mut all = vec!["run", "--config", "config/node.toml", "--duration-s", "1"];
        all.extend_from_slice(args);
        let e = fails(&all);
        assert!(e.contains(part), "{args:?}: {part} missing in {e}");
    }
    let many: Vec<String> = (0..65).map(|i| format!("p{i}")).collect();
    let list = many.join(",");
    let e = fails(&["run", "--config", "config/node.toml", "--pads", &list]);
    assert!(e.contains("at most 64 pads"), "{e}");
}
