//! Figures as data (panels of lines, box plots, scatter plots, heat maps on a grid), drawn
//! headless with plotters to PNG and SVG with the bundled DejaVu Sans.

use crate::error::Error;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// The bundled font (assets/fonts/DejaVuSans.ttf; licence beside it).
static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the bundled font as plotters' "sans-serif" (once).
pub fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The font is ours and valid; a failure would show as missing text, not a crash.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Colours (matplotlib's tab10).
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// One line.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: Option<String>,
    pub color: RGBColor,
    pub alpha: f64,
    pub width: u32,
    pub dashed: bool,
    pub points: Vec<(f64, f64)>,
}

impl Series {
    pub fn new(label: Option<&str>, color: RGBColor, width: u32, points: Vec<(f64, f64)>) -> Self {
        Series { label: label.map(str::to_string), color, alpha: 1.0, width, dashed: false, points }
    }

    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }

    pub fn alpha(mut self, a: f64) -> Self {
        self.alpha = a;
        self
    }
}

/// A panel of lines against a common x.
#[derive(Debug, Clone, Default)]
pub struct Lines {
    pub title: String,
    pub x_desc: String,
    pub y_desc: String,
    pub series: Vec<Series>,
    /// Fixed y range (values outside are drawn at the edge).
    pub y_range: Option<(f64, f64)>,
}

/// Box plots, one per category.
#[derive(Debug, Clone, Default)]
pub struct Boxes {
    pub title: String,
    pub x_desc: String,
    pub y_desc: String,
    pub categories: Vec<String>,
    pub values: Vec<Vec<f64>>,
}

/// Points against a numeric x (log10 x when `log_x`).
#[derive(Debug, Clone, Default)]
pub struct Scatter {
    pub title: String,
    pub x_desc: String,
    pub y_desc: String,
    pub points: Vec<(f64, f64)>,
    pub log_x: bool,
}

/// A heat map over two categorical axes, each cell annotated.
#[derive(Debug, Clone, Default)]
pub struct Heat {
    pub title: String,
    pub x_desc: String,
    pub y_desc: String,
    pub x_cats: Vec<String>,
    pub y_cats: Vec<String>,
    /// cells[y][x] (NaN: no data).
    pub cells: Vec<Vec<f64>>,
    /// Whether a high value is good (bright) or bad.
    pub high_is_good: bool,
    /// The values the colour scale spans (default: none, the cells' own range).
    pub scale: Option<(f64, f64)>,
}

/// One panel.
#[derive(Debug, Clone)]
pub enum Panel {
    Lines(Lines),
    Boxes(Boxes),
    Scatter(Scatter),
    Heat(Heat),
    /// A message in place of a panel (no data).
    Note(String),
}

/// Panels on a grid, with a title.
#[derive(Debug, Clone)]
pub struct Figure {
    pub title: String,
    pub rows: usize,
    pub cols: usize,
    /// Pixels per panel.
    pub panel_size: (u32, u32),
    pub panels: Vec<Panel>,
}

type R = Result<(), String>;

fn s<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Finite min and max of values, padded; (0, 1) when there are none.
pub fn range(values: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (lo, hi) = values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * hi.abs().max(1.0) {
        let d = if lo.abs() > 0.0 { lo.abs() * 0.05 } else { 1.0 };
        return (lo - d, hi + d);
    }
    (lo - pad * span, hi + pad * span)
}

/// Quantile by linear interpolation of sorted values.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let x = q * (sorted.len() - 1) as f64;
    let (i, f) = (x.floor() as usize, x - x.floor());
    if i + 1 < sorted.len() {
        sorted[i] * (1.0 - f) + sorted[i + 1] * f
    } else {
        sorted[i]
    }
}

