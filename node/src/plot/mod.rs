//! Plots of the design procedure and the report's figures, rendered with `plotters` to SVG or
//! PNG (by the file's extension).
//!
//! A [`Figure`] is plain data: panels of line and point series, estimate markers and reference
//! lines, with axis labels in SI units. [`figures`] builds the report's figures from the
//! estimator and the 3DOF; [`render`] draws any figure. Physics stays in the estimator: this
//! module only draws what it is given.
//!
//! Text in PNGs is drawn with an embedded subset of DejaVu Sans (`node/assets`, Bitstream Vera
//! licence) through `ab_glyph`, so no system font is needed; SVGs name `sans-serif` and let the
//! viewer pick.

pub mod figures;

use std::path::Path;
use std::sync::Once;

use anyhow::{Context, bail};
use plotters::coord::Shift;
use plotters::prelude::*;
// The prelude's `Color` trait (its methods), shadowed by our palette type.
use plotters::style::Color as _;

/// The embedded font (DejaVu Sans, Latin, Greek and math symbols only).
static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans-subset.ttf");
/// Font family used for every text.
const FAMILY: &str = "sans-serif";

/// A colour of the palette (colour-blind-safe Tableau 10 subset).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Color(pub u8, pub u8, pub u8);

impl Color {
    /// Blue.
    pub const BLUE: Color = Color(31, 119, 180);
    /// Orange.
    pub const ORANGE: Color = Color(255, 127, 14);
    /// Green.
    pub const GREEN: Color = Color(44, 160, 44);
    /// Red.
    pub const RED: Color = Color(214, 39, 40);
    /// Purple.
    pub const PURPLE: Color = Color(148, 103, 189);
    /// Grey.
    pub const GREY: Color = Color(110, 110, 110);
    /// Black.
    pub const BLACK: Color = Color(0, 0, 0);

    fn rgb(self) -> RGBColor {
        RGBColor(self.0, self.1, self.2)
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Solid line.
    Line,
    /// Dashed line.
    Dashed,
    /// Dots.
    Points,
}

/// One data series.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry (empty: none).
    pub name: String,
    /// `(x, y)` points; non-finite ones are skipped.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: Color,
    /// Line or dots.
    pub style: Style,
}

impl Series {
    /// A solid line.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>, color: Color) -> Self {
        Series {
            name: name.into(),
            points,
            color,
            style: Style::Line,
        }
    }

    /// A dashed line.
    pub fn dashed(name: impl Into<String>, points: Vec<(f64, f64)>, color: Color) -> Self {
        Series {
            style: Style::Dashed,
            ..Series::line(name, points, color)
        }
    }

    /// Dots.
    pub fn points(name: impl Into<String>, points: Vec<(f64, f64)>, color: Color) -> Self {
        Series {
            style: Style::Points,
            ..Series::line(name, points, color)
        }
    }
}

/// A marked point (the report's dots: the estimate at the peaks), with an optional label.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Position.
    pub at: (f64, f64),
    /// Text beside it.
    pub label: Option<String>,
    /// Colour.
    pub color: Color,
}

/// A vertical reference line (α_crit, a feasibility edge), labelled at its top.
#[derive(Debug, Clone, PartialEq)]
pub struct VLine {
    /// Abscissa.
    pub x: f64,
    /// Text at its top.
    pub label: String,
    /// Colour.
    pub color: Color,
}

/// Where the legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Legend {
    /// Top right, with the y range raised so that the legend sits above the data.
    Auto,
    /// Top right.
    UpperRight,
    /// Top left.
    UpperLeft,
    /// Bottom right.
    LowerRight,
    /// Bottom left.
    LowerLeft,
}

/// One chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Caption above the chart.
    pub title: String,
    /// X axis label, with unit.
    pub x_label: String,
    /// Y axis label, with unit.
    pub y_label: String,
    /// Data.
    pub series: Vec<Series>,
    /// Marked points.
    pub markers: Vec<Marker>,
    /// Vertical lines.
    pub vlines: Vec<VLine>,
    /// A horizontal line at y = 0.
    pub zero_line: bool,
    /// Fixed x range; default from the data.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range; default from the data.
    pub y_range: Option<(f64, f64)>,
    /// Legend position.
    pub legend: Legend,
}

