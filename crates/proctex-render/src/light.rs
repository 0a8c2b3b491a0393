//! Light sources: point lights (inverse-square falloff) and directional
//! lights, both casting hard shadows.

use crate::error::RenderError;
use glam::{DVec3, Vec3};

/// A light source.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light {
    /// A point light: irradiance `intensity / d^2` at distance `d`.
    Point {
        /// World position.
        position: DVec3,
        /// Radiant intensity per channel (linear RGB, >= 0).
        intensity: Vec3,
    },
    /// A light at infinity: constant irradiance from one direction.
    Directional {
        /// Unit direction the light *travels* (from the light into the scene).
        direction: DVec3,
        /// Irradiance per channel on a surface facing the light (>= 0).
        irradiance: Vec3,
    },
}

/// What a light delivers to a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Incident {
    /// Unit direction from the point towards the light.
    pub wi: DVec3,
    /// Distance to the light (infinite for directional lights).
    pub distance: f64,
    /// Irradiance on a surface facing the light.
    pub irradiance: Vec3,
}

impl Light {
    /// A point light.
    ///
    /// # Errors
    /// [`RenderError::Invalid`] for non-finite input or negative intensity.
    pub fn try_point(position: DVec3, intensity: Vec3) -> Result<Self, RenderError> {
        if !position.is_finite() {
            return Err(RenderError::invalid(
                "light.position",
                "has a NaN or infinite coordinate",
            ));
        }
        check_color("light.intensity", intensity)?;
        Ok(Light::Point {
            position,
            intensity,
        })
    }

    /// A directional light travelling along `direction`.
    ///
    /// # Errors
    /// [`RenderError::Invalid`] for a zero or non-finite direction or a
    /// negative irradiance.
    pub fn try_directional(direction: DVec3, irradiance: Vec3) -> Result<Self, RenderError> {
        let d = direction.normalize_or_zero();
        if d == DVec3::ZERO || !d.is_finite() {
            return Err(RenderError::invalid(
                "light.direction",
                "must be a finite non-zero vector",
            ));
        }
        check_color("light.irradiance", irradiance)?;
        Ok(Light::Directional {
            direction: d,
            irradiance,
        })
    }

    /// The light arriving at `p`.
    #[must_use]
    pub fn incident(&self, p: DVec3) -> Incident {
        match *self {
            Light::Point {
                position,
                intensity,
            } => {
                let d = position - p;
                let d2 = d.length_squared().max(1e-12);
                let dist = d2.sqrt();
                Incident {
                    wi: d / dist,
                    distance: dist,
                    irradiance: intensity / d2 as f32,
                }
            }
            Light::Directional {
                direction,
                irradiance,
            } => Incident {
                wi: -direction,
                distance: f64::INFINITY,
                irradiance,
            },
        }
    }
}

pub(crate) fn check_color(what: &str, c: Vec3) -> Result<(), RenderError> {
    if c.is_finite() && c.min_element() >= 0.0 {
        Ok(())
    } else {
        Err(RenderError::invalid(
            what,
            format!("must be finite and >= 0, got {c}"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_light_falls_off_with_the_square() {
        let l = Light::try_point(DVec3::new(0.0, 2.0, 0.0), Vec3::splat(8.0)).unwrap();
        let i = l.incident(DVec3::ZERO);
        assert_eq!(i.wi, DVec3::Y);
        assert_eq!(i.distance, 2.0);
        assert_eq!(i.irradiance, Vec3::splat(2.0));
        let d = Light::try_directional(DVec3::new(0.0, -3.0, 0.0), Vec3::ONE).unwrap();
        assert_eq!(d.incident(DVec3::ZERO).wi, DVec3::Y);
        assert!(Light::try_directional(DVec3::ZERO, Vec3::ONE).is_err());
        assert!(Light::try_point(DVec3::ZERO, Vec3::splat(-1.0)).is_err());
    }
}
