//! One call of a stage's method with its inputs ([`Call`]), and what it returned
//! ([`Answer`]): what a unit case asks, what the grader re-asks at a ray whose quantity
//! differs, and how both are read from and written to case files.

use std::fmt::Write;

use serde_json::{json, Map, Value};

use crate::geometry::polygon::Polygon;
use crate::geometry::sphere::Sphere;
use crate::geometry::SurfacePoint;
use crate::ground::math::{Color, Vec3};
use crate::ground::ray::Ray;
use crate::scene::light::PointLight;
use crate::stages::Stages;

use crate::stages::shading::LightAtPoint;
use crate::teach::explain::vec3;

use super::assignment::Method;

/// A method of a stage's unit with the inputs to call it with.
#[derive(Clone, Debug, PartialEq)]
pub enum Call {
    /// `intersect_sphere(ray, sphere, t_max)`.
    IntersectSphere {
        /// The ray (its direction need not be unit).
        ray: Ray,
        /// The sphere.
        sphere: Sphere,
        /// Hits at or beyond this are not wanted.
        t_max: f64,
    },
    /// `sphere_normal(sphere, p)`.
    SphereNormal {
        /// The sphere.
        sphere: Sphere,
        /// A point on its surface.
        p: Vec3,
    },
    /// `spawn_origin(surface, direction)`.
    SpawnOrigin {
        /// The hit point, its error bound and its outward normal.
        surface: SurfacePoint,
        /// The direction the new ray leaves in.
        direction: Vec3,
    },
    /// `intersect_polygon(ray, polygon, t_max)`.
    IntersectPolygon {
        /// The ray.
        ray: Ray,
        /// The polygon.
        polygon: Polygon,
        /// Hits at or beyond this are not wanted.
        t_max: f64,
    },
    /// `ambient(ia, kd, color)`.
    Ambient {
        /// `Ia`.
        ia: Color,
        /// `Kd`.
        kd: f64,
        /// `Cd`.
        color: Color,
    },
    /// `light_intensity(at)`.
    LightIntensity(LightAtPoint),
    /// `shoots_shadow_ray(n, l)`.
    ShootsShadowRay {
        /// `n`.
        n: Vec3,
        /// `L`.
        l: Vec3,
    },
    /// `shadow_ray(origin, light)`.
    ShadowRay {
        /// Where the shadow ray starts.
        origin: Vec3,
        /// The light's position.
        light: Vec3,
    },
    /// `shadow_filter(kt)`.
    ShadowFilter {
        /// `Kt` of the surface crossed.
        kt: f64,
    },
    /// `reflect(d, n)`.
    Reflect {
        /// `d`.
        d: Vec3,
        /// `n`.
        n: Vec3,
    },
    /// `refract(d, n, eta_i, eta_t)`.
    Refract {
        /// `d`.
        d: Vec3,
        /// `n`, on the outside of the surface (the ray may meet it from either side).
        n: Vec3,
        /// `ηi`.
        eta_i: f64,
        /// `ηt`.
        eta_t: f64,
    },
    /// `weights(weight, ks, kt)`.
    Weights {
        /// The weight of the ray that hit.
        weight: f64,
        /// `Ks`.
        ks: f64,
        /// `Kt`.
        kt: f64,
    },
    /// `combine(il, ks, is, kt, it)`.
    Combine {
        /// `Il`.
        il: Color,
        /// `Ks`.
        ks: f64,
        /// `Is`.
        is: Color,
        /// `Kt`.
        kt: f64,
        /// `It`.
        it: Color,
    },
}

/// What a method returned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Answer {
    /// An intersection test's `t`, or `None` for a miss.
    Hit(Option<f64>),
    /// A unit vector (a normal, the mirror direction).
    Vector(Vec3),
    /// The refracted direction, or `None` on total internal reflection.
    Direction(Option<Vec3>),
    /// A colour (a term of the local intensity, a ray's colour).
    Color(Color),
    /// A decision.
    Flag(bool),
    /// A shadow ray and where it stops, or `None`.
    ShadowRay(Option<(Ray, f64)>),
    /// A point (where a ray starts).
    Point(Vec3),
    /// A number (a share of light).
    Number(f64),
    /// The weights of the reflection and the refraction ray.
    Weights(f64, f64),
}

