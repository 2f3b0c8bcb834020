//! The formula catalogue: every formula `whitted explain` prints, once, with its plain-text
//! and TeX forms, where it comes from, the lesson that teaches it and the function that
//! computes it.
//!
//! Most come from the lecture and cite its slide ([`Source::Slides`], the slides' page
//! numbers, checked against [`super::slides::SLIDES`]). The rest are this project's
//! additions, which the lecture needs but does not write down: the camera model, the Phong
//! and ambient shading, the mirror direction, the texture lookups, the filtered shadow and
//! the robust kernels; each names the paper or book it follows ([`Source::Addition`]).
//!
//! `whitted explain` prints a line of [`Formula::text`] before substituting numbers, with
//! its source; the lessons quote it, and the documentation of each function named by
//! [`Formula::function`] quotes it too (a test below reads the source and checks, so the
//! three cannot drift apart). The symbols are those of `lessons/00-notation.md`.

use std::fmt;

use serde::{Serialize, Serializer};

/// Where a formula comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// The lecture's slides `first` to `last` (the numbers printed under each slide).
    Slides(u32, u32),
    /// Not in the lecture: this project's addition, and the paper or book it follows.
    Addition(&'static str),
}

/// The lines of a formula whose source is not the formula's own: (the formula's id, the
/// start of the line, its source). A formula that mixes the lecture's lines with the
/// project's (the weight on total internal reflection) or with another slide's (the depth
/// limit of slide 10, the point `pt` that slide 20 names) cites each line where it is from.
pub const LINE_SOURCES: &[(&str, &str, Source)] = &[
    (
        "polygon.plane",
        "pt = e + t d",
        Source::Slides(20, 20),
    ),
    (
        "recursion.weight",
        "weight' = weight · (Ks + Kt)",
        Source::Addition(
            "this project's: on total internal reflection the reflection ray carries the refraction's Kt too",
        ),
    ),
    (
        "recursion.weight",
        "depth' > max_depth",
        Source::Slides(10, 10),
    ),
    (
        "recursion.sum",
        "color = Il + (Ks + Kt)·Is",
        Source::Addition(
            "this project's: on total internal reflection Kt joins Ks and It is not traced",
        ),
    ),
];

/// One slide of the lecture.
const fn slide(n: u32) -> Source {
    Source::Slides(n, n)
}

impl fmt::Display for Source {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Source::Slides(a, b) if a == b => write!(f, "slide {a}"),
            Source::Slides(a, b) => write!(f, "slides {a}-{b}"),
            Source::Addition(from) => write!(f, "addition: {from}"),
        }
    }
}

impl Serialize for Source {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

/// One formula.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Formula {
    /// Short stable identifier, e.g. `"sphere.quadratic"`.
    pub id: &'static str,
    /// What it computes, in words.
    pub name: &'static str,
    /// The formula in plain text (Unicode), one or more lines; `explain` prints them one at
    /// a time.
    pub text: &'static str,
    /// The same in TeX, for markdown pages (`$$ … $$`).
    pub tex: &'static str,
    /// The slide it is on, or the source of an addition.
    pub source: Source,
    /// The lesson that introduces it (a file under `lessons/`).
    pub lesson: &'static str,
    /// Where it is computed: `file: function` (a method as `Type::method`).
    pub function: &'static str,
}