fn short(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.1e}")
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else {
        let t = if a >= 1.0 { format!("{v:.2}") } else { format!("{v:.3}") };
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// An axis label: whole numbers without decimals, else [`short`].
fn tick(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e7 {
        format!("{v:.0}")
    } else {
        short(v)
    }
}

fn mesh_style() -> RGBColor {
    RGBColor(232, 232, 232)
}

fn draw_lines<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, l: &Lines) -> R {
    let (x0, x1) = range(l.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)), 0.0);
    let (y0, y1) = l.y_range.unwrap_or_else(|| range(l.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)), 0.05));
    let mut chart = ChartBuilder::on(area)
        .caption(&l.title, ("sans-serif", 17))
        .margin(10)
        .x_label_area_size(38)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(s)?;
    let fx = |v: &f64| tick(*v);
    let fy = |v: &f64| tick(*v);
    chart
        .configure_mesh()
        .x_desc(&l.x_desc)
        .y_desc(&l.y_desc)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .max_light_lines(2)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .light_line_style(mesh_style())
        .draw()
        .map_err(s)?;
    let mut legend = false;
    for se in &l.series {
        let style = ShapeStyle { color: se.color.mix(se.alpha), filled: false, stroke_width: se.width };
        let pts: Vec<(f64, f64)> =
            se.points.iter().filter(|p| p.0.is_finite() && p.1.is_finite()).map(|&(x, y)| (x, y.clamp(y0, y1))).collect();
        if pts.is_empty() {
            continue;
        }
        let anno = if se.dashed {
            chart.draw_series(DashedLineSeries::new(pts, 7, 5, style)).map_err(s)?
        } else {
            chart.draw_series(LineSeries::new(pts, style)).map_err(s)?
        };
        if let Some(lab) = &se.label {
            legend = true;
            anno.label(lab).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
    }
    if legend {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(s)?;
    }
    Ok(())
}

fn cat_label(cats: &[String], x: f64) -> String {
    let i = x.round();
    if (x - i).abs() > 1e-6 || i < 0.0 {
        return String::new();
    }
    cats.get(i as usize).cloned().unwrap_or_default()
}

fn draw_boxes<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, b: &Boxes) -> R {
    let n = b.categories.len().max(1);
    let (y0, y1) = range(b.values.iter().flatten().copied(), 0.08);
    let mut chart = ChartBuilder::on(area)
        .caption(&b.title, ("sans-serif", 17))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.5..n as f64 - 0.5, y0..y1)
        .map_err(s)?;
    let fx = |x: &f64| cat_label(&b.categories, *x);
    let fy = |v: &f64| tick(*v);
    chart
        .configure_mesh()
        .disable_x_mesh()
        .max_light_lines(2)
        .x_labels(n)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .x_desc(&b.x_desc)
        .y_desc(&b.y_desc)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .light_line_style(mesh_style())
        .draw()
        .map_err(s)?;
    for (i, vals) in b.values.iter().enumerate() {
        let mut v: Vec<f64> = vals.iter().copied().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            continue;
        }
        v.sort_by(f64::total_cmp);
        let color = PALETTE[i % PALETTE.len()];
        let (q1, q2, q3) = (quantile(&v, 0.25), quantile(&v, 0.5), quantile(&v, 0.75));
        let iqr = q3 - q1;
        let lo = v.iter().copied().find(|x| *x >= q1 - 1.5 * iqr).unwrap_or(v[0]);
        let hi = v.iter().rev().copied().find(|x| *x <= q3 + 1.5 * iqr).unwrap_or(v[v.len() - 1]);
        let x = i as f64;
        let w = 0.28;
        chart.draw_series(std::iter::once(Rectangle::new([(x - w, q1), (x + w, q3)], color.mix(0.25).filled()))).map_err(s)?;
        chart.draw_series(std::iter::once(Rectangle::new([(x - w, q1), (x + w, q3)], color.stroke_width(2)))).map_err(s)?;
        chart.draw_series(std::iter::once(PathElement::new(vec![(x - w, q2), (x + w, q2)], BLACK.stroke_width(3)))).map_err(s)?;
        for (a, bnd) in [(q1, lo), (q3, hi)] {
            chart.draw_series(std::iter::once(PathElement::new(vec![(x, a), (x, bnd)], color.stroke_width(2)))).map_err(s)?;
            chart
                .draw_series(std::iter::once(PathElement::new(vec![(x - w / 2.0, bnd), (x + w / 2.0, bnd)], color.stroke_width(2))))
                .map_err(s)?;
        }
        // Every member as a point, spread sideways so repeats do not hide each other.
        let m = vals.len().max(1) as f64;
        for (k, y) in vals.iter().enumerate().filter(|(_, y)| y.is_finite()) {
            let dx = if m > 1.0 { (k as f64 / (m - 1.0) - 0.5) * 1.2 * w } else { 0.0 };
            chart.draw_series(std::iter::once(Circle::new((x + dx, *y), 3, BLACK.mix(0.6).filled()))).map_err(s)?;
        }
    }
    Ok(())
}