impl Call {
    /// The method it calls.
    #[must_use]
    pub fn method(&self) -> Method {
        match self {
            Self::IntersectSphere { .. } => Method::IntersectSphere,
            Self::SphereNormal { .. } => Method::SphereNormal,
            Self::SpawnOrigin { .. } => Method::SpawnOrigin,
            Self::IntersectPolygon { .. } => Method::IntersectPolygon,
            Self::Ambient { .. } => Method::Ambient,
            Self::LightIntensity(_) => Method::LightIntensity,
            Self::ShootsShadowRay { .. } => Method::ShootsShadowRay,
            Self::ShadowRay { .. } => Method::ShadowRay,
            Self::ShadowFilter { .. } => Method::ShadowFilter,
            Self::Reflect { .. } => Method::Reflect,
            Self::Refract { .. } => Method::Refract,
            Self::Weights { .. } => Method::Weights,
            Self::Combine { .. } => Method::Combine,
        }
    }

    /// Calls the method of `kernels` with these inputs.
    pub fn run<K: Stages>(&self, kernels: &K) -> Answer {
        match self {
            Self::IntersectSphere { ray, sphere, t_max } => {
                Answer::Hit(kernels.intersect_sphere(ray, sphere, *t_max))
            }
            Self::SphereNormal { sphere, p } => Answer::Vector(kernels.sphere_normal(sphere, *p)),
            Self::SpawnOrigin { surface, direction } => {
                Answer::Point(kernels.spawn_origin(surface, *direction))
            }
            Self::IntersectPolygon {
                ray,
                polygon,
                t_max,
            } => Answer::Hit(kernels.intersect_polygon(ray, polygon, *t_max).map(|h| h.t)),
            Self::Ambient { ia, kd, color } => Answer::Color(kernels.ambient(*ia, *kd, *color)),
            Self::LightIntensity(at) => Answer::Color(kernels.light_intensity(at)),
            Self::ShootsShadowRay { n, l } => Answer::Flag(kernels.shoots_shadow_ray(*n, *l)),
            Self::ShadowRay { origin, light } => Answer::ShadowRay(kernels.shadow_ray(
                *origin,
                &PointLight {
                    position: *light,
                    color: Color::ONE,
                },
            )),
            Self::ShadowFilter { kt } => Answer::Number(kernels.shadow_filter(*kt)),
            Self::Reflect { d, n } => Answer::Vector(kernels.reflect(*d, *n)),
            Self::Refract { d, n, eta_i, eta_t } => {
                Answer::Direction(kernels.refract(*d, *n, *eta_i, *eta_t))
            }
            Self::Weights { weight, ks, kt } => {
                let (ws, wt) = kernels.weights(*weight, *ks, *kt);
                Answer::Weights(ws, wt)
            }
            Self::Combine { il, ks, is, kt, it } => {
                Answer::Color(kernels.combine(*il, *ks, *is, *kt, *it))
            }
        }
    }