impl Panel {
    /// An empty panel with a title and axis labels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            markers: Vec::new(),
            vlines: Vec::new(),
            zero_line: false,
            x_range: None,
            y_range: None,
            legend: Legend::Auto,
        }
    }

    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let mut xs: Vec<f64> = Vec::new();
        let mut ys: Vec<f64> = Vec::new();
        for s in &self.series {
            for &(x, y) in &s.points {
                if x.is_finite() && y.is_finite() {
                    xs.push(x);
                    ys.push(y);
                }
            }
        }
        for m in &self.markers {
            xs.push(m.at.0);
            ys.push(m.at.1);
        }
        for v in &self.vlines {
            xs.push(v.x);
        }
        if self.zero_line {
            ys.push(0.0);
        }
        let span = |v: &[f64], pad: f64| -> (f64, f64) {
            let lo = v
                .iter()
                .copied()
                .filter(|x| x.is_finite())
                .fold(f64::INFINITY, f64::min);
            let hi = v
                .iter()
                .copied()
                .filter(|x| x.is_finite())
                .fold(f64::NEG_INFINITY, f64::max);
            if !lo.is_finite() || !hi.is_finite() {
                return (0.0, 1.0);
            }
            let d = hi - lo;
            let d = if d > 1e-12 * lo.abs().max(1.0) {
                d
            } else {
                lo.abs().max(1.0) * 0.1
            };
            (lo - pad * d, hi + pad * d)
        };
        let x = self.x_range.unwrap_or_else(|| span(&xs, 0.0));
        // Room above for the marker labels.
        let y = self.y_range.unwrap_or_else(|| {
            let (lo, hi) = span(&ys, 0.06);
            (lo, hi + 0.06 * (hi - lo))
        });
        (x, y)
    }

    fn legend_entries(&self) -> usize {
        self.series.iter().filter(|s| !s.name.is_empty()).count()
    }
}

/// A figure: a title and panels laid out in `cols` columns.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title across the top.
    pub title: String,
    /// Panels, row by row.
    pub panels: Vec<Panel>,
    /// Columns of the layout.
    pub cols: usize,
    /// Pixel size (width, height).
    pub size: (u32, u32),
}

impl Figure {
    /// A one-panel figure of the default size.
    pub fn single(title: impl Into<String>, panel: Panel) -> Self {
        Figure {
            title: title.into(),
            panels: vec![panel],
            cols: 1,
            size: (1200, 760),
        }
    }
}

/// Output format of [`render`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics.
    Svg,
    /// Portable network graphics.
    Png,
}

impl Format {
    /// The format named by a path's extension (`.svg`, `.png`).
    pub fn of_path(path: &Path) -> anyhow::Result<Format> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("svg") => Ok(Format::Svg),
            Some("png") => Ok(Format::Png),
            _ => bail!(
                "--out {}: the file must end in .svg or .png",
                path.display()
            ),
        }
    }
}

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        if plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_err() {
            tracing::warn!("the embedded plot font did not load: PNG text will be missing");
        }
    });
}

/// Renders `figure` to `path`, SVG or PNG by its extension, creating parent directories.
pub fn render(figure: &Figure, path: &Path) -> anyhow::Result<()> {
    let format = Format::of_path(path)?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create directory {}", dir.display()))?;
    }
    match format {
        Format::Svg => {
            let svg = render_svg(figure)?;
            std::fs::write(path, svg)
                .with_context(|| format!("cannot write {}", path.display()))?;
        }
        Format::Png => {
            register_font();
            let root = BitMapBackend::new(path, figure.size).into_drawing_area();
            draw(&root, figure).map_err(|e| anyhow::anyhow!("drawing {}: {e}", path.display()))?;
            root.present()
                .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))?;
        }
    }
    Ok(())
}

