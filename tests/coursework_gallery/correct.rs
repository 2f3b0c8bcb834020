//! Stages that must get full marks: each lesson's worked answer (as a student pastes it),
//! and other correct ways of writing the same formulas. The placeholders of the template,
//! which must get none, are here too.

use whitted::coursework::prelude::*;

macro_rules! answer {
    ($module:ident, $file:literal) => {
        pub mod $module {
            use whitted::coursework::prelude::*;
            /// The worked answer of the lesson.
            pub struct MyStages;
            include!($file);
        }
    };
}

answer!(sphere, "../../lessons/coursework/answers/sphere.rs");
answer!(polygon, "../../lessons/coursework/answers/polygon.rs");
answer!(shading, "../../lessons/coursework/answers/shading.rs");
answer!(shadows, "../../lessons/coursework/answers/shadows.rs");
answer!(reflection, "../../lessons/coursework/answers/reflection.rs");
answer!(refraction, "../../lessons/coursework/answers/refraction.rs");
answer!(recursion, "../../lessons/coursework/answers/recursion.rs");

/// The template's placeholders, exactly as a new project has them.
pub mod placeholder {
    macro_rules! placeholder {
        ($module:ident, $file:literal) => {
            pub mod $module {
                use whitted::coursework::prelude::*;
                /// The placeholder of the template.
                pub struct MyStages;
                include!($file);
            }
        };
    }
    placeholder!(sphere, "../../lessons/coursework/template/lib/sphere.rs.in");
    placeholder!(
        polygon,
        "../../lessons/coursework/template/lib/polygon.rs.in"
    );
    placeholder!(
        shading,
        "../../lessons/coursework/template/lib/shading.rs.in"
    );
    placeholder!(
        shadows,
        "../../lessons/coursework/template/lib/shadows.rs.in"
    );
    placeholder!(
        reflection,
        "../../lessons/coursework/template/lib/reflection.rs.in"
    );
    placeholder!(
        refraction,
        "../../lessons/coursework/template/lib/refraction.rs.in"
    );
    placeholder!(
        recursion,
        "../../lessons/coursework/template/lib/recursion.rs.in"
    );
}

/// The lecture's quadratic as printed, with `A` written out and a fixed epsilon: right
/// wherever the quadratic is well conditioned (it loses the hard cases, far and tiny
/// spheres, where `B²` and `4AC` cancel).
pub struct NaiveQuadratic;

impl SphereIntersection for NaiveQuadratic {
    fn intersect_sphere(&self, ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
        let f = ray.origin - sphere.center;
        let a = ray.direction.dot(ray.direction);
        let b = 2.0 * ray.direction.dot(f);
        let c = f.dot(f) - sphere.radius * sphere.radius;
        let disc = b * b - 4.0 * a * c;
        if disc < 0.0 {
            return None;
        }
        let root = disc.sqrt();
        [(-b - root) / (2.0 * a), (-b + root) / (2.0 * a)]
            .into_iter()
            .find(|&t| t > 1e-4 && t < t_max)
    }
}