    /// The inputs as `name = value` pairs, as a report prints them.
    #[must_use]
    pub fn inputs(&self) -> Vec<(&'static str, String)> {
        let n = |x: f64| format!("{x}");
        let v = |x: Vec3| format!("({}, {}, {})", x.x, x.y, x.z);
        match self {
            Self::IntersectSphere { ray, sphere, t_max } => vec![
                ("e", v(ray.origin)),
                ("d", v(ray.direction)),
                ("c", v(sphere.center)),
                ("R", n(sphere.radius)),
                ("t_max", n(*t_max)),
            ],
            Self::SphereNormal { sphere, p } => vec![
                ("c", v(sphere.center)),
                ("R", n(sphere.radius)),
                ("p", v(*p)),
            ],
            Self::IntersectPolygon {
                ray,
                polygon,
                t_max,
            } => {
                let mut inputs = vec![("e", v(ray.origin)), ("d", v(ray.direction))];
                let vertices: Vec<String> = polygon.vertices.iter().map(|p| v(*p)).collect();
                inputs.push(("vertices", vertices.join(", ")));
                inputs.push(("t_max", n(*t_max)));
                inputs
            }
            Self::Ambient { ia, kd, color } => {
                vec![("Ia", v(*ia)), ("Kd", n(*kd)), ("Cd", v(*color))]
            }
            Self::LightIntensity(at) => vec![
                ("n", v(at.n)),
                ("L", v(at.l)),
                ("V", v(at.v)),
                ("Kd", n(at.kd)),
                ("Cd", v(at.color)),
                ("Ksp", n(at.specular)),
                ("α", n(at.shininess)),
                ("Sj·Ij", v(at.reaching)),
            ],
            Self::ShootsShadowRay { n: normal, l } => vec![("n", v(*normal)), ("L", v(*l))],
            Self::SpawnOrigin { surface, direction } => vec![
                ("p", v(surface.point)),
                ("p's rounding error", v(surface.error)),
                ("outward normal", v(surface.outward_normal)),
                ("direction", v(*direction)),
            ],
            Self::ShadowRay { origin, light } => vec![("origin", v(*origin)), ("light", v(*light))],
            Self::ShadowFilter { kt } => vec![("Kt", n(*kt))],
            Self::Reflect { d, n: normal } => vec![("d", v(*d)), ("n", v(*normal))],
            Self::Refract {
                d,
                n: normal,
                eta_i,
                eta_t,
            } => vec![
                ("d", v(*d)),
                ("n", v(*normal)),
                ("ηi", n(*eta_i)),
                ("ηt", n(*eta_t)),
            ],
            Self::Weights { weight, ks, kt } => {
                vec![("weight", n(*weight)), ("Ks", n(*ks)), ("Kt", n(*kt))]
            }
            Self::Combine { il, ks, is, kt, it } => vec![
                ("Il", v(*il)),
                ("Ks", n(*ks)),
                ("Is", v(*is)),
                ("Kt", n(*kt)),
                ("It", v(*it)),
            ],
        }
    }

    /// The call as one line: `refract(d = (0.6, -0.8, 0), n = (0, 1, 0), ηi = 1, ηt = 1.5)`,
    /// each number with the digits that tell it from its neighbours ([`digits`]).
    #[must_use]
    pub fn short(&self) -> String {
        let mut text = format!("{}(", self.method());
        let short = |value: &str| {
            value
                .split(", ")
                .map(|part| {
                    let trimmed = part.trim_matches(|c| c == '(' || c == ')');
                    match trimmed.parse::<f64>() {
                        Ok(x) => part.replace(trimmed, &digits(x)),
                        Err(_) => part.to_string(),
                    }
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        for (i, (name, value)) in self.inputs().iter().enumerate() {
            if i > 0 {
                text.push_str(", ");
            }
            let _ = write!(text, "{name} = {}", short(value));
        }
        text.push(')');
        text
    }

    /// Reads the inputs of a call of `method` from a case file's object (the keys
    /// [`Call::keys`] lists; other keys are left to the caller).
    ///
    /// # Errors
    /// What is missing or wrong, naming the key.
    pub fn from_json(method: Method, object: &Map<String, Value>) -> Result<Self, String> {
        let inputs = Inputs(object);
        match method {
            Method::IntersectSphere => inputs.intersect_sphere(),
            Method::SphereNormal => inputs.sphere_normal(),
            Method::SpawnOrigin => inputs.spawn_origin(),
            Method::IntersectPolygon => inputs.intersect_polygon(),
            Method::Ambient => inputs.ambient(),
            Method::LightIntensity => inputs.light_intensity(),
            Method::ShootsShadowRay => inputs.shoots_shadow_ray(),
            Method::ShadowRay => inputs.shadow_ray(),
            Method::ShadowFilter => inputs.shadow_filter(),
            Method::Reflect => inputs.reflect(),
            Method::Refract => inputs.refract(),
            Method::Weights => inputs.weights(),
            Method::Combine => inputs.combine(),
        }
    }

    /// The keys [`Call::from_json`] reads for `method`.
    #[must_use]
    pub fn keys(method: Method) -> &'static [&'static str] {
        match method {
            Method::IntersectSphere => &["e", "d", "c", "r", "t_max"],
            Method::SphereNormal => &["c", "r", "p"],
            Method::SpawnOrigin => &["p", "error", "normal", "direction"],
            Method::IntersectPolygon => &["e", "d", "vertices", "t_max"],
            Method::Ambient => &["ia", "kd", "color"],
            Method::LightIntensity => &[
                "n",
                "l",
                "v",
                "kd",
                "color",
                "specular",
                "shininess",
                "reaching",
            ],
            Method::ShootsShadowRay => &["n", "l"],
            Method::ShadowRay => &["origin", "light"],
            Method::ShadowFilter => &["kt"],
            Method::Reflect => &["d", "n"],
            Method::Refract => &["d", "n", "eta_i", "eta_t"],
            Method::Weights => &["weight", "ks", "kt"],
            Method::Combine => &["il", "ks", "is", "kt", "it"],
        }
    }
}

/// A case file's object of inputs, read key by key; each error names its key.
struct Inputs<'a>(&'a Map<String, Value>);

impl Inputs<'_> {
    /// The value of `key`.
    fn get(&self, key: &str) -> Result<&Value, String> {
        self.0.get(key).ok_or_else(|| format!("no \"{key}\""))
    }

