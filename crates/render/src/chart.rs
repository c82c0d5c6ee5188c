//! Labelled charts drawn by `plotters` into a bitmap: grouped bars (push maps) and survival
//! strips (sweeps). Text is egui's bundled Ubuntu Light, the font of the rest of the pictures.

use std::sync::Once;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use tiny_skia::Pixmap;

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

/// The family every chart's text is set in.
const FONT: &str = "sans-serif";

/// Gives plotters the bundled font, once (it keeps fonts by family name).
fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is compiled in; a failure would leave the text out, not the chart.
        let _ = plotters::style::register_font(
            FONT,
            FontStyle::Normal,
            epaint_default_fonts::UBUNTU_LIGHT,
        );
    });
}

const INK: RGBColor = RGBColor(40, 44, 52);

fn series_color(i: usize) -> RGBColor {
    const RGB: [(u8, u8, u8); 4] = [(52, 101, 164), (230, 145, 56), (90, 160, 90), (170, 70, 70)];
    let (r, g, b) = RGB[i % RGB.len()];
    RGBColor(r, g, b)
}

fn text(size: f64) -> TextStyle<'static> {
    (FONT, size).into_font().color(&INK)
}

/// A plotters error as a missing picture.
fn drawn<T, E: std::error::Error>(r: Result<T, E>) -> Option<T> {
    r.ok()
}

/// Draws with `draw` on a white `width` x `height` RGB bitmap, then makes it a pixmap.
fn picture(
    width: u32,
    height: u32,
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> Option<()>,
) -> Option<Pixmap> {
    register_font();
    let mut rgb = vec![255u8; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area();
        draw(&root)?;
        drawn(root.present())?;
    }
    let mut pixmap = Pixmap::new(width, height)?;
    for (px, c) in pixmap
        .data_mut()
        .chunks_exact_mut(4)
        .zip(rgb.chunks_exact(3))
    {
        px.copy_from_slice(&[c[0], c[1], c[2], 255]);
    }
    Some(pixmap)
}

/// The chart's title and, under it, a key of coloured squares.
fn heading(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    title: &str,
    key: &[(&str, RGBColor)],
) -> Option<()> {
    drawn(area.draw(&Text::new(title.to_string(), (20, 12), text(30.0))))?;
    let mut x = 20;
    for (label, color) in key {
        drawn(area.draw(&Rectangle::new([(x, 52), (x + 12, 64)], color.filled())))?;
        drawn(area.draw(&Text::new(label.to_string(), (x + 18, 50), text(15.0))))?;
        let (w, _) = drawn(area.estimate_text_size(label, &text(15.0)))?;
        x += 18 + w as i32 + 24;
    }
    Some(())
}

/// Panels of grouped bars stacked vertically, sharing a y axis in `unit`; `series` names the
/// bars of each group (the key under the title).
pub fn bar_chart(
    title: &str,
    unit: &str,
    series: &[&str],
    panels: &[BarPanel],
    width: u32,
) -> Option<Pixmap> {
    let panel_h = 270;
    let top = 80;
    let height = top + panels.len() as u32 * panel_h + 10;
    let max = panels
        .iter()
        .flat_map(|p| {
            let bars = p.groups.iter().flat_map(|g| g.values.iter().copied());
            bars.chain(p.reference.as_ref().map(|r| r.high))
        })
        .fold(1.0, f64::max)
        * 1.05;
    picture(width, height, |root| {
        drawn(root.fill(&WHITE))?;
        let (head, body) = root.split_vertically(top);
        let key: Vec<(&str, RGBColor)> = series
            .iter()
            .enumerate()
            .map(|(i, s)| (*s, series_color(i)))
            .collect();
        heading(&head, title, &key)?;
        for (panel, area) in panels
            .iter()
            .zip(body.split_evenly((panels.len().max(1), 1)))
        {
            bar_panel(root, &area, panel, unit, series.len(), max)?;
        }
        Some(())
    })
}

/// The columns chart type.
type Columns<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A chart of `n` columns (x from 0 to `n`) and values from 0 to `max` on `area`, its y axis
/// described by `y_desc` with labels by `y_format`, the grid drawn.
fn columns<'a, 'b>(
    area: &'a DrawingArea<BitMapBackend<'b>, Shift>,
    caption: Option<String>,
    x_label_area: u32,
    n: usize,
    max: f64,
    y_desc: &str,
    y_format: &dyn Fn(&f64) -> String,
) -> Option<Columns<'a, 'b>> {
    let mut builder = ChartBuilder::on(area);
    if let Some(caption) = caption {
        builder.caption(caption, text(19.0));
    }
    let mut chart = drawn(
        builder
            .margin_right(20)
            .margin_bottom(8)
            .x_label_area_size(x_label_area)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..n as f64, 0.0..max),
    )?;
    drawn(
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(0)
            .y_labels(6)
            .y_label_formatter(y_format)
            .y_desc(y_desc)
            .label_style(text(14.0))
            .axis_desc_style(text(15.0))
            .light_line_style(WHITE)
            .bold_line_style(RGBColor(220, 224, 230))
            .draw(),
    )?;
    Some(chart)
}

/// Text centred under the x axis at `x`, `dy` pixels below it, drawn on the `root` whose
/// coordinates the chart's backend coordinates are.
fn label_under(
    root: &DrawingArea<BitMapBackend<'_>, Shift>,
    chart: &Columns<'_, '_>,
    x: f64,
    dy: i32,
    label: String,
    size: f64,
) -> Option<()> {
    let (px, py) = chart.backend_coord(&(x, 0.0));
    let style = text(size).pos(Pos::new(HPos::Center, VPos::Top));
    drawn(root.draw(&Text::new(label, (px, py + dy), style)))
}