/// Every formula, in the order of the lessons.
pub const CATALOGUE: &[Formula] = &[
    Formula {
        id: "camera.image_plane",
        name: "the pixel's point on the image plane",
        text: "h = tan(fov / 2),  a = width / height\nu = (2·sx / width − 1) · h · a\nv = (1 − 2·sy / height) · h\nP = e + forward + u·right + v·up",
        tex: r"P = e + \mathit{forward} + u\,\mathit{right} + v\,\mathit{up},\quad u = \left(\frac{2 s_x}{w} - 1\right) h\,a,\quad v = \left(1 - \frac{2 s_y}{h_{px}}\right) h,\quad h = \tan\frac{\mathit{fov}}{2}",
        source: Source::Addition("pinhole camera, Shirley & Marschner ch. 4"),
        lesson: "01-camera-and-viewing-rays.md",
        function: "src/scene/camera.rs: Camera::image_plane_point",
    },
    Formula {
        id: "camera.viewing_ray",
        name: "the viewing ray's direction, from the view point through the pixel",
        text: "d = normalize(P − e)",
        tex: r"d = \frac{P - e}{\lVert P - e \rVert}",
        source: slide(11),
        lesson: "01-camera-and-viewing-rays.md",
        function: "src/scene/camera.rs: Camera::viewing_ray",
    },
    Formula {
        id: "ray.point",
        name: "the point at parameter t along the ray e + t d",
        text: "p = e + t d",
        tex: r"p = e + t\,d",
        source: slide(13),
        lesson: "02-ray-sphere-intersection.md",
        function: "src/ground/ray.rs: Ray::at",
    },
    Formula {
        id: "ray.spawn",
        name: "where a secondary ray starts: just off the surface, on the side it leaves on",
        text: "origin = p + offset · n,  the offset just past p's rounding error, on the side the ray leaves on",
        tex: r"o = p + \delta\, n,\quad \delta > \text{the rounding error of } p",
        source: Source::Addition("pbrt-v4's spawned ray origins (Pharr, Jakob and Humphreys, section 6.8.6)"),
        lesson: "10-numerical-stability.md",
        function: "src/stages/spawning.rs: Spawning::spawn_origin",
    },
    Formula {
        id: "sphere.quadratic",
        name: "the ray-sphere quadratic A t² + B t + C = 0, in the slide's components and as vectors",
        text: "A = xd² + yd² + zd² = d · d\nB = 2[xd(x0 − xc) + yd(y0 − yc) + zd(z0 − zc)] = 2 d · (e − c)\nC = (x0 − xc)² + (y0 − yc)² + (z0 − zc)² − R² = (e − c) · (e − c) − R²",
        tex: r"A = x_d^2 + y_d^2 + z_d^2,\quad B = 2[x_d(x_0 - x_c) + y_d(y_0 - y_c) + z_d(z_0 - z_c)],\quad C = (x_0 - x_c)^2 + (y_0 - y_c)^2 + (z_0 - z_c)^2 - R^2",
        source: slide(15),
        lesson: "02-ray-sphere-intersection.md",
        function: "src/geometry/sphere.rs: SphereQuadratic::new",
    },
    Formula {
        id: "sphere.discriminant",
        name: "the sphere's discriminant: < 0 no hit, = 0 tangent, > 0 two hits",
        text: "B² − 4C",
        tex: r"B^2 - 4C",
        source: slide(16),
        lesson: "02-ray-sphere-intersection.md",
        function: "src/geometry/sphere.rs: SphereQuadratic::discriminant",
    },
    Formula {
        id: "sphere.roots",
        name: "the sphere's two roots; the smallest t > 0 is the hit",
        text: "t = (−B ∓ √(B² − 4C)) / 2",
        tex: r"t_{0,1} = \frac{-B \mp \sqrt{B^2 - 4C}}{2}",
        source: slide(16),
        lesson: "02-ray-sphere-intersection.md",
        function: "src/geometry/sphere.rs: intersect_sphere_naive",
    },
    Formula {
        id: "sphere.normal",
        name: "the sphere's unit normal at the hit",
        text: "n = ((xi − xc)/R, (yi − yc)/R, (zi − zc)/R)",
        tex: r"n = \left(\frac{x_i - x_c}{R}, \frac{y_i - y_c}{R}, \frac{z_i - z_c}{R}\right)",
        source: slide(16),
        lesson: "02-ray-sphere-intersection.md",
        function: "src/geometry/sphere.rs: sphere_normal",
    },
    Formula {
        id: "hit.facing",
        name: "the normal turned to face the incoming ray (slide 26's n · I = cos θi needs it)",
        text: "n = −n if d · n > 0",
        tex: r"n \leftarrow -n \text{ if } d \cdot n > 0",
        source: Source::Addition("face-forward normal, pbrt-v4 FaceForward"),
        lesson: "07-refraction.md",
        function: "src/stages/refraction.rs: facing",
    },
    Formula {
        id: "polygon.normal",
        name: "the polygon's plane normal, not normalised",
        text: "np = (p1 − p0) × (p2 − p0)",
        tex: r"n_p = (p_1 - p_0) \times (p_2 - p_0)",
        source: slide(18),
        lesson: "03-ray-polygon-intersection.md",
        function: "src/geometry/polygon.rs: Polygon::lecture_normal",
    },
    Formula {
        id: "polygon.plane",
        name: "where the ray meets the polygon's plane (none when d · np = 0)",
        text: "d · np\nt = ((p0 − e) · np) / (d · np)\npt = e + t d",
        tex: r"t = \frac{(p_0 - e) \cdot n_p}{d \cdot n_p},\quad p_t = e + t\,d",
        source: slide(18),
        lesson: "03-ray-polygon-intersection.md",
        function: "src/geometry/polygon.rs: intersect_polygon_naive",
    },
    Formula {
        id: "polygon.edge_normal",
        name: "the perpendicular of polygon edge i, in the polygon's plane",
        text: "qi = np × (pi+1 − pi)",
        tex: r"q_i = n_p \times (p_{i+1} - p_i)",
        source: slide(19),
        lesson: "03-ray-polygon-intersection.md",
        function: "src/geometry/polygon.rs: intersect_polygon_naive",
    },
    Formula {
        id: "polygon.crossings",
        name: "a concave polygon's inside test: Haines' crossings test",
        text: "project p0 … pN−1 and pt onto the coordinate plane where the polygon is largest\nedge (a, b) is crossed iff (a_v ≥ p_v) ≠ (b_v ≥ p_v)  and  a_u + (p_v − a_v)(b_u − a_u)/(b_v − a_v) > p_u\ninside iff the number of crossed edges is odd",
        tex: r"\text{edge } (a, b) \text{ crossed iff } (a_v \ge p_v) \ne (b_v \ge p_v) \text{ and } a_u + \frac{(p_v - a_v)(b_u - a_u)}{b_v - a_v} > p_u;\quad \text{inside iff the count is odd}",
        source: Source::Addition("Haines, Point in Polygon Strategies, Graphics Gems IV"),
        lesson: "03-ray-polygon-intersection.md",
        function: "src/geometry/crossings.rs: crossings",
    },
    Formula {
        id: "triangle.smooth_normal",
        name: "a smooth triangle's shading normal (Phong's interpolation)",
        text: "ns = normalize(b0 n0 + b1 n1 + b2 n2)",
        tex: r"n_s = \frac{b_0 n_0 + b_1 n_1 + b_2 n_2}{\lVert b_0 n_0 + b_1 n_1 + b_2 n_2 \rVert}",
        source: Source::Addition("Phong shading, Phong 1975"),
        lesson: "03-ray-polygon-intersection.md",
        function: "src/geometry/triangle.rs: smooth_normal",
    },
    Formula {
        id: "cylinder.quadratic",
        name: "the ray-cylinder quadratic A t² + B t + C = 0",
        text: "d⊥ = d − (d · a) a\nf⊥ = f − (f · a) a,   f = e − b\nA = d⊥ · d⊥\nB = 2 d⊥ · f⊥\nC = f⊥ · f⊥ − R²",
        tex: r"d_\perp = d - (d \cdot a)\,a,\quad f_\perp = (e - b) - ((e - b) \cdot a)\,a,\quad A = d_\perp \cdot d_\perp,\ B = 2\, d_\perp \cdot f_\perp,\ C = f_\perp \cdot f_\perp - R^2",
        source: Source::Addition("the ray in the tube's equation, as slides 15-16 for the sphere"),
        lesson: "02-ray-sphere-intersection.md",
        function: "src/geometry/cylinder.rs: cylinder_quadratic",
    },
    Formula {
        id: "cylinder.roots",
        name: "the cylinder's roots; only those between the open ends count",
        text: "B² − 4AC\nt = (−B ∓ √(B² − 4AC)) / 2A\n0 ≤ z(t) ≤ h,   z(t) = (e + t d − b) · a",
        tex: r"t_{0,1} = \frac{-B \mp \sqrt{B^2 - 4AC}}{2A},\quad 0 \le (e + t\,d - b) \cdot a \le h",
        source: Source::Addition("the roots as on slide 16, between the ends"),
        lesson: "02-ray-sphere-intersection.md",
        function: "src/geometry/cylinder.rs: intersect_cylinder_naive",
    },
    Formula {
        id: "cylinder.normal",
        name: "the cylinder's unit normal at the hit",
        text: "n = (p − b − ((p − b) · a) a) / R",
        tex: r"n = \frac{p - b - ((p - b) \cdot a)\, a}{R}",
        source: Source::Addition("the gradient of the cylinder's implicit equation"),
        lesson: "02-ray-sphere-intersection.md",
        function: "src/geometry/cylinder.rs: cylinder_normal",
    },
    Formula {
        id: "cone.quadratic",
        name: "the ray-cone quadratic in the cone's frame, x² + y² = (rb − k z)²",
        text: "k = (rb − rt) / h\nA = dx² + dy² − k² dz²\nB = 2 (ex dx + ey dy + k dz (rb − k ez))\nC = ex² + ey² − (rb − k ez)²",
        tex: r"A = d_x^2 + d_y^2 - k^2 d_z^2,\quad B = 2\,(e_x d_x + e_y d_y + k\, d_z (r_b - k\, e_z)),\quad C = e_x^2 + e_y^2 - (r_b - k\, e_z)^2",
        source: Source::Addition("the ray in the cone's equation, as slides 15-16 for the sphere"),
        lesson: "02-ray-sphere-intersection.md",
        function: "src/geometry/cone.rs: cone_quadratic",
    },
    Formula {
        id: "cone.roots",
        name: "the cone's roots; only those between the open ends count",
        text: "B² − 4AC\nt = (−B ∓ √(B² − 4AC)) / 2A\n0 ≤ z(t) ≤ h,   z(t) = ez + t dz",
        tex: r"t_{0,1} = \frac{-B \mp \sqrt{B^2 - 4AC}}{2A},\quad 0 \le e_z + t\, d_z \le h",
        source: Source::Addition("the roots as on slide 16, between the ends"),
        lesson: "02-ray-sphere-intersection.md",
        function: "src/geometry/cone.rs: intersect_cone_naive",
    },
    Formula {
        id: "cone.normal",
        name: "the cone's unit normal at the hit",
        text: "p⊥ = p − b − ((p − b) · a) a\nn = (p⊥ + k |p⊥| a) / (|p⊥| √(1 + k²))",
        tex: r"n = \frac{p_\perp + k \lVert p_\perp \rVert a}{\lVert p_\perp \rVert \sqrt{1 + k^2}}",
        source: Source::Addition("the gradient of the cone's implicit equation"),
        lesson: "02-ray-sphere-intersection.md",
        function: "src/geometry/cone.rs: cone_normal",
    },
    Formula {
        id: "axial.cap",
        name: "a capped cylinder's or cone's end disc, crossed in its plane",
        text: "t = (z_cap − ez) / dz\n(ex + t dx)² + (ey + t dy)² ≤ r_cap²",
        tex: r"t = \frac{z_{cap} - e_z}{d_z},\quad (e_x + t d_x)^2 + (e_y + t d_y)^2 \le r_{cap}^2",
        source: Source::Addition("the plane of an end disc, as slide 18 for the polygon's plane"),
        lesson: "02-ray-sphere-intersection.md",
        function: "src/geometry/axial.rs: cap_roots",
    },
    Formula {
        id: "polygon.edge_test",
        name: "the polygon's edge test: inside when on the inner side of every edge",
        text: "(pt − pi) · qi ≥ 0",
        tex: r"(p_t - p_i) \cdot q_i \ge 0 \text{ for every } i",
        source: slide(20),
        lesson: "03-ray-polygon-intersection.md",
        function: "src/geometry/polygon.rs: intersect_polygon_naive",
    },
    Formula {
        id: "polygon.unit_normal",
        name: "the polygon's unit normal, for shading",
        text: "n = np / |np|",
        tex: r"n = \frac{n_p}{\lVert n_p \rVert}",
        source: Source::Addition("slide 18's np scaled to unit length; the robust kernels take Newell's normal instead, Tampieri in Graphics Gems III"),
        lesson: "03-ray-polygon-intersection.md",
        function: "src/geometry/polygon.rs: Polygon::new",
    },
    Formula {
        id: "sphere.stable_roots",
        name: "the sphere's roots computed so that they keep their digits",
        text: "Δ = R² − |f − (f · d̂) d̂|²\nq = −(b + sign(b) √(A·Δ))\nt0 = q / A,   t1 = C / q",
        tex: r"\Delta = R^2 - \lVert f - (f \cdot \hat d)\hat d \rVert^2,\quad q = -(b + \operatorname{sign}(b)\sqrt{A\Delta}),\quad t_0 = q/A,\ t_1 = C/q",
        source: Source::Addition("Hearn & Baker; Ray Tracing Gems ch. 7"),
        lesson: "10-numerical-stability.md",
        function: "src/geometry/sphere.rs: sphere_roots",
    },
    Formula {
        id: "polygon.watertight",
        name: "the watertight ray-triangle test on the polygon's fan triangles",
        text: "e0 = x1 y2 − y1 x2,  e1 = x2 y0 − y2 x0,  e2 = x0 y1 − y0 x1\nt = (e0 z0 + e1 z1 + e2 z2) / (e0 + e1 + e2)",
        tex: r"t = \frac{e_0 z_0 + e_1 z_1 + e_2 z_2}{e_0 + e_1 + e_2}",
        source: Source::Addition("Woop, Benthin & Wald 2013"),
        lesson: "10-numerical-stability.md",
        function: "src/geometry/polygon.rs: intersect_triangle",
    },
    Formula {
        id: "shading.ambient",
        name: "the ambient term",
        text: "ambient = Ia · Kd · Cd",
        tex: r"I_a K_d C_d",
        source: Source::Addition("ambient term, Hearn & Baker"),
        lesson: "04-local-illumination.md",
        function: "src/stages/shading.rs: ambient",
    },
    Formula {
        id: "light.direction",
        name: "the light direction L, the unit vector to a light",
        text: "L = (light − p) / |light − p|",
        tex: r"L = \frac{\mathit{light} - p}{\lVert \mathit{light} - p \rVert}",
        source: Source::Addition("the unit vector to a point light; slide 24 names the light direction without a formula"),
        lesson: "04-local-illumination.md",
        function: "src/scene/light.rs: to_light",
    },
    Formula {
        id: "shading.diffuse",
        name: "Lambert's diffuse term for one light",
        text: "diffuse = Kd · Cd · (n · L)",
        tex: r"K_d\, C_d\, (n \cdot L)",
        source: Source::Addition("Lambert's cosine law, 1760"),
        lesson: "04-local-illumination.md",
        function: "src/stages/shading.rs: diffuse",
    },
    Formula {
        id: "shading.highlight",
        name: "Phong's highlight for one light",
        text: "Rl = 2 (n · L) n − L,  V = −d\nhighlight = Ksp · (Rl · V)^α",
        tex: r"K_{sp} (R_l \cdot V)^\alpha,\quad R_l = 2 (n \cdot L)\, n - L",
        source: Source::Addition("Phong 1975"),
        lesson: "04-local-illumination.md",
        function: "src/stages/shading.rs: phong_highlight",
    },
    Formula {
        id: "shading.light",
        name: "one light's term of the local intensity",
        text: "Sj · Ij · (diffuse + highlight)",
        tex: r"S_j I_j \left(K_d C_d (n \cdot L) + K_{sp} (R_l \cdot V)^\alpha\right)",
        source: Source::Addition("Phong 1975"),
        lesson: "04-local-illumination.md",
        function: "src/stages/shading.rs: Shading::light_intensity",
    },
    Formula {
        id: "shading.local",
        name: "the local intensity",
        text: "Il = Ia · Kd · Cd  +  Σj Sj · Ij · (Kd · Cd · (n · L) + Ksp · (Rl · V)^α)\nIl = ambient + Σj light terms",
        tex: r"I_l = I_a K_d C_d + \sum_j S_j I_j \left(K_d C_d (n \cdot L) + K_{sp} (R_l \cdot V)^\alpha\right)",
        source: Source::Addition("Phong 1975; slide 8 names Il but gives no formula"),
        lesson: "04-local-illumination.md",
        function: "src/tracer/pass.rs: Pass::local_intensity",
    },
    Formula {
        id: "shadow.facing",
        name: "no shadow ray is needed when the light is behind the surface",
        text: "n · L\nn · L ≤ 0: no shadow ray",
        tex: r"n \cdot L \le 0 \Rightarrow \text{no shadow ray}",
        source: slide(24),
        lesson: "05-shadows.md",
        function: "src/stages/shadow.rs: faces_light",
    },
    Formula {
        id: "shadow.transmittance",
        name: "what the shadow ray lets through",
        text: "S = Π Kt over the surfaces crossed in (0, t_max);  S = 0 at the first opaque one",
        tex: r"S = \prod K_t \text{ over the surfaces crossed};\ S = 0 \text{ at an opaque one}",
        source: Source::Addition("this project's; slide 24 leaves partially transparent objects open"),
        lesson: "05-shadows.md",
        function: "src/stages/shadow.rs: Shadows::shadow_filter",
    },
    Formula {
        id: "accel.list",
        name: "the lecture's search: an intersection test for every object, the closest hit kept",
        text: "for each object i: t_i = intersect(ray, object i);  P = the hit with the smallest t_i\ntests = N",
        tex: r"P = \arg\min_i t_i \text{ over all } N \text{ objects};\quad \mathit{tests} = N",
        source: Source::Slides(12, 13),
        lesson: "12-acceleration.md",
        function: "src/search/list.rs: ObjectList::closest_hit",
    },
    Formula {
        id: "accel.spheres",
        name: "bounding spheres: a group's objects tested only when the ray meets its sphere",
        text: "skip group g if the ray misses its sphere: |f − (f · d) d| > R,  f = e − c\ntests = the objects of the groups whose sphere the ray meets",
        tex: r"\text{skip } g \text{ if } |f - (f \cdot d)\,d| > R,\ f = c - e;\quad \mathit{tests} = \textstyle\sum_{g \text{ met}} N_g",
        source: Source::Addition("slide 14's bounding volumes, grouped by this project: about √N objects a sphere"),
        lesson: "12-acceleration.md",
        function: "src/search/spheres.rs: BoundingSpheres::closest_hit",
    },
    Formula {
        id: "accel.bvh",
        name: "the BVH: boxes in boxes, a missed box skipped with all it holds",
        text: "skip a box the ray misses, or enters beyond the best t so far\nleaf: test its objects;  node: its two boxes, the nearer first\ntests = the objects of the leaves reached",
        tex: r"\text{skip a box with } t_\text{enter} > t_\text{best};\quad \mathit{tests} = \textstyle\sum_{\text{leaves reached}} N_\ell",
        source: Source::Addition("bounding volume hierarchy, Kay & Kajiya 1986; boxes split by the surface area heuristic, MacDonald & Booth 1990"),
        lesson: "12-acceleration.md",
        function: "src/search/bvh.rs: Bvh::closest_hit",
    },
    Formula {
        id: "reflection.direction",
        name: "the mirror direction of the reflection ray",
        text: "Rs = d − 2 (d · n) n",
        tex: r"R_s = d - 2 (d \cdot n)\, n",
        source: Source::Addition("Whitted 1980 (R = V′ + 2N)"),
        lesson: "06-reflection.md",
        function: "src/stages/reflection.rs: reflect",
    },
    Formula {
        id: "recursion.weight",
        name: "a child ray's weight (the slide's Ws and Wt taken as Ks and Kt), and the cut",
        text: "weight' = weight · Ks\nweight' = weight · (Ks + Kt)\nweight' = weight · Kt\nweight' < MinWeight: not traced\ndepth' > max_depth: not traced",
        tex: r"w' = w\,K_s \text{ or } w\,K_t;\quad w' < \mathit{MinWeight} \Rightarrow \text{not traced}",
        source: slide(12),
        lesson: "08-recursion-and-the-ray-tree.md",
        function: "src/stages/recursion.rs: Recursion::weights",
    },
    Formula {
        id: "refraction.indices",
        name: "the indices of refraction on either side and their ratio",
        text: "ηi, ηt, ηr = ηi / ηt",
        tex: r"\eta_r = \eta_i / \eta_t",
        source: Source::Slides(25, 26),
        lesson: "07-refraction.md",
        function: "src/stages/refraction.rs: Snell::eta_r",
    },
    Formula {
        id: "refraction.cos_i",
        name: "the cosine of the angle of incidence, for refraction",
        text: "cos θi = n · I,  I = −d",
        tex: r"\cos\theta_i = n \cdot I,\quad I = -d",
        source: slide(26),
        lesson: "07-refraction.md",
        function: "src/stages/refraction.rs: Snell::new",
    },
    Formula {
        id: "refraction.radicand",
        name: "the refraction radicand; negative means total internal reflection",
        text: "k = 1 − ηr² (1 − cos² θi),    ηr = ηi / ηt",
        tex: r"k = 1 - \eta_r^2 (1 - \cos^2\theta_i),\quad \eta_r = \eta_i / \eta_t",
        source: slide(26),
        lesson: "07-refraction.md",
        function: "src/stages/refraction.rs: refraction_radicand",
    },
    Formula {
        id: "refraction.direction",
        name: "the refracted direction",
        text: "T = [ηr (n · I) − √(1 − ηr² (1 − (n · I)²))] n − ηr I,     I = −d",
        tex: r"T = \left[\eta_r (n \cdot I) - \sqrt{1 - \eta_r^2 (1 - (n \cdot I)^2)}\right] n - \eta_r I",
        source: slide(26),
        lesson: "07-refraction.md",
        function: "src/stages/refraction.rs: refract",
    },
    Formula {
        id: "refraction.snell",
        name: "Snell's law, checked on the refracted ray",
        text: "ηi sin θi = ηt sin θt",
        tex: r"\eta_i \sin\theta_i = \eta_t \sin\theta_t",
        source: slide(25),
        lesson: "07-refraction.md",
        function: "src/stages/refraction.rs: Snell::sin_i",
    },
    Formula {
        id: "texture.sphere_uv",
        name: "a sphere's texture coordinates",
        text: "u = φ / 2π,  φ = atan2(nz, nx) in [0, 2π)\nv = θ / π,   θ = acos(ny)",
        tex: r"u = \frac{\varphi}{2\pi},\ \varphi = \operatorname{atan2}(n_z, n_x);\quad v = \frac{\theta}{\pi},\ \theta = \arccos n_y",
        source: Source::Addition("latitude-longitude mapping, pbrt-v4 §6.2 with y up"),
        lesson: "09-textures.md",
        function: "src/geometry/mod.rs: Shape::uv",
    },
    Formula {
        id: "texture.polygon_uv",
        name: "a polygon's texture coordinates from its vertices' uv",
        text: "(u, v) = the vertices' uv, interpolated at p",
        tex: r"(u, v) = \sum_k b_k\, uv_k",
        source: Source::Addition("barycentric interpolation, pbrt-v4 §6.5"),
        lesson: "09-textures.md",
        function: "src/geometry/mod.rs: Shape::uv",
    },
    Formula {
        id: "texture.planar_uv",
        name: "a polygon's planar texture coordinates, along its first edge",
        text: "(u, v) = ((p − p0) · û, (p − p0) · v̂)",
        tex: r"(u, v) = \left((p - p_0) \cdot \hat u,\ (p - p_0) \cdot \hat v\right)",
        source: Source::Addition("planar mapping, Bier & Sloan 1986"),
        lesson: "09-textures.md",
        function: "src/geometry/mod.rs: Shape::uv",
    },
    Formula {
        id: "texture.axial_uv",
        name: "a cylinder's or cone's texture coordinates",
        text: "u = φ / 2π,  φ = atan2(y, x) in [0, 2π),   v = z / h      (in the frame)",
        tex: r"u = \frac{\varphi}{2\pi},\ \varphi = \operatorname{atan2}(y, x);\quad v = \frac{z}{h}",
        source: Source::Addition("cylindrical mapping, pbrt-v4 §6.3"),
        lesson: "09-textures.md",
        function: "src/geometry/cylinder.rs: axial_uv",
    },
    Formula {
        id: "texture.checker",
        name: "a checkerboard's colour",
        text: "even if (⌊u/size⌋ + ⌊v/size⌋) mod 2 = 0, else odd",
        tex: r"(\lfloor u/\mathit{size} \rfloor + \lfloor v/\mathit{size} \rfloor) \bmod 2 = 0 \Rightarrow \mathit{even}",
        source: Source::Addition("procedural checkerboard, the floor of Whitted 1980"),
        lesson: "09-textures.md",
        function: "src/scene/texture.rs: checker",
    },
    Formula {
        id: "texture.image",
        name: "an image's texel",
        text: "column = ⌊frac(u/size) · width⌋,  row = ⌊frac(v/size) · height⌋",
        tex: r"\mathit{column} = \lfloor \operatorname{frac}(u/\mathit{size})\, w \rfloor,\quad \mathit{row} = \lfloor \operatorname{frac}(v/\mathit{size})\, h \rfloor",
        source: Source::Addition("nearest texel; texture mapping after Catmull 1974"),
        lesson: "09-textures.md",
        function: "src/scene/texture.rs: ImageTexture::texel",
    },
    Formula {
        id: "recursion.sum",
        name: "what a ray brings back",
        text: "color = Il + Ks·Is + Kt·It\ncolor = Il + (Ks + Kt)·Is",
        tex: r"\mathit{color} = I_l + K_s I_s + K_t I_t",
        source: slide(12),
        lesson: "08-recursion-and-the-ray-tree.md",
        function: "src/stages/recursion.rs: Recursion::combine",
    },
    Formula {
        id: "pixel.one",
        name: "the pixel's colour: the colour of its viewing ray",
        text: "pixel = the colour of its one viewing ray",
        tex: r"\mathit{pixel} = \mathit{color}_1",
        source: slide(11),
        lesson: "08-recursion-and-the-ray-tree.md",
        function: "src/stages/sampling.rs: Sampling::sample_weights",
    },
    Formula {
        id: "pixel.mean",
        name: "the pixel's colour from several viewing rays, each with its share wᵢ",
        text: "pixel = Σ wᵢ cᵢ",
        tex: r"\mathit{pixel} = \sum_i w_i c_i",
        source: Source::Addition("supersampling, Whitted 1980"),
        lesson: "11-accuracy-and-cost.md",
        function: "src/stages/sampling.rs: Sampling::sample_weights",
    },
];