    /// The number at `key`.
    fn number(&self, key: &str) -> Result<f64, String> {
        self.get(key)?
            .as_f64()
            .ok_or_else(|| format!("\"{key}\" must be a number"))
    }

    /// The three numbers at `key`.
    fn vector(&self, key: &str) -> Result<Vec3, String> {
        to_vec3(self.get(key)?, key)
    }

    /// `t_max`: no limit when it is absent.
    fn t_max(&self) -> Result<f64, String> {
        match self.0.get("t_max") {
            None => Ok(f64::INFINITY),
            Some(_) => self.number("t_max"),
        }
    }

    /// The ray from `e` along `d`.
    fn ray(&self) -> Result<Ray, String> {
        Ok(Ray {
            origin: self.vector("e")?,
            direction: self.vector("d")?,
        })
    }

    /// The sphere of centre `c` and radius `r`.
    fn sphere(&self) -> Result<Sphere, String> {
        Ok(Sphere {
            center: self.vector("c")?,
            radius: self.number("r")?,
        })
    }

    /// `intersect_sphere`'s: `e`, `d`, `c`, `r` and `t_max`.
    fn intersect_sphere(&self) -> Result<Call, String> {
        Ok(Call::IntersectSphere {
            ray: self.ray()?,
            sphere: self.sphere()?,
            t_max: self.t_max()?,
        })
    }

    /// `sphere_normal`'s: `c`, `r` and `p`.
    fn sphere_normal(&self) -> Result<Call, String> {
        Ok(Call::SphereNormal {
            sphere: self.sphere()?,
            p: self.vector("p")?,
        })
    }

    /// `spawn_origin`'s: `p`, its rounding `error`, the outward `normal` and `direction`.
    fn spawn_origin(&self) -> Result<Call, String> {
        Ok(Call::SpawnOrigin {
            surface: SurfacePoint {
                point: self.vector("p")?,
                error: self.vector("error")?,
                outward_normal: self.vector("normal")?,
            },
            direction: self.vector("direction")?,
        })
    }