fn bar_panel(
    root: &DrawingArea<BitMapBackend<'_>, Shift>,
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    panel: &BarPanel,
    unit: &str,
    series: usize,
    max: f64,
) -> Option<()> {
    let caption = match &panel.reference {
        Some(r) => format!("{}      grey band: {}", panel.title, r.label),
        None => panel.title.clone(),
    };
    let n = panel.groups.len().max(1);
    let mut chart = columns(area, Some(caption), 26, n, max, unit, &|v| {
        format!("{v:.0}")
    })?;
    if let Some(r) = &panel.reference {
        // At least a line's thickness, so that a single figure shows.
        let pad = max * 0.004;
        let band = Rectangle::new(
            [(0.0, r.low - pad), (n as f64, r.high + pad)],
            RGBColor(120, 120, 130).mix(0.3).filled(),
        );
        drawn(chart.draw_series(std::iter::once(band)))?;
    }
    let width = 0.8 / series.max(1) as f64;
    let bars = panel.groups.iter().enumerate().flat_map(|(gi, g)| {
        g.values.iter().enumerate().map(move |(si, v)| {
            let x = gi as f64 + 0.1 + si as f64 * width;
            Rectangle::new(
                [(x, 0.0), (x + width * 0.97, *v)],
                series_color(si).filled(),
            )
        })
    });
    drawn(chart.draw_series(bars))?;
    for (gi, g) in panel.groups.iter().enumerate() {
        label_under(root, &chart, gi as f64 + 0.5, 6, g.label.clone(), 14.0)?;
    }
    Some(())
}

/// A sweep: one column per value, its height the distance travelled, green if the walker
/// survived, red if it fell.
pub fn sweep_chart(
    title: &str,
    param: &str,
    points: &[(f64, f64, bool)],
    width: u32,
) -> Option<Pixmap> {
    let max = points.iter().map(|p| p.1.abs()).fold(1.0, f64::max) * 1.05;
    let n = points.len().max(1);
    picture(width, 380, |root| {
        drawn(root.fill(&WHITE))?;
        let (head, body) = root.split_vertically(80);
        heading(
            &head,
            title,
            &[("no fall", series_color(2)), ("fell", series_color(3))],
        )?;
        let every = n.div_ceil(12);
        let label = |x: &f64| {
            let i = x.floor() as usize;
            match points.get(i) {
                Some(p) if i.is_multiple_of(every) => format!("{}", p.0),
                _ => String::new(),
            }
        };
        let mut chart = columns(&body, None, 50, n, max, "distance (m)", &|v| format!("{v}"))?;
        let bars = points.iter().enumerate().map(|(i, p)| {
            let color = if p.2 {
                series_color(2)
            } else {
                series_color(3)
            };
            Rectangle::new(
                [(i as f64 + 0.05, 0.0), (i as f64 + 0.95, p.1.abs())],
                color.filled(),
            )
        });
        drawn(chart.draw_series(bars))?;
        for i in 0..points.len() {
            let at = i as f64 + 0.5;
            label_under(root, &chart, at, 6, label(&at), 14.0)?;
        }
        label_under(root, &chart, n as f64 * 0.5, 26, param.to_string(), 15.0)?;
        Some(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// How many pixels of `pixmap` have the colour `c`.
    fn count(pixmap: &Pixmap, c: RGBColor) -> usize {
        pixmap
            .data()
            .chunks_exact(4)
            .filter(|p| p[..3] == [c.0, c.1, c.2])
            .count()
    }

    #[test]
    fn a_bar_chart_draws_its_bars_band_and_text() {
        let panel = |reference| BarPanel {
            title: "0.2 s pushes".into(),
            reference,
            groups: vec![
                BarGroup {
                    label: "+0.00 s".into(),
                    values: vec![600.0, 300.0],
                },
                BarGroup {
                    label: "+0.10 s".into(),
                    values: vec![500.0, 0.0],
                },
            ],
        };
        let band = Reference {
            low: 280.0,
            high: 440.0,
            label: "the demo".into(),
        };
        let with = bar_chart("t", "N", &["f", "b"], &[panel(Some(band))], 600).expect("drawn");
        let without = bar_chart("t", "N", &["f", "b"], &[panel(None)], 600).expect("drawn");
        assert_eq!((with.width(), with.height()), (600, 360));
        // Both series' bars are drawn; the first series' bars are taller.
        let (first, second) = (count(&with, series_color(0)), count(&with, series_color(1)));
        assert!(first > 2 * second && second > 1000, "{first} {second}");
        // The band changes pixels the bars leave; text is drawn in the ink colour's shades.
        assert_ne!(with.data(), without.data());
        let dark = with
            .data()
            .chunks_exact(4)
            .filter(|p| p[0] < 100 && p[1] < 100 && p[2] < 100)
            .count();
        assert!(dark > 500, "{dark} dark pixels of text and axes");
    }

    #[test]
    fn a_sweep_chart_colours_falls_red() {
        let points = [(-1.0, 2.0, false), (0.0, 10.0, true), (1.0, 9.0, true)];
        let chart = sweep_chart("sweep", "terrain.angle_deg", &points, 400).expect("drawn");
        let (green, red) = (
            count(&chart, series_color(2)),
            count(&chart, series_color(3)),
        );
        assert!(green > 8 * red && red > 100, "{green} {red}");
    }
}
