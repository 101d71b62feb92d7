//! `chauffeur characterize COCKPIT.toml --out DIR`: every mechanism's measured characteristic
//! as CSV and as a PNG plot.

use crate::output::{self, Failure};
use chauffeur_physics::characterize::{characterize, Curve};
use chauffeur_physics::cockpit::load_cockpit;
use plotters::prelude::*;
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

pub fn run(cockpit_path: &Path, out: &Path) -> Result<ExitCode, Failure> {
    let cockpit = load_cockpit(cockpit_path).map_err(|e| Failure::Message(e.to_string()))?;
    std::fs::create_dir_all(out)
        .map_err(|e| Failure::Message(format!("cannot create {}: {e}", out.display())))?;
    // The plots' text: DejaVu Sans, embedded (no system fonts needed).
    plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
        .map_err(|_| Failure::Message("the embedded font could not be loaded".into()))?;
    let stdout = std::io::stdout();
    let mut stdout = stdout.lock();
    for curve in characterize(&cockpit) {
        let csv = out.join(format!("{}.csv", curve.name));
        write_csv(&csv, &curve)
            .map_err(|e| Failure::Message(format!("cannot write {}: {e}", csv.display())))?;
        let png = out.join(format!("{}.png", curve.name));
        plot(&png, &curve)
            .map_err(|e| Failure::Message(format!("cannot draw {}: {e}", png.display())))?;
        output::line(
            &mut stdout,
            &format!(
                "{} ({} points): {} and {}",
                curve.name,
                curve.points.len(),
                csv.display(),
                png.display()
            ),
        )?;
    }
    Ok(ExitCode::SUCCESS)
}

fn write_csv(path: &Path, curve: &Curve) -> std::io::Result<()> {
    let mut file = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(file, "{},{}", curve.x_label, curve.y_label)?;
    for (x, y) in &curve.points {
        writeln!(file, "{x:.6},{y:.6}")?;
    }
    file.flush()
}

fn plot(path: &Path, curve: &Curve) -> Result<(), Box<dyn std::error::Error>> {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in &curve.points {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let pad = |lo: f64, hi: f64| {
        let span = (hi - lo).abs().max(1e-6);
        (lo - 0.05 * span, hi + 0.05 * span)
    };
    let (x0, x1) = pad(x0, x1);
    let (y0, y1) = pad(y0, y1);
    let root = BitMapBackend::new(path, (800, 500)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(curve.name.replace('_', " "), ("sans-serif", 24))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(curve.x_label)
        .y_desc(curve.y_label)
        .label_style(("sans-serif", 14))
        .draw()?;
    chart.draw_series(LineSeries::new(curve.points.iter().copied(), &BLUE))?;
    root.present()?;
    Ok(())
}