    /// `intersect_polygon`'s: `vertices`, `e`, `d` and `t_max` (the vertices first, and
    /// checked as a polygon once the ray has been read).
    fn intersect_polygon(&self) -> Result<Call, String> {
        let vertices = self
            .get("vertices")?
            .as_array()
            .ok_or("\"vertices\" must be a list of points")?
            .iter()
            .map(|p| to_vec3(p, "vertices"))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Call::IntersectPolygon {
            ray: self.ray()?,
            polygon: Polygon::new(vertices, None).map_err(|e| format!("vertices: {e}"))?,
            t_max: self.t_max()?,
        })
    }

    /// `ambient`'s: `ia`, `kd` and `color`.
    fn ambient(&self) -> Result<Call, String> {
        Ok(Call::Ambient {
            ia: self.vector("ia")?,
            kd: self.number("kd")?,
            color: self.vector("color")?,
        })
    }

    /// `light_intensity`'s: `n`, `l`, `v`, `kd`, `color`, `specular`, `shininess` and
    /// `reaching`.
    fn light_intensity(&self) -> Result<Call, String> {
        Ok(Call::LightIntensity(LightAtPoint {
            n: self.vector("n")?,
            l: self.vector("l")?,
            v: self.vector("v")?,
            kd: self.number("kd")?,
            color: self.vector("color")?,
            specular: self.number("specular")?,
            shininess: self.number("shininess")?,
            reaching: self.vector("reaching")?,
        }))
    }

    /// `shoots_shadow_ray`'s: `n` and `l`.
    fn shoots_shadow_ray(&self) -> Result<Call, String> {
        Ok(Call::ShootsShadowRay {
            n: self.vector("n")?,
            l: self.vector("l")?,
        })
    }

    /// `shadow_ray`'s: `origin` and `light`.
    fn shadow_ray(&self) -> Result<Call, String> {
        Ok(Call::ShadowRay {
            origin: self.vector("origin")?,
            light: self.vector("light")?,
        })
    }

    /// `shadow_filter`'s: `kt`.
    fn shadow_filter(&self) -> Result<Call, String> {
        Ok(Call::ShadowFilter {
            kt: self.number("kt")?,
        })
    }

    /// `reflect`'s: `d` and `n`.
    fn reflect(&self) -> Result<Call, String> {
        Ok(Call::Reflect {
            d: self.vector("d")?,
            n: self.vector("n")?,
        })
    }

    /// `refract`'s: `d`, `n`, `eta_i` and `eta_t`.
    fn refract(&self) -> Result<Call, String> {
        Ok(Call::Refract {
            d: self.vector("d")?,
            n: self.vector("n")?,
            eta_i: self.number("eta_i")?,
            eta_t: self.number("eta_t")?,
        })
    }

    /// `weights`'s: `weight`, `ks` and `kt`.
    fn weights(&self) -> Result<Call, String> {
        Ok(Call::Weights {
            weight: self.number("weight")?,
            ks: self.number("ks")?,
            kt: self.number("kt")?,
        })
    }

    /// `combine`'s: `il`, `ks`, `is`, `kt` and `it`.
    fn combine(&self) -> Result<Call, String> {
        Ok(Call::Combine {
            il: self.vector("il")?,
            ks: self.number("ks")?,
            is: self.vector("is")?,
            kt: self.number("kt")?,
            it: self.vector("it")?,
        })
    }
}

fn to_vec3(value: &Value, key: &str) -> Result<Vec3, String> {
    match value.as_array().map(Vec::as_slice) {
        Some([x, y, z]) => match (x.as_f64(), y.as_f64(), z.as_f64()) {
            (Some(x), Some(y), Some(z)) => Ok(Vec3::new(x, y, z)),
            _ => Err(format!("\"{key}\" must be three numbers")),
        },
        _ => Err(format!("\"{key}\" must be three numbers [x, y, z]")),
    }
}

fn vector_json(v: Vec3) -> Value {
    json!([v.x, v.y, v.z])
}