fn draw_scatter<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Scatter) -> R {
    let tx = |x: f64| if p.log_x { x.log10() } else { x };
    let pts: Vec<(f64, f64)> = p.points.iter().map(|&(x, y)| (tx(x), y)).filter(|q| q.0.is_finite() && q.1.is_finite()).collect();
    let (x0, x1) = range(pts.iter().map(|q| q.0), 0.05);
    let (y0, y1) = range(pts.iter().map(|q| q.1), 0.08);
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 17))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(s)?;
    let fx = |x: &f64| if p.log_x { short(10f64.powf(*x)) } else { tick(*x) };
    let fy = |v: &f64| tick(*v);
    chart
        .configure_mesh()
        .max_light_lines(2)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .x_desc(if p.log_x { format!("{} (log scale)", p.x_desc) } else { p.x_desc.clone() })
        .y_desc(&p.y_desc)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .light_line_style(mesh_style())
        .draw()
        .map_err(s)?;
    chart.draw_series(pts.iter().map(|q| Circle::new(*q, 4, PALETTE[0].mix(0.7).filled()))).map_err(s)?;
    Ok(())
}

/// A perceptually ordered colour map (viridis, by a few anchor colours).
pub fn viridis(t: f64) -> RGBColor {
    const A: [(f64, f64, f64); 5] =
        [(68.0, 1.0, 84.0), (59.0, 82.0, 139.0), (33.0, 145.0, 140.0), (94.0, 201.0, 98.0), (253.0, 231.0, 37.0)];
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let x = t * (A.len() - 1) as f64;
    let i = (x.floor() as usize).min(A.len() - 2);
    let f = x - i as f64;
    let m = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
    RGBColor(m(A[i].0, A[i + 1].0), m(A[i].1, A[i + 1].1), m(A[i].2, A[i + 1].2))
}

fn draw_heat<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, h: &Heat) -> R {
    let (nx, ny) = (h.x_cats.len().max(1), h.y_cats.len().max(1));
    let mut chart = ChartBuilder::on(area)
        .caption(&h.title, ("sans-serif", 17))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(-0.5..nx as f64 - 0.5, -0.5..ny as f64 - 0.5)
        .map_err(s)?;
    let fx = |x: &f64| cat_label(&h.x_cats, *x);
    let fy = |y: &f64| cat_label(&h.y_cats, *y);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(nx)
        .y_labels(ny)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .x_desc(&h.x_desc)
        .y_desc(&h.y_desc)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .draw()
        .map_err(s)?;
    let (lo, hi) = h.scale.unwrap_or_else(|| range(h.cells.iter().flatten().copied(), 0.0));
    for (yi, row) in h.cells.iter().enumerate() {
        for (xi, v) in row.iter().enumerate() {
            let (x, y) = (xi as f64, yi as f64);
            let t = if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
            let t = if h.high_is_good { t } else { 1.0 - t };
            let fill = if v.is_finite() { viridis(t) } else { RGBColor(220, 220, 220) };
            chart.draw_series(std::iter::once(Rectangle::new([(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)], fill.filled()))).map_err(s)?;
            let text = if v.is_finite() { short(*v) } else { "–".into() };
            let color = if t > 0.6 { BLACK } else { WHITE };
            let style = TextStyle::from(("sans-serif", 15).into_font()).color(&color).pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Center,
            ));
            chart.draw_series(std::iter::once(Text::new(text, (x, y), style))).map_err(s)?;
        }
    }
    Ok(())
}

impl Figure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> R {
        root.fill(&WHITE).map_err(s)?;
        let body = root.titled(&self.title, ("sans-serif", 21)).map_err(s)?;
        let areas = body.split_evenly((self.rows.max(1), self.cols.max(1)));
        for (area, p) in areas.iter().zip(&self.panels) {
            match p {
                Panel::Lines(l) => draw_lines(area, l)?,
                Panel::Boxes(b) => draw_boxes(area, b)?,
                Panel::Scatter(q) => draw_scatter(area, q)?,
                Panel::Heat(h) => draw_heat(area, h)?,
                Panel::Note(t) => {
                    area.draw(&Text::new(t.as_str(), (20, 40), ("sans-serif", 16))).map_err(s)?;
                }
            }
        }
        root.present().map_err(s)
    }

    /// Writes `<out>/<name>.png` and `<out>/<name>.svg`.
    pub fn save(&self, out: &Path, name: &str) -> Result<Vec<PathBuf>, Error> {
        register_font();
        std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
        let size = (self.panel_size.0 * self.cols.max(1) as u32, self.panel_size.1 * self.rows.max(1) as u32 + 40);
        let png = out.join(format!("{name}.png"));
        let svg = out.join(format!("{name}.svg"));
        let fail = |p: &Path, e: String| Error::io(p, std::io::Error::other(e));
        {
            let root = BitMapBackend::new(&png, size).into_drawing_area();
            self.draw(&root).map_err(|e| fail(&png, e))?;
        }
        {
            let root = SVGBackend::new(&svg, size).into_drawing_area();
            self.draw(&root).map_err(|e| fail(&svg, e))?;
        }
        Ok(vec![png, svg])
    }
}