/// Renders `figure` as an SVG document (for files and for inlining in HTML).
pub fn render_svg(figure: &Figure) -> anyhow::Result<String> {
    register_font();
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, figure.size).into_drawing_area();
        draw(&root, figure).map_err(|e| anyhow::anyhow!("drawing the SVG: {e}"))?;
        root.present()
            .map_err(|e| anyhow::anyhow!("finishing the SVG: {e}"))?;
    }
    Ok(out)
}

/// Any drawing error, as text (the backends' error types differ).
type DrawResult = Result<(), String>;

fn s<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, figure: &Figure) -> DrawResult {
    root.fill(&WHITE).map_err(s)?;
    let body = root
        .titled(&figure.title, (FAMILY, 30).into_font().color(&BLACK))
        .map_err(s)?;
    let cols = figure.cols.max(1);
    let rows = figure.panels.len().div_ceil(cols).max(1);
    let areas = body.split_evenly((rows, cols));
    for (panel, area) in figure.panels.iter().zip(areas.iter()) {
        draw_panel(area, panel)?;
    }
    Ok(())
}

/// Pixels of one legend row and of the legend's frame.
const LEGEND_ROW_PX: f64 = 27.0;
const LEGEND_FRAME_PX: f64 = 26.0;

/// Decimals that show ticks `(hi − lo)/8` apart without noise ("20", "0.5", "0.05").
fn tick_decimals(lo: f64, hi: f64) -> usize {
    let step = ((hi - lo) / 8.0).abs();
    if !(step.is_finite() && step > 0.0) {
        return 1;
    }
    (-step.log10().floor()).clamp(0.0, 6.0) as usize
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> DrawResult {
    let ((x0, x1), (y0, mut y1)) = p.ranges();
    let entries = p.legend_entries();
    if p.legend == Legend::Auto && entries > 0 {
        // Raise the top so the legend's rows fit above the data: the plot is the panel less
        // the caption, the x labels and the margins.
        let plot_px = f64::from(area.dim_in_pixel().1) - 56.0 - 40.0 - 28.0;
        let band =
            ((entries as f64 * LEGEND_ROW_PX + LEGEND_FRAME_PX) / plot_px.max(1.0)).clamp(0.0, 0.6);
        y1 = (y1 - band * y0) / (1.0 - band);
    }
    let (xd, yd) = (tick_decimals(x0, x1), tick_decimals(y0, y1));
    let x_fmt = move |v: &f64| format!("{v:.xd$}");
    let y_fmt = move |v: &f64| format!("{v:.yd$}");
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, (FAMILY, 22))
        .margin(14)
        .x_label_area_size(56)
        .y_label_area_size(78)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(s)?;
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .label_style((FAMILY, 17))
        .axis_desc_style((FAMILY, 19))
        .light_line_style(RGBColor(236, 236, 236))
        .bold_line_style(RGBColor(205, 205, 205))
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .draw()
        .map_err(s)?;
    if p.zero_line {
        chart
            .draw_series(LineSeries::new(
                [(x0, 0.0), (x1, 0.0)],
                Color::GREY.rgb().stroke_width(1),
            ))
            .map_err(s)?;
    }
    for v in &p.vlines {
        let style = v.color.rgb().stroke_width(2);
        chart
            .draw_series(DashedLineSeries::new([(v.x, y0), (v.x, y1)], 6, 5, style))
            .map_err(s)?;
        chart
            .draw_series(std::iter::once(
                EmptyElement::at((v.x, y1))
                    + Text::new(
                        v.label.clone(),
                        (6, 6),
                        (FAMILY, 17).into_font().color(&v.color.rgb()),
                    ),
            ))
            .map_err(s)?;
    }
    let mut legend = false;
    for series in &p.series {
        let pts: Vec<(f64, f64)> = series
            .points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .collect();
        let color = series.color.rgb();
        let line = color.stroke_width(3);
        let anno = match series.style {
            Style::Line => chart.draw_series(LineSeries::new(pts, line)).map_err(s)?,
            Style::Dashed => chart
                .draw_series(DashedLineSeries::new(pts, 10, 6, line))
                .map_err(s)?,
            Style::Points => chart
                .draw_series(pts.into_iter().map(|c| Circle::new(c, 4, color.filled())))
                .map_err(s)?,
        };
        if !series.name.is_empty() {
            legend = true;
            let style = series.style;
            anno.label(series.name.clone()).legend(move |(x, y)| {
                // One element type for both legend kinds: a dot and a stroke, one of them
                // invisible.
                let (dot, stroke) = match style {
                    Style::Points => (color.filled(), TRANSPARENT.stroke_width(0)),
                    _ => (TRANSPARENT.filled(), color.stroke_width(3)),
                };
                EmptyElement::at((x, y))
                    + Circle::new((12, 0), 4, dot)
                    + PathElement::new(vec![(0, 0), (24, 0)], stroke)
            });
        }
    }
    for m in &p.markers {
        let color = m.color.rgb();
        let text = m.label.clone().unwrap_or_default();
        let font = (FAMILY, 17).into_font().color(&BLACK);
        // Labels of points in the right third go to their left, so they stay in the chart.
        let width = area
            .estimate_text_size(&text, &font)
            .map(|(w, _)| w as i32)
            .unwrap_or(0);
        let dx = if m.at.0 > x0 + 0.62 * (x1 - x0) {
            -10 - width
        } else {
            10
        };
        chart
            .draw_series(std::iter::once(
                EmptyElement::at(m.at)
                    + Circle::new((0, 0), 7, color.filled())
                    + Circle::new((0, 0), 7, BLACK.stroke_width(1))
                    + Text::new(text, (dx, -24), font),
            ))
            .map_err(s)?;
    }
    if legend {
        let pos = match p.legend {
            Legend::Auto | Legend::UpperRight => SeriesLabelPosition::UpperRight,
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
            Legend::LowerRight => SeriesLabelPosition::LowerRight,
            Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
        };
        chart
            .configure_series_labels()
            .position(pos)
            .label_font((FAMILY, 17))
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(160, 160, 160))
            .margin(10)
            .legend_area_size(34)
            .draw()
            .map_err(s)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Figure {
        let mut p = Panel::new("A parabola", "x (m)", "y (m)");
        p.series.push(Series::line(
            "y = x²",
            (0..50)
                .map(|i| (i as f64 / 10.0, (i as f64 / 10.0).powi(2)))
                .collect(),
            Color::BLUE,
        ));
        p.series.push(Series::points(
            "dots",
            vec![(1.0, 1.0), (2.0, f64::NAN)],
            Color::RED,
        ));
        p.markers.push(Marker {
            at: (3.0, 9.0),
            label: Some("α = 3".into()),
            color: Color::ORANGE,
        });
        p.vlines.push(VLine {
            x: 2.5,
            label: "α_crit".into(),
            color: Color::RED,
        });
        p.zero_line = true;
        Figure::single("Test figure", p)
    }

    #[test]
    fn svg_has_the_labels() {
        let svg = render_svg(&sample()).expect("svg");
        assert!(svg.starts_with("<svg"), "{}", &svg[..60.min(svg.len())]);
        for text in ["Test figure", "x (m)", "y (m)", "α_crit", "y = x²"] {
            assert!(svg.contains(text), "missing {text}");
        }
    }

    #[test]
    fn png_is_written_and_unknown_extension_refused() {
        let dir = std::env::temp_dir().join(format!("tipoff-plot-{}", std::process::id()));
        let path = dir.join("sample.png");
        render(&sample(), &path).expect("png");
        let bytes = std::fs::read(&path).expect("read");
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        assert!(bytes.len() > 10_000, "{} bytes", bytes.len());
        let err = render(&sample(), &dir.join("x.jpg")).expect_err("jpg");
        assert!(err.to_string().contains(".svg or .png"), "{err}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
