//! Simple labelled charts: grouped bars (push maps) and survival strips (sweeps).

use tiny_skia::{Color, Paint, Pixmap, Rect, Transform};

use crate::font::{draw_text, text_width};

/// One group of bars: a label under the group, and one value per series.
#[derive(Clone, Debug, PartialEq)]
pub struct BarGroup {
    /// Label under the group.
    pub label: String,
    /// One value per series.
    pub values: Vec<f64>,
}

/// A range of values to compare the bars with (another study's figures), drawn as a band
/// across the panel with its label.
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    /// Lowest value, in the chart's unit.
    pub low: f64,
    /// Highest value, in the chart's unit.
    pub high: f64,
    /// What it is, drawn over the band.
    pub label: String,
}

/// One panel of a bar chart.
#[derive(Clone, Debug, PartialEq)]
pub struct BarPanel {
    /// Title above the panel.
    pub title: String,
    /// A band to compare the bars with, if any.
    pub reference: Option<Reference>,
    /// The groups, left to right.
    pub groups: Vec<BarGroup>,
}

fn ink() -> Color {
    Color::from_rgba8(40, 44, 52, 255)
}

fn reference_color() -> Color {
    Color::from_rgba8(120, 120, 130, 80)
}

fn grid() -> Color {
    Color::from_rgba8(220, 224, 230, 255)
}

fn series_color(i: usize) -> Color {
    const RGB: [(u8, u8, u8); 4] = [(52, 101, 164), (230, 145, 56), (90, 160, 90), (170, 70, 70)];
    let (r, g, b) = RGB[i % RGB.len()];
    Color::from_rgba8(r, g, b, 255)
}

fn rect(pixmap: &mut Pixmap, x: f32, y: f32, w: f32, h: f32, color: Color) {
    let mut paint = Paint::default();
    paint.set_color(color);
    if let Some(r) = Rect::from_xywh(x, y, w.max(0.5), h.max(0.5)) {
        pixmap.fill_rect(r, &paint, Transform::identity(), None);
    }
}

/// Horizontal grid lines with their values every `step` from 0 to `ymax`, the plot spanning
/// `plot_h` px up from `base`.
fn y_axis(pm: &mut Pixmap, left: f32, plot_w: f32, base: f32, plot_h: f32, ymax: f64, step: f64) {
    let mut v = 0.0;
    while v <= ymax + 1e-9 {
        let y = base - (v / ymax) as f32 * plot_h;
        rect(pm, left, y, plot_w, 1.0, grid());
        let label = format!("{v:.0}");
        draw_text(
            pm,
            &label,
            left - 8.0 - text_width(&label, 1.5),
            y - 5.0,
            1.5,
            ink(),
        );
        v += step;
    }
}

fn nice_step(max: f64) -> f64 {
    let raw = max / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(mag * 10.0)
}

