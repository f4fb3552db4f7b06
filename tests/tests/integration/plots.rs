//! The design procedure and the report's figures as a user runs them: `tipoff plot` writes a
//! valid, non-empty SVG and PNG for every figure, and `tipoff design` keeps its `--json`
//! contract and writes its report. Everything goes to a temporary directory.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::common::{run_tipoff as tipoff, tipoff_ok as ok};

const VALIDATION: &str = "config/rockets/report-validation.toml";

fn scratch(name: &str) -> PathBuf {
    crate::common::scratch("plots", name)
}

/// A well-formed SVG of the plotters backend: one root element, closed, with text and paths.
fn check_svg(path: &Path, must_contain: &[&str]) {
    let text = std::fs::read_to_string(path).expect("svg is UTF-8");
    assert!(
        text.len() > 5_000,
        "{}: only {} bytes",
        path.display(),
        text.len()
    );
    assert!(text.trim_start().starts_with("<svg"), "{}", path.display());
    assert!(text.trim_end().ends_with("</svg>"), "{}", path.display());
    assert_eq!(text.matches("<svg").count(), 1);
    assert!(text.contains("<text") && (text.contains("<polyline") || text.contains("<path")));
    for s in must_contain {
        assert!(text.contains(s), "{} lacks {s:?}", path.display());
    }
}

/// A PNG: the signature, an IHDR of the expected size, and enough bytes to hold a drawing
/// (a blank white image of that size compresses to a few kB).
fn check_png(path: &Path) {
    let bytes = std::fs::read(path).expect("png");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    assert_eq!(&bytes[12..16], b"IHDR");
    let width = u32::from_be_bytes(bytes[16..20].try_into().expect("4 bytes"));
    let height = u32::from_be_bytes(bytes[20..24].try_into().expect("4 bytes"));
    assert!(width >= 1000 && height >= 600, "{width}×{height}");
    assert!(
        bytes.len() > 40_000,
        "{}: only {} bytes",
        path.display(),
        bytes.len()
    );
    assert!(bytes.windows(4).any(|w| w == b"IEND"));
}

