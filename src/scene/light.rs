//! Light sources: points that emit a colour.

use crate::ground::math::{Color, Vec3};

/// A point light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    /// Where it is.
    pub position: Vec3,
    /// The intensity it sends in every direction (not attenuated with distance).
    pub color: Color,
}

/// The unit direction `L` from `p` towards the light and the distance to it.
///
/// ```text
/// L = (light − p) / |light − p|
/// ```
/// `None` when `p` is at the light.
#[must_use]
pub fn to_light(p: Vec3, light: &PointLight) -> Option<(Vec3, f64)> {
    let offset = light.position - p;
    let distance = offset.length();
    (distance > 0.0).then(|| (offset / distance, distance))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn direction_is_unit_and_distance_is_euclidean() {
        let light = PointLight {
            position: Vec3::new(3.0, 4.0, 0.0),
            color: Color::ONE,
        };
        let (l, d) = to_light(Vec3::ZERO, &light).unwrap();
        assert_eq!(d, 5.0);
        assert_eq!(l, Vec3::new(0.6, 0.8, 0.0));
        assert!(to_light(light.position, &light).is_none());
    }
}