/// Panels of grouped bars stacked vertically, sharing a y axis in `unit`; `series` names the
/// bars of each group (legend).
pub fn bar_chart(
    title: &str,
    unit: &str,
    series: &[&str],
    panels: &[BarPanel],
    width: u32,
) -> Option<Pixmap> {
    let panel_h = 220.0;
    let top = 70.0;
    let height = (top + panels.len() as f32 * (panel_h + 50.0) + 20.0) as u32;
    let mut pm = Pixmap::new(width, height)?;
    pm.fill(Color::WHITE);
    draw_text(&mut pm, title, 20.0, 16.0, 3.0, ink());
    let mut lx = 20.0;
    for (i, s) in series.iter().enumerate() {
        rect(&mut pm, lx, 54.0, 12.0, 12.0, series_color(i));
        draw_text(&mut pm, s, lx + 18.0, 56.0, 1.5, ink());
        lx += 18.0 + text_width(s, 1.5) + 24.0;
    }
    let max = panels
        .iter()
        .flat_map(|p| {
            let bars = p.groups.iter().flat_map(|g| g.values.iter().copied());
            bars.chain(p.reference.as_ref().map(|r| r.high))
        })
        .fold(1.0, f64::max);
    let step = nice_step(max);
    let ymax = (max / step).ceil() * step;
    let left = 80.0;
    let plot_w = width as f32 - left - 20.0;
    for (pi, panel) in panels.iter().enumerate() {
        let y0 = top + 20.0 + pi as f32 * (panel_h + 50.0);
        draw_text(&mut pm, &panel.title, left, y0, 2.0, ink());
        let base = y0 + 20.0 + panel_h;
        let to_y = |v: f64| base - (v / ymax) as f32 * panel_h;
        y_axis(&mut pm, left, plot_w, base, panel_h, ymax, step);
        draw_text(&mut pm, unit, 10.0, y0 + 20.0, 1.5, ink());
        if let Some(r) = &panel.reference {
            // At least 3 px thick, so that a single figure shows as a line.
            let (hi, lo) = (to_y(r.high), to_y(r.low));
            let (y, h) = (hi.min(lo - 3.0), (lo - hi).max(3.0));
            rect(&mut pm, left, y, plot_w, h, reference_color());
        }
        let n = panel.groups.len().max(1) as f32;
        let group_w = plot_w / n;
        for (gi, g) in panel.groups.iter().enumerate() {
            let gx = left + gi as f32 * group_w;
            let bar_w = (group_w * 0.8) / g.values.len().max(1) as f32;
            for (si, value) in g.values.iter().enumerate() {
                let y = to_y(*value);
                rect(
                    &mut pm,
                    gx + group_w * 0.1 + si as f32 * bar_w,
                    y,
                    bar_w - 2.0,
                    base - y,
                    series_color(si),
                );
            }
            let lw = text_width(&g.label, 1.5);
            draw_text(
                &mut pm,
                &g.label,
                gx + 0.5 * group_w - 0.5 * lw,
                base + 6.0,
                1.5,
                ink(),
            );
        }
        if let Some(r) = &panel.reference {
            // The band's key on the title's line, clear of the bars.
            let lw = text_width(&r.label, 1.5);
            let x = left + plot_w - lw;
            rect(&mut pm, x - 20.0, y0 + 2.0, 14.0, 12.0, reference_color());
            draw_text(&mut pm, &r.label, x, y0 + 2.0, 1.5, ink());
        }
        rect(&mut pm, left, base, plot_w, 1.5, ink());
    }
    Some(pm)
}

/// A sweep: one column per value, its height the distance travelled, green if the walker
/// survived, red if it fell.
pub fn sweep_chart(
    title: &str,
    param: &str,
    points: &[(f64, f64, bool)],
    width: u32,
) -> Option<Pixmap> {
    let height = 360;
    let mut pm = Pixmap::new(width, height)?;
    pm.fill(Color::WHITE);
    draw_text(&mut pm, title, 20.0, 16.0, 3.0, ink());
    let left = 80.0;
    let base = height as f32 - 50.0;
    let plot_h = base - 70.0;
    let plot_w = width as f32 - left - 20.0;
    let max = points.iter().map(|p| p.1.abs()).fold(1.0, f64::max);
    let step = nice_step(max);
    let ymax = (max / step).ceil() * step;
    y_axis(&mut pm, left, plot_w, base, plot_h, ymax, step);
    draw_text(&mut pm, "m", 10.0, 70.0, 1.5, ink());
    let n = points.len().max(1) as f32;
    let w = plot_w / n;
    let every = ((n / 12.0).ceil() as usize).max(1);
    for (i, (value, distance, survived)) in points.iter().enumerate() {
        let h = (distance.abs() / ymax) as f32 * plot_h;
        let color = if *survived {
            series_color(2)
        } else {
            series_color(3)
        };
        rect(
            &mut pm,
            left + i as f32 * w + 1.0,
            base - h,
            w - 2.0,
            h,
            color,
        );
        if i % every == 0 {
            let label = format!("{value}");
            draw_text(
                &mut pm,
                &label,
                left + (i as f32 + 0.5) * w - 0.5 * text_width(&label, 1.5),
                base + 6.0,
                1.5,
                ink(),
            );
        }
    }
    rect(&mut pm, left, base, plot_w, 1.5, ink());
    let caption = format!("{param}   green: no fall   red: fell");
    draw_text(&mut pm, &caption, left, base + 24.0, 1.5, ink());
    Some(pm)
}
