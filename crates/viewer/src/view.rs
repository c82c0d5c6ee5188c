//! The viewer's camera: follow the character, zoom, pan. No egui in it.

use glam::DVec2;
use render::Camera;

/// Camera state between frames.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Keep the character's centre of mass in view.
    pub follow: bool,
    /// Pixels per metre.
    pub scale: f64,
    /// The world point at the canvas centre when not following (m).
    pub center: DVec2,
}

impl Default for View {
    fn default() -> Self {
        View {
            follow: true,
            scale: 220.0,
            center: DVec2::new(0.0, 0.9),
        }
    }
}

impl View {
    /// The camera for a canvas of `width` x `height` px, following `com` (m) when set to and
    /// not `hold`ing still (while the mouse drags a body, so the drag target stays put).
    #[must_use]
    pub fn camera(&mut self, com: DVec2, width: u32, height: u32, hold: bool) -> Camera {
        if self.follow && !hold {
            self.center = DVec2::new(com.x, com.y.max(0.9));
        }
        Camera {
            center: self.center,
            scale: self.scale,
            width,
            height,
        }
    }

    /// Zooms by `factor` keeping the world point under the cursor still.
    pub fn zoom(&mut self, factor: f64, cursor: DVec2) {
        let new_scale = (self.scale * factor).clamp(20.0, 2000.0);
        let k = self.scale / new_scale;
        self.center = cursor + (self.center - cursor) * k;
        self.scale = new_scale;
    }

    /// Pans by a screen displacement (px); stops following.
    pub fn pan(&mut self, dx: f32, dy: f32) {
        self.follow = false;
        self.center += DVec2::new(-f64::from(dx) / self.scale, f64::from(dy) / self.scale);
    }
}

/// Launch velocity (m/s) of a slingshot pulled from `start` to `end` (m): opposite the pull,
/// 6 m/s per metre, at most 40 m/s.
#[must_use]
pub fn slingshot_velocity(start: DVec2, end: DVec2) -> DVec2 {
    let v = (start - end) * 6.0;
    let speed = v.length();
    if speed > 40.0 { v * (40.0 / speed) } else { v }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zoom_keeps_the_cursor_point() {
        let mut v = View {
            follow: false,
            ..View::default()
        };
        let cam = v.camera(DVec2::ZERO, 800, 600, false);
        let cursor = cam.to_world(600.0, 200.0);
        v.zoom(2.0, cursor);
        let cam2 = v.camera(DVec2::ZERO, 800, 600, false);
        let (x, y) = cam2.to_screen(cursor);
        assert!((x - 600.0).abs() < 1e-3 && (y - 200.0).abs() < 1e-3);
    }

    #[test]
    fn holding_freezes_the_follow() {
        let mut v = View::default();
        let a = v.camera(DVec2::new(1.0, 1.0), 800, 600, false).center;
        let b = v.camera(DVec2::new(5.0, 1.0), 800, 600, true).center;
        assert_eq!(a, b);
        let c = v.camera(DVec2::new(5.0, 1.0), 800, 600, false).center;
        assert_eq!(c.x, 5.0);
    }

    #[test]
    fn pan_stops_following_and_slingshot_throws_back() {
        let mut v = View::default();
        v.pan(100.0, 0.0);
        assert!(!v.follow);
        let vel = slingshot_velocity(DVec2::new(1.0, 1.0), DVec2::new(2.0, 1.0));
        assert!(vel.x < 0.0 && vel.y == 0.0);
        assert!(slingshot_velocity(DVec2::ZERO, DVec2::new(100.0, 0.0)).length() <= 40.0 + 1e-9);
    }
}