impl Answer {
    /// The answer as a case file's `expect` holds it: a number or `null` for a hit, three
    /// numbers for a vector or colour (`null` for no refracted ray), `true`/`false`, or
    /// `{"origin", "direction", "t_max"}` (or `null`) for a shadow ray.
    #[must_use]
    pub fn to_json(&self) -> Value {
        match *self {
            Self::Hit(t) => t.map_or(Value::Null, |t| json!(t)),
            Self::Vector(v) | Self::Color(v) => vector_json(v),
            Self::Direction(d) => d.map_or(Value::Null, vector_json),
            Self::Flag(b) => json!(b),
            Self::ShadowRay(ray) => ray.map_or(Value::Null, |(ray, t_max)| {
                json!({"origin": vector_json(ray.origin), "direction": vector_json(ray.direction), "t_max": t_max})
            }),
            Self::Point(p) => vector_json(p),
            Self::Number(x) => json!(x),
            Self::Weights(ws, wt) => json!([ws, wt]),
        }
    }

    /// Reads the answer of `method` written by [`Answer::to_json`].
    ///
    /// # Errors
    /// When `value` does not have the answer's form.
    pub fn from_json(method: Method, value: &Value) -> Result<Self, String> {
        let vector = |v: &Value| to_vec3(v, "expect");
        Ok(match method {
            Method::IntersectSphere | Method::IntersectPolygon => Self::Hit(if value.is_null() {
                None
            } else {
                Some(
                    value
                        .as_f64()
                        .ok_or("\"expect\" must be a number or null")?,
                )
            }),
            Method::SphereNormal | Method::Reflect => Self::Vector(vector(value)?),
            Method::SpawnOrigin => Self::Point(vector(value)?),
            Method::ShadowFilter => {
                Self::Number(value.as_f64().ok_or("\"expect\" must be a number")?)
            }
            Method::Weights => match value.as_array().map(Vec::as_slice) {
                Some([ws, wt]) => match (ws.as_f64(), wt.as_f64()) {
                    (Some(ws), Some(wt)) => Self::Weights(ws, wt),
                    _ => return Err("\"expect\" must be two numbers [Ws, Wt]".into()),
                },
                _ => return Err("\"expect\" must be two numbers [Ws, Wt]".into()),
            },
            Method::Refract => Self::Direction(if value.is_null() {
                None
            } else {
                Some(vector(value)?)
            }),
            Method::Ambient | Method::LightIntensity | Method::Combine => {
                Self::Color(vector(value)?)
            }
            Method::ShootsShadowRay => {
                Self::Flag(value.as_bool().ok_or("\"expect\" must be true or false")?)
            }
            Method::ShadowRay => Self::ShadowRay(if value.is_null() {
                None
            } else {
                let field =
                    |key: &str| value.get(key).ok_or(format!("\"expect\" has no \"{key}\""));
                let t_max = field("t_max")?
                    .as_f64()
                    .ok_or("\"expect\".t_max must be a number")?;
                Some((
                    Ray {
                        origin: vector(field("origin")?)?,
                        direction: vector(field("direction")?)?,
                    },
                    t_max,
                ))
            }),
        })
    }

    /// The answer as a report prints it.
    #[must_use]
    pub fn text(&self) -> String {
        let x = exact;
        match *self {
            Self::Hit(None) => "no hit".to_string(),
            Self::Hit(Some(t)) => format!("t = {}", x(t)),
            Self::Vector(v) | Self::Color(v) | Self::Direction(Some(v)) | Self::Point(v) => {
                format!("({}, {}, {})", x(v.x), x(v.y), x(v.z))
            }
            Self::Direction(None) => "none (total internal reflection)".to_string(),
            Self::Flag(true) => "yes".to_string(),
            Self::Flag(false) => "no".to_string(),
            Self::ShadowRay(None) => "no shadow ray".to_string(),
            Self::ShadowRay(Some((ray, t_max))) => format!(
                "origin {}, direction {}, t_max {t_max}",
                vec3(ray.origin),
                vec3(ray.direction)
            ),
            Self::Number(n) => x(n),
            Self::Weights(ws, wt) => format!("weight · Ws = {}, weight · Wt = {}", x(ws), x(wt)),
        }
    }
}