/// The formula with this id.
///
/// # Panics
/// If the id is not in [`CATALOGUE`] (a programming error, caught by the tests).
#[must_use]
pub fn formula(id: &str) -> &'static Formula {
    CATALOGUE
        .iter()
        .find(|f| f.id == id)
        .unwrap_or_else(|| panic!("no formula {id:?} in the catalogue"))
}

impl Formula {
    /// The source file of [`Formula::function`].
    #[must_use]
    pub fn file(&self) -> &'static str {
        self.function.split(": ").next().unwrap_or("")
    }

    /// The function's name without its type, e.g. `image_plane_point`.
    #[must_use]
    pub fn function_name(&self) -> &'static str {
        let qualified = self.function.split(": ").nth(1).unwrap_or("");
        qualified.rsplit("::").next().unwrap_or(qualified)
    }

    /// Where the line `line` of [`Formula::text`] comes from: its own entry in
    /// [`LINE_SOURCES`], or the formula's [`Formula::source`].
    #[must_use]
    pub fn source_of(&self, line: &str) -> Source {
        LINE_SOURCES
            .iter()
            .find(|(id, start, _)| *id == self.id && line.starts_with(start))
            .map_or(self.source, |&(_, _, source)| source)
    }

    /// The line of [`Formula::text`] that starts with `start`.
    ///
    /// # Panics
    /// If there is none (a programming error, caught by the tests).
    #[must_use]
    pub fn line(&self, start: &str) -> &'static str {
        self.text
            .lines()
            .find(|l| l.starts_with(start))
            .unwrap_or_else(|| panic!("no line {start:?} in formula {:?}", self.id))
    }

    /// The line about polygon edge `i` (to vertex `j`, the next one): `qi`, `pi` and
    /// `pi+1` of `line` written `q{i}`, `p{i}` and `p{j}`, as `explain` prints them.
    #[must_use]
    pub fn for_edge(line: &str, i: usize, j: usize) -> String {
        line.replace("pi+1", "\u{0}")
            .replace("qi", &format!("q{i}"))
            .replace("pi", &format!("p{i}"))
            .replace('\u{0}', &format!("p{j}"))
    }

    /// True when `printed` is one of this formula's lines, or a line about one polygon
    /// edge (see [`Formula::for_edge`]).
    #[must_use]
    pub fn has_line(&self, printed: &str) -> bool {
        self.text.lines().any(|line| {
            line == printed
                || (line.contains("pi")
                    && (0..64).any(|i| (0..64).any(|j| Formula::for_edge(line, i, j) == printed)))
        })
    }
}

