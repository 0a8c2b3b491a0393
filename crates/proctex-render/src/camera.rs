//! A pinhole camera: position, look-at point, up vector, vertical field of
//! view; the aspect ratio comes from the image.
//!
//! Pixel `(x, y)` (row 0 at the top) covers the image-plane square
//! `[x, x + 1) x [y, y + 1)`; a sample at sub-pixel offset `(sx, sy)` in
//! `[0, 1)^2` goes through `(x + sx, y + sy)`. The differential rays go
//! through `(x + sx + dx, y + sy)` and `(x + sx, y + sy + dx)`, where `dx` is
//! the sample spacing (`1 / sqrt(spp)` pixels), pbrt's ray differentials.

use crate::error::RenderError;
use crate::geom::{Ray, RayDiff};
use glam::{DVec2, DVec3};

/// A pinhole camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    position: DVec3,
    forward: DVec3,
    right: DVec3,
    up: DVec3,
    tan_half_fov: f64,
}

impl Camera {
    /// A camera at `position` looking at `look_at`, with `up` giving the
    /// image's upward direction and `fov_deg` the vertical field of view in
    /// degrees.
    ///
    /// # Errors
    /// [`RenderError::Invalid`] for non-finite input, `position == look_at`,
    /// `up` parallel to the view direction, or `fov_deg` outside `(0, 179]`.
    pub fn try_new(
        position: DVec3,
        look_at: DVec3,
        up: DVec3,
        fov_deg: f64,
    ) -> Result<Self, RenderError> {
        if !(position.is_finite() && look_at.is_finite() && up.is_finite()) {
            return Err(RenderError::invalid(
                "camera",
                "has a NaN or infinite coordinate",
            ));
        }
        if !(fov_deg > 0.0 && fov_deg <= 179.0) {
            return Err(RenderError::invalid(
                "camera.fov",
                format!("must be in (0, 179] degrees, got {fov_deg}"),
            ));
        }
        let forward = (look_at - position).normalize_or_zero();
        if forward == DVec3::ZERO {
            return Err(RenderError::invalid(
                "camera",
                "is degenerate: position and look_at are the same point",
            ));
        }
        let right = forward.cross(up).normalize_or_zero();
        if right == DVec3::ZERO || forward.cross(up.normalize_or_zero()).length() < 1e-9 {
            return Err(RenderError::invalid(
                "camera.up",
                format!(
                    "is degenerate: up {up} is zero or parallel to the view direction {forward}"
                ),
            ));
        }
        let up = right.cross(forward);
        Ok(Camera {
            position,
            forward,
            right,
            up,
            tan_half_fov: (fov_deg.to_radians() * 0.5).tan(),
        })
    }

    /// The camera position.
    #[must_use]
    pub fn position(&self) -> DVec3 {
        self.position
    }

    /// Unit view direction.
    #[must_use]
    pub fn forward(&self) -> DVec3 {
        self.forward
    }

    /// The ray through image-plane position `film` (pixels, `(0, 0)` the top
    /// left corner) of a `width x height` image, with differentials one
    /// `spacing` (pixels) away in x and y.
    #[must_use]
    pub fn ray(&self, film: DVec2, width: u32, height: u32, spacing: f64) -> RayDiff {
        let dir = |f: DVec2| {
            let aspect = width as f64 / height as f64;
            let sx = (2.0 * f.x / width as f64 - 1.0) * self.tan_half_fov * aspect;
            let sy = (1.0 - 2.0 * f.y / height as f64) * self.tan_half_fov;
            (self.forward + self.right * sx + self.up * sy).normalize()
        };
        RayDiff {
            ray: Ray::new(self.position, dir(film)),
            rx: Ray::new(self.position, dir(film + DVec2::new(spacing, 0.0))),
            ry: Ray::new(self.position, dir(film + DVec2::new(0.0, spacing))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_ray_looks_at_the_target() {
        let c = Camera::try_new(
            DVec3::new(0.0, 1.0, 5.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::Y,
            60.0,
        )
        .unwrap();
        let r = c.ray(DVec2::new(50.0, 25.0), 100, 50, 1.0);
        assert!((r.ray.dir - DVec3::NEG_Z).length() < 1e-12);
        // The top edge is fov/2 = 30 degrees up.
        let top = c.ray(DVec2::new(50.0, 0.0), 100, 50, 1.0).ray.dir;
        assert!((top.y.atan2(-top.z).to_degrees() - 30.0).abs() < 1e-9);
        // x grows to the right, y downward.
        assert!(r.rx.dir.x > r.ray.dir.x && r.ry.dir.y < r.ray.dir.y);
    }

    #[test]
    fn degenerate_cameras_are_rejected() {
        assert!(Camera::try_new(DVec3::ONE, DVec3::ONE, DVec3::Y, 45.0).is_err());
        assert!(Camera::try_new(DVec3::ZERO, DVec3::Y, DVec3::Y, 45.0).is_err());
        assert!(Camera::try_new(DVec3::ZERO, DVec3::Z, DVec3::Y, 0.0).is_err());
        assert!(Camera::try_new(DVec3::ZERO, DVec3::Z, DVec3::Y, 180.0).is_err());
        assert!(Camera::try_new(DVec3::splat(f64::NAN), DVec3::Z, DVec3::Y, 40.0).is_err());
        assert!(Camera::try_new(DVec3::ZERO, DVec3::Z, DVec3::ZERO, 40.0).is_err());
    }
}
