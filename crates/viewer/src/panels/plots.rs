//! The plots of the last seconds: the centre of mass's speed against the commanded one, and
//! the watched joint's angle, servo target and torque, against time in seconds.

use std::ops::RangeInclusive;

use eframe::egui::{self, Color32};
use egui_plot::{GridMark, Line, Plot, PlotPoints};

use crate::sim::{HistoryPoint, Sim};

/// Plots the simulation's history; holds nothing (the watched joint is the simulation's).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Plots;

/// One plotted series: its name, colour and value.
struct Series {
    name: &'static str,
    color: Color32,
    value: fn(&HistoryPoint) -> f64,
}

/// One plot: its id, the series, and the smallest y span it shows (so that it does not zoom
/// into the noise of a steady value), in the series' unit.
struct Chart {
    id: &'static str,
    unit: &'static str,
    series: &'static [Series],
    min_span: f64,
}

const RED: Color32 = Color32::from_rgb(230, 90, 80);
const BLUE: Color32 = Color32::from_rgb(90, 150, 240);
const GREY: Color32 = Color32::from_rgb(180, 180, 180);

/// The three plots.
const CHARTS: [Chart; 3] = [
    Chart {
        id: "speed",
        unit: "m/s",
        series: &[
            Series {
                name: "centre of mass",
                color: RED,
                value: |p| p.speed,
            },
            Series {
                name: "commanded",
                color: GREY,
                value: |p| p.commanded,
            },
        ],
        min_span: 0.5,
    },
    Chart {
        id: "angle",
        unit: "rad",
        series: &[
            Series {
                name: "angle",
                color: RED,
                value: |p| p.angle,
            },
            Series {
                name: "servo target",
                color: BLUE,
                value: |p| p.target,
            },
        ],
        min_span: 0.4,
    },
    Chart {
        id: "torque",
        unit: "N m",
        series: &[Series {
            name: "torque",
            color: RED,
            value: |p| p.torque,
        }],
        min_span: 20.0,
    },
];

/// A tick label rounded to the grid's step: as many decimals as the step needs, no more.
#[must_use]
pub fn tick_label(mark: GridMark) -> String {
    let decimals = if mark.step_size >= 1.0 {
        0
    } else {
        (-mark.step_size.log10()).ceil().clamp(0.0, 6.0) as usize
    };
    let value = if mark.value.abs() < 0.5 * mark.step_size {
        0.0
    } else {
        mark.value
    };
    format!("{value:.decimals$}")
}

/// The y range a chart shows: the data's, widened about its middle to at least `min_span`.
#[must_use]
pub fn y_range(values: impl Iterator<Item = f64>, min_span: f64) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold(None, |acc: Option<(f64, f64)>, v| {
            Some(acc.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))))
        })?;
    let pad = 0.5 * (min_span - (hi - lo)).max(0.0);
    Some((lo - pad, hi + pad))
}

impl Plots {
    /// The joint choice and the three plots, sized to the space given.
    pub fn ui(&mut self, ui: &mut egui::Ui, sim: &mut Sim) {
        let joints: Vec<String> = sim
            .walker
            .biped()
            .character()
            .joints
            .iter()
            .map(|j| j.name.clone())
            .collect();
        ui.horizontal(|ui| {
            ui.label("Plotted joint:");
            let current = joints.get(sim.watched_joint).cloned().unwrap_or_default();
            let mut chosen = sim.watched_joint;
            egui::ComboBox::from_id_salt("watched")
                .selected_text(current)
                .show_ui(ui, |ui| {
                    for (i, name) in joints.iter().enumerate() {
                        ui.selectable_value(&mut chosen, i, name.as_str());
                    }
                });
            sim.watch_joint(chosen);
        });
        let width = (ui.available_width() / 3.0 - 8.0).max(100.0);
        let height = (ui.available_height() - 26.0).max(80.0);
        ui.horizontal(|ui| {
            for chart in &CHARTS {
                ui.vertical(|ui| {
                    chart_ui(ui, chart, &sim.history, width, height);
                });
            }
        });
    }
}

/// One chart: its key above it (off the curves), then the plot.
fn chart_ui(
    ui: &mut egui::Ui,
    chart: &Chart,
    history: &std::collections::VecDeque<HistoryPoint>,
    width: f32,
    height: f32,
) {
    ui.horizontal(|ui| {
        for s in chart.series {
            ui.colored_label(s.color, s.name);
        }
        ui.label(format!("({})", chart.unit));
    });
    let values = chart
        .series
        .iter()
        .flat_map(|s| history.iter().map(s.value));
    let mut plot = Plot::new(chart.id)
        .width(width)
        .height(height)
        .x_axis_label("time (s)")
        .x_axis_formatter(|mark: GridMark, _: &RangeInclusive<f64>| tick_label(mark))
        .y_axis_formatter(|mark: GridMark, _: &RangeInclusive<f64>| tick_label(mark))
        .allow_scroll(false);
    if let Some((lo, hi)) = y_range(values, chart.min_span) {
        plot = plot.include_y(lo).include_y(hi);
    }
    plot.show(ui, |p| {
        for s in chart.series {
            let points: PlotPoints = history
                .iter()
                .filter(|h| (s.value)(h).is_finite())
                .map(|h| [h.t, (s.value)(h)])
                .collect();
            p.line(Line::new(s.name, points).color(s.color));
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mark(value: f64, step_size: f64) -> GridMark {
        GridMark { value, step_size }
    }

    #[test]
    fn tick_labels_are_rounded_to_the_grid() {
        assert_eq!(tick_label(mark(1.040855276830417, 0.01)), "1.04");
        assert_eq!(tick_label(mark(-0.000000000001, 0.1)), "0.0");
        assert_eq!(tick_label(mark(250.0, 50.0)), "250");
        assert_eq!(tick_label(mark(0.25, 0.05)), "0.25");
    }

    #[test]
    fn a_steady_value_is_not_zoomed_into_its_noise() {
        let noise = [1.0400, 1.0401, 1.0399, 1.0402];
        let (lo, hi) = y_range(noise.iter().copied(), 0.5).expect("range");
        assert!((hi - lo - 0.5).abs() < 1e-12 && lo < 1.0399 && hi > 1.0402);
        let wide = [0.0, 2.0, f64::NAN];
        assert_eq!(y_range(wide.iter().copied(), 0.5), Some((0.0, 2.0)));
        assert_eq!(y_range([f64::NAN].iter().copied(), 0.5), None);
    }
}
