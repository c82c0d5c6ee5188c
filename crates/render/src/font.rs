//! Text in pictures (chart titles and labels, distance marks, filmstrip times): Ubuntu Light,
//! the font egui bundles (`epaint_default_fonts`), rasterised by `ab_glyph` with anti-aliasing.
//!
//! `size` keeps the scale of the labels' layout: text is `TEXT_HEIGHT * size` pixels high.

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use tiny_skia::{Color, Pixmap, PremultipliedColorU8};

/// Pixels of font size per unit of `size`.
const TEXT_HEIGHT: f32 = 9.0;

fn font() -> Option<FontRef<'static>> {
    FontRef::try_from_slice(epaint_default_fonts::UBUNTU_LIGHT).ok()
}

/// Width (px) of `text` drawn at `size`.
#[must_use]
pub fn text_width(text: &str, size: f32) -> f32 {
    let Some(font) = font() else { return 0.0 };
    let scaled = font.as_scaled(PxScale::from(TEXT_HEIGHT * size));
    let mut width = 0.0;
    let mut last = None;
    for ch in text.chars() {
        let id = scaled.glyph_id(ch);
        if let Some(prev) = last {
            width += scaled.kern(prev, id);
        }
        width += scaled.h_advance(id);
        last = Some(id);
    }
    width
}

/// Draws `text` with its top-left corner at (x, y) (px), in `color`.
pub fn draw_text(pixmap: &mut Pixmap, text: &str, x: f32, y: f32, size: f32, color: Color) {
    let Some(font) = font() else { return };
    let scaled = font.as_scaled(PxScale::from(TEXT_HEIGHT * size));
    let baseline = y + scaled.ascent();
    let (w, h) = (pixmap.width(), pixmap.height());
    let mut cx = x;
    let mut last = None;
    for ch in text.chars() {
        let id = scaled.glyph_id(ch);
        if let Some(prev) = last {
            cx += scaled.kern(prev, id);
        }
        let glyph = id.with_scale_and_position(scaled.scale(), point(cx, baseline));
        cx += scaled.h_advance(id);
        last = Some(id);
        let Some(outline) = font.outline_glyph(glyph) else {
            continue;
        };
        let bounds = outline.px_bounds();
        let pixels = pixmap.pixels_mut();
        outline.draw(|gx, gy, coverage| {
            let px = bounds.min.x as i64 + i64::from(gx);
            let py = bounds.min.y as i64 + i64::from(gy);
            if px < 0 || py < 0 || px >= i64::from(w) || py >= i64::from(h) {
                return;
            }
            let i = py as usize * w as usize + px as usize;
            pixels[i] = blend(pixels[i], color, coverage.clamp(0.0, 1.0));
        });
    }
}

/// `color` laid over `dst` with `coverage` (0 to 1).
fn blend(dst: PremultipliedColorU8, color: Color, coverage: f32) -> PremultipliedColorU8 {
    let a = coverage * color.alpha();
    let mix = |src: f32, d: u8| (src * a * 255.0 + f32::from(d) * (1.0 - a)).round() as u8;
    let out_a = (a * 255.0 + f32::from(dst.alpha()) * (1.0 - a)).round() as u8;
    let (r, g, b) = (
        mix(color.red(), dst.red()),
        mix(color.green(), dst.green()),
        mix(color.blue(), dst.blue()),
    );
    PremultipliedColorU8::from_rgba(r.min(out_a), g.min(out_a), b.min(out_a), out_a).unwrap_or(dst)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_drawn_with_the_real_font_and_measured() {
        let mut pixmap = Pixmap::new(200, 40).expect("pixmap");
        pixmap.fill(Color::WHITE);
        draw_text(&mut pixmap, "Sweep: 1.5 s", 4.0, 4.0, 2.0, Color::BLACK);
        let ink = pixmap.pixels().iter().filter(|p| p.red() < 128).count();
        let grey = pixmap
            .pixels()
            .iter()
            .filter(|p| p.red() > 20 && p.red() < 235)
            .count();
        assert!(ink > 100, "{ink} dark pixels");
        assert!(grey > 30, "anti-aliased edges: {grey} grey pixels");
        // Lower case is narrower than capitals, as in a real font (the old one drew capitals).
        assert!(text_width("iii", 2.0) < text_width("MMM", 2.0));
        assert!(text_width("Sweep", 2.0) > 0.0);
    }
}
