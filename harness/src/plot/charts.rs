//! The line charts of `chauffeur plot`, drawn into memory as PNG bytes: series over time (the
//! wheel's angle against its reference, the squeeze, the pedals), a path in a plane (the
//! lever in its gate) and one panel per joint against its limits.
//!
//! Not here: what is read (`read.rs`) or the timeline (`timeline.rs`).

use plotters::coord::Shift;
use plotters::prelude::*;

/// What drawing returns: plotters' errors are boxed (their type names the backend).
pub type DrawResult<T> = Result<T, Box<dyn std::error::Error>>;

/// One named line: points, broken where a value is `NaN` (an empty cell).
#[derive(Debug, Clone)]
pub struct Series {
    /// The legend's label.
    pub name: String,
    /// Its colour.
    pub color: RGBColor,
    /// `(x, y)` in order.
    pub points: Vec<(f64, f64)>,
}

impl Series {
    /// A series of `y` over `x`, row by row.
    pub fn of(name: impl Into<String>, color: RGBColor, x: &[f64], y: &[f64]) -> Series {
        Series {
            name: name.into(),
            color,
            points: x.iter().copied().zip(y.iter().copied()).collect(),
        }
    }

    /// The runs of finite points.
    fn segments(&self) -> Vec<Vec<(f64, f64)>> {
        let mut segments = Vec::new();
        let mut current = Vec::new();
        for &(x, y) in &self.points {
            if x.is_finite() && y.is_finite() {
                current.push((x, y));
            } else if !current.is_empty() {
                segments.push(std::mem::take(&mut current));
            }
        }
        if !current.is_empty() {
            segments.push(current);
        }
        segments
    }
}

/// The lines' width, pixels: plotters drops the steepest pieces of wider lines (a lever
/// moving along a slot, a force's jump), so every line is one pixel.
const LINE_PX: u32 = 1;

/// The colours of successive series.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

/// A chart's words.
#[derive(Debug, Clone, Copy)]
pub struct Labels<'a> {
    /// Its caption.
    pub title: &'a str,
    /// The x axis.
    pub x: &'a str,
    /// The y axis.
    pub y: &'a str,
}

/// The range covering every finite value of `values` and `extra`, padded by 5 % (a span of
/// at least `min_span`).
fn range(values: impl Iterator<Item = f64>, min_span: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = (hi - lo).max(min_span);
    let mid = (hi + lo) / 2.0;
    (mid - 0.55 * span, mid + 0.55 * span)
}

/// Encodes an RGB buffer as PNG, with the settings plotters' own file writer used (fast
/// compression, adaptive filtering), so the plots are the bytes they were when plotters wrote
/// them through the `image` crate, which the project no longer builds.
pub fn png(pixels: &[u8], size: (u32, u32)) -> DrawResult<Vec<u8>> {
    let mut bytes = Vec::new();
    let mut encoder = ::png::Encoder::new(&mut bytes, size.0, size.1);
    encoder.set_color(::png::ColorType::Rgb);
    encoder.set_depth(::png::BitDepth::Eight);
    encoder.set_compression(::png::Compression::Fast);
    encoder.set_filter(::png::FilterType::Sub);
    encoder.set_adaptive_filter(::png::AdaptiveFilterType::Adaptive);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(pixels)?;
    writer.finish()?;
    Ok(bytes)
}