#[test]
fn every_plot_command_writes_svg_and_png() {
    let dir = scratch("figures");
    let cases: [(&str, &[&str]); 7] = [
        (
            "fig1",
            &["angle of attack α (deg)", "α_crit", "pitching moment"],
        ),
        (
            "fig3",
            &["time after ignition (s)", "angle (deg)", "α est."],
        ),
        ("fig4", &["horizontal velocity Vx (m/s)", "Vx est."]),
        ("fig5", &["θ body angle", "γ flight path angle"]),
        (
            "fig6",
            &["fin span (mm)", "maximum altitude Ymax (m)", "3DOF"],
        ),
        ("fig7", &["launcher length (m)", "combined"]),
        ("figb1", &["estimate Vx (m/s)", "3DOF Ymax (m)"]),
    ];
    for (fig, labels) in cases {
        for ext in ["svg", "png"] {
            let out = dir.join(format!("{fig}.{ext}"));
            let out_s = out.to_str().expect("utf-8 path");
            let mut args = vec!["plot", fig, "--rocket", VALIDATION, "--out", out_s];
            if fig == "figb1" {
                args.extend(["--runs", "16"]);
            }
            ok(&args);
            match ext {
                "svg" => check_svg(&out, labels),
                _ => check_png(&out),
            }
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn plot_refuses_an_unknown_format_by_flag() {
    let out = tipoff(&[
        "plot",
        "fig1",
        "--rocket",
        VALIDATION,
        "--out",
        "figure.jpg",
    ]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("--out") && stderr.contains(".svg or .png"),
        "{stderr}"
    );
}

#[test]
fn design_fins_json_contract_with_3dof() {
    let dir = scratch("fins");
    let plot = dir.join("fins.svg");
    let out = ok(&[
        "design",
        "fins",
        "--rocket",
        VALIDATION,
        "--airframe-error",
        "0",
        "--thrust-misalignment",
        "-0.011",
        "--from",
        "0.014",
        "--to",
        "0.034",
        "--steps",
        "11",
        "--with-3dof",
        "--plot",
        plot.to_str().expect("utf-8"),
        "--json",
    ]);
    let v: Value = serde_json::from_slice(&out.stdout).expect("one JSON value");
    let points = v["points"].as_array().expect("points");
    assert_eq!(points.len(), 11);
    for p in points {
        for key in [
            "fin_span_m",
            "value",
            "ymax_m",
            "alpha_peak_rad",
            "static_margin_cal",
        ] {
            assert!(p[key].is_number(), "{key} in {p}");
        }
        assert!(p["apogee_3dof_m"].is_number(), "{p}");
    }
    // The report's Figure 6 case: an interior optimum a few mm above its 17 mm (printed Cg).
    let o = &v["optimum"];
    assert_eq!(o["kind"], "interior");
    let span = o["fin_span_m"].as_f64().expect("span");
    assert!(span > 0.017 && span < 0.024, "{span}");
    let ymax = o["ymax_m"].as_f64().expect("ymax");
    let best_grid = points
        .iter()
        .filter(|p| p["feasible"] == true)
        .filter_map(|p| p["ymax_m"].as_f64())
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(ymax >= best_grid, "{ymax} < grid {best_grid}");
    assert!(v["optimum_3dof"]["value"].is_number());
    check_svg(&plot, &["fin span (mm)"]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn design_wind_alone_picks_the_smallest_stable_fin() {
    let out = ok(&[
        "design",
        "fins",
        "--rocket",
        VALIDATION,
        "--wind",
        "5",
        "--airframe-error",
        "0",
        "--thrust-misalignment",
        "0",
        "--json",
    ]);
    let v: Value = serde_json::from_slice(&out.stdout).expect("one JSON value");
    assert_eq!(v["optimum"]["kind"], "constraint", "{}", v["optimum"]);
    let span = v["optimum"]["value"].as_f64().expect("span");
    let first_feasible = v["points"]
        .as_array()
        .expect("points")
        .iter()
        .find(|p| p["feasible"] == true)
        .and_then(|p| p["value"].as_f64())
        .expect("a feasible span");
    assert!(span <= first_feasible, "{span} > {first_feasible}");
}

#[test]
fn design_launcher_and_mass_sweeps() {
    let out = ok(&[
        "design", "launcher", "--rocket", VALIDATION, "--wind", "5", "--steps", "12", "--json",
    ]);
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["variable"], "launcher_m");
    let pts = v["points"].as_array().expect("points");
    let alphas: Vec<f64> = pts
        .iter()
        .map(|p| p["alpha_peak_rad"].as_f64().expect("α"))
        .collect();
    assert!(alphas.windows(2).all(|w| w[1] < w[0]), "{alphas:?}");
    let out = ok(&[
        "design", "mass", "--rocket", VALIDATION, "--motor", "C6", "--steps", "9", "--json",
    ]);
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["variable"], "liftoff_mass_kg");
    assert!(v["points"][0]["liftoff_mass_kg"].is_number());
    assert!(v["ballast_at_m"].as_f64().expect("station") > 0.0);
}

#[test]
fn design_report_is_self_contained() {
    let dir = scratch("report");
    let out_dir = dir.to_str().expect("utf-8");
    let stdout = ok(&[
        "design",
        "report",
        "--rocket",
        VALIDATION,
        "--spec",
        "config/design/club-field.toml",
        "--out",
        out_dir,
    ])
    .stdout;
    let text = String::from_utf8_lossy(&stdout);
    assert!(text.contains("worst-case CG"), "{text}");
    let html = std::fs::read_to_string(dir.join("design-report.html")).expect("html");
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.matches("<svg").count() >= 3, "plots inline");
    assert!(!html.contains("src=\""), "no external files");
    for s in ["fin span", "launcher length", "Steps and reasons", "step 5"] {
        assert!(html.contains(s), "missing {s}");
    }
    let json: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("design.json")).expect("design.json"),
    )
    .expect("JSON");
    assert_eq!(json["meets_spec"], true);
    assert!(json["static_margin_worst_cal"].as_f64().expect("margin") >= 0.5 - 1e-6);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn design_report_json_holds_the_launcher_choice() {
    // Issue 18: `design report --json` on the report's spec: the launcher is not the start of
    // the range while the 3DOF keeps gaining, the 3DOF at the choice is within the agreement
    // of its best over the grid, and each length carries the estimate and the 3DOF.
    let dir = scratch("judge");
    let out = ok(&[
        "design",
        "report",
        "--rocket",
        VALIDATION,
        "--spec",
        "config/design/report-validation.toml",
        "--out",
        dir.to_str().expect("utf-8"),
        "--json",
    ]);
    let v: Value = serde_json::from_slice(&out.stdout).expect("one JSON value");
    let o = &v["outcome"];
    let chosen = o["launcher_m"].as_f64().expect("launcher");
    let pts = o["launcher_sweep"]["points"].as_array().expect("points");
    let flown: Vec<(f64, f64)> = pts
        .iter()
        .filter(|p| p["feasible"] == true)
        .map(|p| {
            (
                p["value"].as_f64().expect("value"),
                p["apogee_3dof_m"]
                    .as_f64()
                    .expect("3DOF apogee at every length"),
            )
        })
        .collect();
    let (best_l, best) =
        flown.iter().copied().fold(
            (0.0, f64::NEG_INFINITY),
            |a, b| if b.1 > a.1 { b } else { a },
        );
    assert!(best_l > 0.35, "{flown:?}");
    assert!(chosen > 0.35, "{chosen} m: {}", o["notes"]);
    // The grid point nearest the choice flies within 0.5 % (the agreement) plus the grid's
    // own step of the best.
    let near = flown
        .iter()
        .min_by(|a, b| (a.0 - chosen).abs().total_cmp(&(b.0 - chosen).abs()))
        .expect("a point");
    assert!(near.1 >= best * (1.0 - 0.005) - 2.0, "{near:?} vs {best}");
    let reason = o["launcher_choice"]["reason"].as_str().expect("reason");
    assert!(reason.contains("3DOF"), "{reason}");
    if o["launcher_choice"]["rises_to_range_end"] == true {
        assert!(reason.contains("longer is better"), "{reason}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn design_report_refuses_a_bad_spec() {
    let dir = scratch("badspec");
    let spec = dir.join("bad.toml");
    std::fs::write(
        &spec,
        "[errors]\nwind_mps = -3.0\n[fins]\nfrom_m = 0.02\nto_m = 0.01\nsteps = 9\n",
    )
    .expect("write");
    let out = tipoff(&[
        "design",
        "report",
        "--rocket",
        VALIDATION,
        "--spec",
        spec.to_str().expect("utf-8"),
        "--out",
        dir.to_str().expect("utf-8"),
    ]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("errors.wind_mps") && stderr.contains("-3"),
        "{stderr}"
    );
    assert!(stderr.contains("fins.to_m"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    std::fs::remove_dir_all(&dir).ok();
}