/// A number with every digit it has, as the shortest text that reads back as it: tiny and
/// huge ones with an exponent (`4.440892098500626e-16`, not sixteen zeros first).
#[must_use]
pub fn exact(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e15).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A number as a report's one-line call prints it: as it is when that is short (`1.5`,
/// `-1e-8`, `0.0001`), else with ten significant digits, so that a grazing `1 − 10⁻⁹` is
/// not `1` and a far sphere's direction not `(0, 0, 1)`.
#[must_use]
pub fn digits(x: f64) -> String {
    let plain = format!("{x}");
    if plain.len() <= 8 || !x.is_finite() {
        return plain;
    }
    let magnitude = x.abs();
    if (1e-4..1e6).contains(&magnitude) {
        // Ten significant digits: those before the point count, the zeros just after it
        // (in a number below 1) do not.
        let decimals = if magnitude >= 1.0 {
            9usize.saturating_sub(magnitude.log10().floor() as usize)
        } else {
            10 + (-magnitude.log10()).floor() as usize
        };
        let text = format!("{x:.decimals$}");
        let text = text.trim_end_matches('0').trim_end_matches('.');
        text.to_string()
    } else {
        let text = format!("{x:.9e}");
        let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        format!("{mantissa}e{exponent}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stages::kernels::Robust;

    #[test]
    fn a_number_keeps_the_digits_that_tell_it_apart() {
        assert_eq!(digits(1.5), "1.5");
        assert_eq!(digits(-1e-8), "-1e-8");
        assert_eq!(digits(0.0), "0");
        assert_eq!(digits(f64::INFINITY), "inf");
        assert_eq!(digits(0.9999999983), "0.9999999983");
        assert_eq!(digits(0.7071067811865475), "0.7071067812");
        assert_eq!(digits(-0.00004999999991499999), "-4.999999991e-5");
        assert_eq!(digits(10000.187621011402), "10000.18762");
        assert_eq!(digits(0.001234567890123), "0.00123456789");
        assert_eq!(digits(1.0 - 1e-12), "1");
        assert_eq!(exact(4.440892098500626e-16), "4.440892098500626e-16");
        assert_eq!(exact(0.25), "0.25");
    }

    #[test]
    fn a_call_reads_back_what_it_needs_and_runs() {
        let object = json!({"e": [0, 0, -5], "d": [0, 0, 1], "c": [0, 0, 0], "r": 1});
        let call = Call::from_json(Method::IntersectSphere, object.as_object().unwrap()).unwrap();
        // e = (0, 0, −5), d = z, unit sphere at the origin: t = 5 − 1 = 4.
        assert_eq!(call.run(&Robust), Answer::Hit(Some(4.0)));
        assert!(call
            .short()
            .starts_with("intersect_sphere(e = (0, 0, -5), d = (0, 0, 1)"));
        let missing = json!({"e": [0, 0, -5], "d": [0, 0, 1], "c": [0, 0, 0]});
        assert_eq!(
            Call::from_json(Method::IntersectSphere, missing.as_object().unwrap()),
            Err("no \"r\"".to_string())
        );
    }

    #[test]
    fn answers_round_trip_through_json() {
        let answers = [
            (Method::IntersectSphere, Answer::Hit(Some(4.5))),
            (Method::IntersectPolygon, Answer::Hit(None)),
            (Method::Refract, Answer::Direction(None)),
            (Method::Reflect, Answer::Vector(Vec3::new(0.5, -0.25, 1.0))),
            (Method::ShootsShadowRay, Answer::Flag(true)),
            (
                Method::ShadowRay,
                Answer::ShadowRay(Some((
                    Ray {
                        origin: Vec3::ONE,
                        direction: Vec3::Y,
                    },
                    2.5,
                ))),
            ),
        ];
        for (method, answer) in answers {
            assert_eq!(Answer::from_json(method, &answer.to_json()), Ok(answer));
        }
        assert!(Answer::from_json(Method::ShootsShadowRay, &json!(1)).is_err());
    }
}
