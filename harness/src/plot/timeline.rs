//! The timeline of `chauffeur plot`: one row per limb (and one for events, which no limb does),
//! a bar per action from its start to its end coloured by its control (a synchronized group's
//! bar in each of its limbs' rows), an action still running when the run stopped drawn to the
//! end with a red edge, and each fault a red line at its time. It shows the asynchronous
//! execution at a glance: which limbs work at once, and where they wait.
//!
//! [`Timeline::of`] is the model (tested as data); [`draw`] draws it.

use super::charts::{DrawResult, PALETTE};
use super::read::{Fault, TraceData};
use chauffeur_interpreter::action::{Control, Limb};
use plotters::coord::Shift;
use plotters::prelude::*;

/// The name of the row of actions no limb does.
pub const EVENTS_ROW: &str = "events";

/// One action in one row.
#[derive(Debug, Clone, PartialEq)]
pub struct Bar {
    /// When it started, s.
    pub start_s: f64,
    /// When it ended, s (the run's end for one still running).
    pub end_s: f64,
    /// Whether the run stopped while it ran.
    pub unfinished: bool,
    /// Its terminals, joined with `+`, without their control's prefix.
    pub label: String,
    /// The control it works (its colour).
    pub control: String,
}

/// The timeline's rows and marks.
#[derive(Debug, Clone, PartialEq)]
pub struct Timeline {
    /// `(row name, bars)`: the limbs in [`Limb::ALL`] order, then [`EVENTS_ROW`].
    pub rows: Vec<(String, Vec<Bar>)>,
    /// The faults, at their times.
    pub faults: Vec<Fault>,
    /// The run's end, s (the last signals row).
    pub end_s: f64,
}

impl Timeline {
    /// The timeline of a trace.
    pub fn of(data: &TraceData) -> Timeline {
        let end_s = data.signals.time().last().copied().unwrap_or(0.0);
        let mut rows: Vec<(String, Vec<Bar>)> = Limb::ALL
            .iter()
            .map(|l| (l.as_str().to_string(), Vec::new()))
            .chain(std::iter::once((EVENTS_ROW.to_string(), Vec::new())))
            .collect();
        for action in &data.actions {
            let bar = Bar {
                start_s: action.start_s,
                end_s: action.end_s.unwrap_or(end_s).max(action.start_s),
                unfinished: action.end_s.is_none(),
                label: action
                    .terminals
                    .iter()
                    .map(|t| t.rsplit('.').next().unwrap_or(t))
                    .collect::<Vec<_>>()
                    .join("+"),
                control: action.control.clone(),
            };
            let targets: Vec<&str> = if action.limbs.is_empty() {
                vec![EVENTS_ROW]
            } else {
                action.limbs.iter().map(String::as_str).collect()
            };
            for target in targets {
                // A limb the interpreter does not name goes to its own row, at the end.
                match rows.iter_mut().find(|(name, _)| name == target) {
                    Some((_, bars)) => bars.push(bar.clone()),
                    None => rows.push((target.to_string(), vec![bar.clone()])),
                }
            }
        }
        Timeline {
            rows,
            faults: data.faults.clone(),
            end_s,
        }
    }
}

/// A control's colour (its place in [`Control::ALL`]; grey for a name it lacks).
fn control_color(control: &str) -> RGBColor {
    Control::ALL
        .iter()
        .position(|c| c.as_str() == control)
        .map_or(PALETTE[7], |i| PALETTE[i % 7])
}