/// Draws into a fresh white `size` canvas and returns it as PNG.
pub fn render(
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> DrawResult<()>,
) -> DrawResult<Vec<u8>> {
    let mut pixels = vec![255u8; (size.0 * size.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
    }
    png(&pixels, size)
}

/// Series against x on one chart, with a legend; `note` (if any) under the caption.
pub fn lines(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    labels: Labels<'_>,
    series: &[Series],
    min_y_span: f64,
) -> DrawResult<()> {
    let (x0, x1) = range(
        series.iter().flat_map(|s| s.points.iter().map(|p| p.0)),
        1e-3,
    );
    let (y0, y1) = range(
        series.iter().flat_map(|s| s.points.iter().map(|p| p.1)),
        min_y_span,
    );
    let mut chart = ChartBuilder::on(area)
        .caption(labels.title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(labels.x)
        .y_desc(labels.y)
        .label_style(("sans-serif", 14))
        .draw()?;
    for s in series {
        let (color, width) = (s.color, LINE_PX);
        let mut first = true;
        for segment in s.segments() {
            let drawn = chart.draw_series(LineSeries::new(segment, color.stroke_width(width)))?;
            if first {
                drawn.label(s.name.clone()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(width))
                });
                first = false;
            }
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()?;
    Ok(())
}

/// A path in a plane (x against y, both series' coordinates), its start and end marked.
pub fn path(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    labels: Labels<'_>,
    points: &[(f64, f64)],
    min_span: f64,
    guides: &[f64],
) -> DrawResult<()> {
    let (x0, x1) = range(points.iter().map(|p| p.0), min_span);
    let (y0, y1) = range(
        points.iter().map(|p| p.1).chain(guides.iter().copied()),
        min_span,
    );
    let mut chart = ChartBuilder::on(area)
        .caption(labels.title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(labels.x)
        .y_desc(labels.y)
        .label_style(("sans-serif", 14))
        .draw()?;
    // The guides (lane lines) across the whole width under the path: the outer two black,
    // those between grey, each two pixels (a horizontal line has no steep piece to drop).
    for (k, &y) in guides.iter().enumerate() {
        let outer = k == 0 || k + 1 == guides.len();
        let color = if outer {
            BLACK
        } else {
            RGBColor(120, 120, 120)
        };
        chart.draw_series(LineSeries::new([(x0, y), (x1, y)], color.stroke_width(2)))?;
    }
    // Consecutive equal points dropped: a held lever repeats its point for seconds, and
    // plotters' wide lines come out wrong on zero-length pieces.
    let mut kept: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    for &p in points {
        if kept.last() != Some(&p) {
            kept.push(p);
        }
    }
    let series = Series {
        name: String::new(),
        color: PALETTE[0],
        points: kept,
    };
    for segment in series.segments() {
        chart.draw_series(LineSeries::new(segment, PALETTE[0].stroke_width(LINE_PX)))?;
    }
    let finite: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    if let (Some(&start), Some(&end)) = (finite.first(), finite.last()) {
        // The start a ring round the end's dot: a run often ends where it started.
        chart
            .draw_series([Circle::new(start, 9, PALETTE[2].stroke_width(3))])?
            .label("start")
            .legend(|(x, y)| Circle::new((x + 9, y), 5, PALETTE[2].stroke_width(2)));
        chart
            .draw_series([Circle::new(end, 6, PALETTE[3].filled())])?
            .label("end")
            .legend(|(x, y)| Circle::new((x + 9, y), 5, PALETTE[3].filled()));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()?;
    }
    Ok(())
}

/// One joint's angle over time, degrees, and its limits if known.
#[derive(Debug, Clone)]
pub struct JointPanel {
    /// The joint's name.
    pub name: String,
    /// `(time_s, angle_deg)`.
    pub points: Vec<(f64, f64)>,
    /// Its lower and upper limits, degrees.
    pub limits_deg: Option<(f64, f64)>,
}

/// One panel per joint, stacked, each with its limits drawn as red lines (the range shows
/// both limits and the angles).
pub fn joint_panels(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    title: &str,
    panels: &[JointPanel],
) -> DrawResult<()> {
    let area = area.titled(title, ("sans-serif", 22))?;
    let rows = area.split_evenly((panels.len().max(1), 1));
    for (panel, cell) in panels.iter().zip(rows.iter()) {
        let limits = panel
            .limits_deg
            .map_or_else(Vec::new, |(lo, hi)| vec![lo, hi]);
        let (x0, x1) = range(panel.points.iter().map(|p| p.0), 1e-3);
        let (y0, y1) = range(
            panel
                .points
                .iter()
                .map(|p| p.1)
                .chain(limits.iter().copied()),
            1.0,
        );
        let mut chart = ChartBuilder::on(cell)
            .margin(6)
            .x_label_area_size(24)
            .y_label_area_size(56)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .y_desc(format!("{} °", panel.name))
            .label_style(("sans-serif", 12))
            .x_labels(8)
            .y_labels(4)
            .draw()?;
        for limit in &limits {
            chart.draw_series(LineSeries::new(
                [(x0, *limit), (x1, *limit)],
                PALETTE[3].stroke_width(1),
            ))?;
        }
        let series = Series {
            name: panel.name.clone(),
            color: PALETTE[0],
            points: panel.points.clone(),
        };
        for segment in series.segments() {
            chart.draw_series(LineSeries::new(segment, PALETTE[0].stroke_width(LINE_PX)))?;
        }
    }
    Ok(())
}