/// The documentation comment (`///` lines, attributes skipped) just above `fn name` in
/// `source`, or `None` if there is no such function.
#[must_use]
pub fn doc_comment_of(source: &str, name: &str) -> Option<String> {
    let lines: Vec<&str> = source.lines().collect();
    let at = lines.iter().position(|line| {
        let line = line.trim_start();
        let line = line.strip_prefix("pub ").unwrap_or(line);
        let line = line.strip_prefix("pub(crate) ").unwrap_or(line);
        line.strip_prefix("fn ").is_some_and(|rest| {
            rest.starts_with(name) && rest[name.len()..].starts_with(['(', '<'])
        })
    })?;
    let mut doc = Vec::new();
    for line in lines[..at].iter().rev() {
        let line = line.trim_start();
        if let Some(text) = line.strip_prefix("///") {
            doc.push(text.strip_prefix(' ').unwrap_or(text));
        } else if line.starts_with("#[") {
            continue;
        } else {
            break;
        }
    }
    doc.reverse();
    Some(doc.join("\n"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_unique_and_lessons_exist() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        for (i, f) in CATALOGUE.iter().enumerate() {
            assert!(
                CATALOGUE[..i].iter().all(|g| g.id != f.id),
                "{} twice",
                f.id
            );
            assert!(
                root.join("lessons").join(f.lesson).is_file(),
                "{}: no lesson {}",
                f.id,
                f.lesson
            );
        }
    }

    #[test]
    fn every_function_quotes_its_formula_in_its_doc_comment() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        for f in CATALOGUE {
            let source = std::fs::read_to_string(root.join(f.file()))
                .unwrap_or_else(|e| panic!("{}: {e}", f.function));
            let doc = doc_comment_of(&source, f.function_name())
                .unwrap_or_else(|| panic!("{}: no such function", f.function));
            for line in f.text.lines() {
                assert!(
                    doc.contains(line),
                    "the doc comment of {} does not quote {:?} ({})",
                    f.function,
                    line,
                    f.id
                );
            }
        }
    }

    /// Every line given a source of its own is a line of its formula, and a line that
    /// mixes the project's rule into a slide's formula cites the project, not the slide.
    #[test]
    fn line_sources_name_lines_of_their_formulas() {
        for (id, start, source) in LINE_SOURCES {
            let f = formula(id);
            let line = f.line(start);
            assert_eq!(f.source_of(line), *source, "{id}: {line}");
            assert_ne!(
                *source, f.source,
                "{id}: {line} repeats the formula's source"
            );
        }
        let weight = formula("recursion.weight");
        assert_eq!(
            weight.source_of("weight' = weight · Kt"),
            Source::Slides(12, 12)
        );
        assert!(matches!(
            weight.source_of("weight' = weight · (Ks + Kt)"),
            Source::Addition(_)
        ));
        assert_eq!(
            weight.source_of("depth' > max_depth: not traced"),
            Source::Slides(10, 10)
        );
        assert_eq!(
            formula("polygon.plane").source_of("pt = e + t d"),
            Source::Slides(20, 20)
        );
    }

    #[test]
    fn doc_comment_reader_finds_the_right_function() {
        let source = "/// one\n#[must_use]\npub fn a() {}\n\n/// two\nfn ab() {}\n";
        assert_eq!(doc_comment_of(source, "a").as_deref(), Some("one"));
        assert_eq!(doc_comment_of(source, "ab").as_deref(), Some("two"));
        assert_eq!(doc_comment_of(source, "b"), None);
        assert!(!doc_comment_of(source, "a").unwrap().contains("two"));
    }
}