whitted::reference_stages!(
    NaiveQuadratic: Viewing,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// The polygon test with the unit normal, and each edge tested by which side of it the
/// point lies on: `((pi+1 − pi) × (pt − pi)) · n ≥ 0`, the same half-planes.
pub struct PolygonUnitNormal;

impl PolygonIntersection for PolygonUnitNormal {
    fn intersect_polygon(&self, ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<ShapeHit> {
        let p = &polygon.vertices;
        let n = (p[1] - p[0]).cross(p[2] - p[0]).normalize();
        let d_dot_n = ray.direction.dot(n);
        if d_dot_n == 0.0 {
            return None;
        }
        let t = (p[0] - ray.origin).dot(n) / d_dot_n;
        if !(t > 1e-9 * (1.0 + ray.origin.abs().max_element()) && t < t_max) {
            return None;
        }
        let pt = ray.origin + t * ray.direction;
        let inside = (0..p.len()).all(|i| {
            let next = p[(i + 1) % p.len()];
            (next - p[i]).cross(pt - p[i]).dot(n) >= 0.0
        });
        inside.then(|| ShapeHit::at(t))
    }
}

whitted::reference_stages!(
    PolygonUnitNormal: Viewing,
    SphereIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// Heckbert's form of the refracted direction: `T = ηr d + (ηr c1 − c2) n`,
/// `c1 = −d · n`, `c2 = √(1 − ηr² (1 − c1²))`.
pub struct Heckbert;

impl Refraction for Heckbert {
    fn refract(&self, d: Vec3, n: Vec3, eta_i: f64, eta_t: f64) -> Option<Vec3> {
        let n = if d.dot(n) > 0.0 { -n } else { n };
        let eta = eta_i / eta_t;
        let c1 = -d.dot(n);
        let c2_squared = 1.0 - eta * eta * (1.0 - c1 * c1);
        if c2_squared < 0.0 {
            return None;
        }
        Some((eta * d + (eta * c1 - c2_squared.sqrt()) * n).normalize())
    }
}

whitted::reference_stages!(
    Heckbert: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Recursion
);

/// pbrt-v4's form: `η = ηt / ηi`, `sin² θt = sin² θi / η²`, `T = −I/η + (cos θi / η − cos θt) n`.
pub struct Pbrt;

impl Refraction for Pbrt {
    fn refract(&self, d: Vec3, n: Vec3, eta_i: f64, eta_t: f64) -> Option<Vec3> {
        // pbrt turns the normal to the ray's side; ηi is already the medium the ray is in.
        let wi = -d;
        let n = if n.dot(wi) < 0.0 { -n } else { n };
        let eta = eta_t / eta_i;
        let cos_i = n.dot(wi);
        let sin2_i = (1.0 - cos_i * cos_i).max(0.0);
        let sin2_t = sin2_i / (eta * eta);
        if sin2_t >= 1.0 {
            return None;
        }
        let cos_t = (1.0 - sin2_t).sqrt();
        Some((-wi / eta + (cos_i / eta - cos_t) * n).normalize())
    }
}

whitted::reference_stages!(
    Pbrt: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Recursion
);

/// The local intensity with `Rl` from a reflection of `−L` and the power as repeated
/// logarithms: the same numbers by another road.
pub struct ShadingOtherwise;

impl Shading for ShadingOtherwise {
    fn ambient(&self, ia: Color, kd: f64, color: Color) -> Color {
        Color::new(ia.x * color.x, ia.y * color.y, ia.z * color.z) * kd
    }

    fn light_intensity(&self, at: &LightAtPoint) -> Color {
        let cos = at.n.dot(at.l);
        let mut term = if cos > 0.0 {
            at.color * (at.kd * cos)
        } else {
            Color::ZERO
        };
        let minus_l = -at.l;
        let rl = minus_l - 2.0 * minus_l.dot(at.n) * at.n;
        let rv = rl.dot(at.v);
        if at.specular != 0.0 && rv > 0.0 {
            term += Color::splat(at.specular * (at.shininess * rv.ln()).exp());
        }
        term * at.reaching
    }
}

whitted::reference_stages!(
    ShadingOtherwise: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// The textbook's offset: every secondary ray one micrometre off the surface along the
/// normal, on the side it leaves on, and a test that takes any root `t > 0`.
pub struct TextbookOffset;

impl SphereIntersection for TextbookOffset {
    fn intersect_sphere(&self, ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
        sphere::MyStages.intersect_sphere(ray, sphere, t_max)
    }

    fn sphere_normal(&self, sphere: &Sphere, p: Vec3) -> Vec3 {
        (p - sphere.center) / sphere.radius
    }
}

impl Spawning for TextbookOffset {
    fn spawn_origin(&self, surface: &SurfacePoint, direction: Vec3) -> Vec3 {
        let n = surface.outward_normal;
        surface.point + 1e-6 * direction.dot(n).signum() * n
    }
}

whitted::reference_stages!(
    TextbookOffset: Viewing,
    PolygonIntersection,
    ShapeIntersection,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// The geometric sphere test (Haines, "Essential ray tracing algorithms"): the distance
/// `tca` along the ray to the point nearest the centre, and the half chord `thc` from it.
pub struct GeometricSphere;

impl SphereIntersection for GeometricSphere {
    fn intersect_sphere(&self, ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
        let length = ray.direction.length();
        let d = ray.direction / length;
        let oc = sphere.center - ray.origin;
        let tca = oc.dot(d);
        // The squared distance from the centre to the line, without cancellation.
        let d2 = (oc - tca * d).length_squared();
        let r2 = sphere.radius * sphere.radius;
        if d2 > r2 {
            return None;
        }
        let thc = (r2 - d2).sqrt();
        let eps = 1e-9 * (oc.length() + sphere.radius);
        [tca - thc, tca + thc]
            .into_iter()
            .map(|t| t / length)
            .find(|&t| t > eps / length && t < t_max)
    }

    fn sphere_normal(&self, sphere: &Sphere, p: Vec3) -> Vec3 {
        (p - sphere.center).normalize()
    }
}

whitted::reference_stages!(
    GeometricSphere: Viewing,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// The mirror direction as a matrix, `(I − 2 n nᵀ) d`, row by row.
pub struct Householder;

impl Reflection for Householder {
    fn reflect(&self, d: Vec3, n: Vec3) -> Vec3 {
        let row = |i: usize| {
            let mut r = Vec3::ZERO;
            for j in 0..3 {
                r[j] = f64::from(u8::from(i == j)) - 2.0 * n[i] * n[j];
            }
            r
        };
        Vec3::new(row(0).dot(d), row(1).dot(d), row(2).dot(d))
    }
}

whitted::reference_stages!(
    Householder: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Refraction,
    Recursion
);

/// The sum with fused multiply-adds.
pub struct FusedSum;

impl Recursion for FusedSum {
    fn combine(&self, il: Color, ks: f64, is: Color, kt: f64, it: Color) -> Color {
        let fused = |l: f64, s: f64, t: f64| kt.mul_add(t, ks.mul_add(s, l));
        Color::new(
            fused(il.x, is.x, it.x),
            fused(il.y, is.y, it.y),
            fused(il.z, is.z, it.z),
        )
    }
}

whitted::reference_stages!(
    FusedSum: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction
);