/// Draws `timeline` on `area`.
pub fn draw(area: &DrawingArea<BitMapBackend<'_>, Shift>, timeline: &Timeline) -> DrawResult<()> {
    let n = timeline.rows.len();
    // Room past the run's end for the legend, which would hide bars anywhere else.
    let x1 = timeline.end_s.max(1e-3) * 1.16;
    let mut chart = ChartBuilder::on(area)
        .caption(
            "timeline: a bar per action, one row per limb",
            ("sans-serif", 22),
        )
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(96)
        .build_cartesian_2d(0.0..x1, 0.0..n as f64)?;
    let names: Vec<String> = timeline.rows.iter().map(|(name, _)| name.clone()).collect();
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_labels(n * 2 + 1)
        .y_label_formatter(&|y: &f64| {
            // Row i spans [n-1-i, n-i]: its label at the middle.
            let from_top = n as f64 - y - 0.5;
            let i = from_top.round();
            if (from_top - i).abs() < 0.05 && i >= 0.0 && (i as usize) < names.len() {
                names[i as usize].clone()
            } else {
                String::new()
            }
        })
        .disable_y_mesh()
        .label_style(("sans-serif", 14))
        .draw()?;
    for (i, (_, bars)) in timeline.rows.iter().enumerate() {
        let (y0, y1) = ((n - 1 - i) as f64 + 0.15, (n - i) as f64 - 0.15);
        for bar in bars {
            let color = control_color(&bar.control);
            chart.draw_series([Rectangle::new(
                [(bar.start_s, y0), (bar.end_s, y1)],
                color.mix(0.75).filled(),
            )])?;
            let edge = if bar.unfinished { PALETTE[3] } else { BLACK };
            chart.draw_series([Rectangle::new(
                [(bar.start_s, y0), (bar.end_s, y1)],
                edge.stroke_width(if bar.unfinished { 3 } else { 1 }),
            )])?;
        }
        // The labels of bars wide enough for them (about 7 px a character).
        let plot_width = f64::from(area.dim_in_pixel().0) - 120.0;
        for bar in bars {
            let pixels = (bar.end_s - bar.start_s) / x1 * plot_width;
            if pixels > 7.0 * bar.label.len() as f64 + 4.0 {
                chart.draw_series([Text::new(
                    bar.label.clone(),
                    (bar.start_s, (y0 + y1) / 2.0),
                    ("sans-serif", 12).into_font().color(&BLACK),
                )])?;
            }
        }
    }
    for fault in &timeline.faults {
        chart
            .draw_series(LineSeries::new(
                [(fault.time_s, 0.0), (fault.time_s, n as f64)],
                PALETTE[3].stroke_width(3),
            ))?
            .label("fault")
            .legend(|(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], PALETTE[3].stroke_width(3))
            });
    }
    // The legend: each control drawn, and the faults.
    for control in Control::ALL {
        let name = control.as_str();
        if timeline
            .rows
            .iter()
            .any(|(_, bars)| bars.iter().any(|b| b.control == name))
        {
            let color = control_color(name);
            chart
                .draw_series(std::iter::empty::<Rectangle<(f64, f64)>>())?
                .label(name)
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 18, y + 5)], color.mix(0.75).filled())
                });
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .draw()?;
    Ok(())
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::plot::read::{Action, Signals};

    fn action(
        terminals: &[&str],
        limbs: &[&str],
        control: &str,
        start: f64,
        end: Option<f64>,
    ) -> Action {
        Action {
            terminals: terminals.iter().map(|s| s.to_string()).collect(),
            limbs: limbs.iter().map(|s| s.to_string()).collect(),
            control: control.into(),
            start_s: start,
            end_s: end,
            fault: None,
        }
    }

    #[test]
    fn a_group_is_a_bar_in_each_limbs_row_and_an_unfinished_action_runs_to_the_end() {
        let data = TraceData {
            signals: Signals {
                names: vec!["time_s".into()],
                columns: vec![vec![0.0, 1.0, 2.5]],
            },
            actions: vec![
                action(
                    &["wheel.LWL", "wheel.RWL"],
                    &["left_hand", "right_hand"],
                    "wheel",
                    0.0,
                    Some(1.0),
                ),
                action(&["brake.BP"], &["right_foot"], "brake", 0.5, None),
                action(&["WorkWithLever"], &[], "lever", 1.0, Some(1.0)),
            ],
            faults: vec![Fault {
                time_s: 2.5,
                what: "at 2.500 s, brake.BP: stuck".into(),
            }],
            road: None,
        };
        let timeline = Timeline::of(&data);
        let names: Vec<&str> = timeline.rows.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            [
                "left_hand",
                "right_hand",
                "left_foot",
                "right_foot",
                "events"
            ]
        );
        let row = |name: &str| &timeline.rows.iter().find(|(n, _)| n == name).unwrap().1;
        assert_eq!(row("left_hand")[0].label, "LWL+RWL");
        assert_eq!(row("left_hand"), row("right_hand"));
        assert!(row("left_foot").is_empty());
        let brake = &row("right_foot")[0];
        assert!(brake.unfinished);
        assert_eq!((brake.start_s, brake.end_s), (0.5, 2.5));
        assert_eq!(row("events").len(), 1);
        assert_eq!(timeline.faults.len(), 1);
        assert_eq!(timeline.end_s, 2.5);
    }
}
