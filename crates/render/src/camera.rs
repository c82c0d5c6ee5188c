//! World metres (+y up) to screen pixels (+y down).

use glam::DVec2;

/// A view of the world: what world point is at the centre of the image, and how many pixels a
/// metre is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// World point at the image centre (m).
    pub center: DVec2,
    /// Pixels per metre.
    pub scale: f64,
    /// Image width (px).
    pub width: u32,
    /// Image height (px).
    pub height: u32,
}

impl Camera {
    /// A camera showing the box `min`-`max` (m) whole, with a margin of `margin` (m).
    #[must_use]
    pub fn framing(min: DVec2, max: DVec2, margin: f64, width: u32, height: u32) -> Camera {
        let size = (max - min).abs() + DVec2::splat(2.0 * margin);
        let scale = (f64::from(width) / size.x.max(1e-6)).min(f64::from(height) / size.y.max(1e-6));
        Camera {
            center: 0.5 * (min + max),
            scale,
            width,
            height,
        }
    }

    /// Screen position (px) of a world point (m).
    #[must_use]
    pub fn to_screen(&self, p: DVec2) -> (f32, f32) {
        let x = f64::from(self.width) * 0.5 + (p.x - self.center.x) * self.scale;
        let y = f64::from(self.height) * 0.5 - (p.y - self.center.y) * self.scale;
        (x as f32, y as f32)
    }

    /// World point (m) under a screen position (px).
    #[must_use]
    pub fn to_world(&self, x: f32, y: f32) -> DVec2 {
        DVec2::new(
            self.center.x + (f64::from(x) - f64::from(self.width) * 0.5) / self.scale,
            self.center.y - (f64::from(y) - f64::from(self.height) * 0.5) / self.scale,
        )
    }

    /// The world box (m) the camera sees: (min, max).
    #[must_use]
    pub fn visible(&self) -> (DVec2, DVec2) {
        let a = self.to_world(0.0, self.height as f32);
        let b = self.to_world(self.width as f32, 0.0);
        (a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_y_flip() {
        let c = Camera {
            center: DVec2::new(1.0, 2.0),
            scale: 100.0,
            width: 200,
            height: 100,
        };
        assert_eq!(c.to_screen(DVec2::new(1.0, 2.0)), (100.0, 50.0));
        let (_, y_up) = c.to_screen(DVec2::new(1.0, 2.1));
        assert!(y_up < 50.0, "+y up in the world is up on screen");
        let p = DVec2::new(1.3, 1.8);
        let (x, y) = c.to_screen(p);
        assert!((c.to_world(x, y) - p).length() < 1e-5);
    }

    #[test]
    fn framing_fits_the_box() {
        let c = Camera::framing(DVec2::new(0.0, 0.0), DVec2::new(10.0, 2.0), 0.5, 1100, 300);
        assert!((c.scale - 100.0).abs() < 1e-9);
    }
}
