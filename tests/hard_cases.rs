//! The hard cases of numerical robustness, one named test per case of the catalogue.
//!
//! Each test runs the case's seeded trials through the tracer's own code (see
//! `whitted::teach::robustness`) and asserts its pass criterion on every trial with the robust
//! kernels; where the lecture's naive formulas are known to break the case, it asserts
//! that they do, so that the suite can tell good kernels from bad. Tolerances are in units
//! of the unit roundoff `u` times the magnitudes involved, and exact answers come from a
//! double-double evaluation of the same rounded inputs.

use std::path::Path;

use whitted::ground::math::{Vec3, UNIT_ROUNDOFF};
use whitted::stages::choice::KernelChoice;
use whitted::teach::robustness::{self, hollow_glass_scene, refraction_chain, Effort, Tally};
use whitted::tracer::render::trace_pixels;
use whitted::{scene, Tracer};

const U: f64 = UNIT_ROUNDOFF;

fn run(id: &str, kernels: KernelChoice, effort: Effort) -> Tally {
    let case = robustness::case(id).unwrap_or_else(|| panic!("no case {id}"));
    (case.check)(kernels, effort)
}

/// Asserts that the robust kernels pass every one of at least `min_trials` trials.
fn robust_passes(id: &str, min_trials: u64) {
    let tally = run(id, KernelChoice::Robust, Effort::FULL);
    assert!(
        tally.trials >= min_trials,
        "{id}: only {} trials ran",
        tally.trials
    );
    assert_eq!(
        tally.failures, 0,
        "{id}: {} of {} trials broke the criterion",
        tally.failures, tally.trials
    );
}

/// Asserts that the naive kernels break the case (on a quick run).
fn naive_fails(id: &str) {
    let tally = run(id, KernelChoice::Naive, Effort::QUICK);
    assert!(
        tally.failures > 0,
        "{id}: the naive kernels passed all {} trials; the case no longer tells them apart",
        tally.trials
    );
}

#[test]
fn s1_far_small_spheres_hit_and_miss_correctly() {
    robust_passes("S1", 500_000);
    naive_fails("S1");
}

#[test]
fn s2_near_root_keeps_its_digits_when_the_origin_is_close_to_the_sphere() {
    robust_passes("S2", 400_000);
    naive_fails("S2");
}

#[test]
fn s3_ground_sphere_of_radius_1e6_is_hit_below_the_horizon_accurately() {
    robust_passes("S3", 200_000);
}

#[test]
fn s4_tangent_band_rays_are_classified_by_their_side() {
    robust_passes("S4", 400_000);
    naive_fails("S4");
}

#[test]
fn s5_origin_at_the_centre_and_rays_through_it() {
    robust_passes("S5", 200_000);
    naive_fails("S5");
}

#[test]
fn s6_origin_inside_gives_exactly_one_hit_ahead() {
    robust_passes("S6", 100_000);
    naive_fails("S6");
}

#[test]
fn s7_sphere_behind_the_ray_is_never_hit() {
    robust_passes("S7", 100_000);
}

#[test]
fn r1_s8_spawned_rays_never_hit_their_sphere_again_at_any_scale_or_translation() {
    // 10⁵ rays per scale from 10⁻³ to 10⁴, centres up to 10⁵ from the origin.
    robust_passes("R1", 800_000);
}

#[test]
fn r2_inward_rays_never_leak_through_the_surface_they_leave() {
    robust_passes("R2", 800_000);
    naive_fails("R2");
}

#[test]
fn r3_grazing_outgoing_rays_do_not_hit_their_surface() {
    robust_passes("R3", 200_000);
}

#[test]
fn r4_contact_shadows_under_a_sphere_resting_on_a_polygon() {
    robust_passes("R4", 300_000);
    naive_fails("R4");
}

#[test]
fn r5_shadow_rays_stop_short_of_a_lamp_on_the_ceiling() {
    robust_passes("R5", 300_000);
}

#[test]
fn r6_spawned_origins_lie_on_the_side_the_ray_leaves_on() {
    robust_passes("R6", 300_000);
}

#[test]
fn r7_zero_and_negative_zero_coordinates_spawn_without_re_hits() {
    robust_passes("R7", 100_000);
    assert!((-0.0f64).next_up() > 0.0 && 0.0f64.next_down() < 0.0);
}

#[test]
fn t1_t6_rays_through_shared_edges_and_vertices_of_a_mesh_never_miss() {
    robust_passes("T1", 100_000);
    naive_fails("T1");
}

#[test]
fn t2_tiny_and_huge_polygons_are_hit_through_their_interior() {
    robust_passes("T2", 200_000);
    naive_fails("T2");
}

#[test]
fn t3_rays_spawned_on_a_polygon_never_hit_it_again() {
    robust_passes("T3", 200_000);
}

#[test]
fn t4_rays_parallel_to_or_lying_in_a_polygons_plane_miss_without_nan() {
    robust_passes("T4", 100_000);
}

#[test]
fn t5_degenerate_polygons_are_rejected_at_load() {
    robust_passes("T5", 1_000);
    // And the message names the object and says what is wrong.
    let json = r#"{"camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0], "fov_deg": 40, "width": 4, "height": 4},
        "materials": {"m": {"kd": 1}},
        "objects": [{"name": "sliver", "polygon": {"vertices": [[0, 0, 0], [1, 1, 1], [2, 2, 2]]}, "material": "m"}]}"#;
    let message = scene::parse(json, Path::new("sliver.json"))
        .unwrap_err()
        .to_string();
    assert!(message.contains("sliver.json"), "{message}");
    assert!(message.contains("collinear"), "{message}");
}

#[test]
fn t7_rays_at_the_edges_a_concave_polygon_shares_never_slip_through() {
    robust_passes("T7", 300_000);
    naive_fails("T7");
}

#[test]
fn q1_far_thin_cylinders_and_cones_hit_and_miss_correctly() {
    robust_passes("Q1", 500_000);
    naive_fails("Q1");
}

#[test]
fn q2_inward_rays_cross_thin_tubes_to_the_far_wall() {
    robust_passes("Q2", 400_000);
    naive_fails("Q2");
}

#[test]
fn f1_total_internal_reflection_across_the_critical_angle_never_gives_nan() {
    robust_passes("F1", 60_000);
    naive_fails("F1");
}

#[test]
fn f2_snell_invariant_on_a_million_random_cases_both_ways_and_refracting_back() {
    robust_passes("F2", 1_000_000);
}

#[test]
fn f3_a_thousand_chained_reflections_and_refractions_keep_unit_length() {
    robust_passes("F3", 1_000);
}

#[test]
fn f4_total_internal_reflection_hands_kt_to_the_reflection_ray_on_both_sides_of_the_critical_angle()
{
    robust_passes("F4", 5_000);
    // The table says what F4 leaves out, and why.
    let table = robustness::table(&[]);
    assert!(
        table.contains("F4: ") && table.contains("no Fresnel term"),
        "{table}"
    );
}

#[test]
fn f5_concentric_hollow_glass_spheres_pass_a_radial_ray_undeviated() {
    robust_passes("F5", 1_000);
}

#[test]
fn f5_off_axis_ray_obeys_snell_at_all_four_boundaries_of_the_hollow_sphere() {
    // The camera looks past the centre: the ray meets the shell and the bubble obliquely.
    let json = hollow_glass_scene(Vec3::new(0.0, 0.0, -10.0), Vec3::new(0.9, 0.3, 0.0));
    let scene = scene::parse(&json, Path::new("hollow.json")).unwrap();
    let trees = trace_pixels(&Tracer::new(&scene), &[(0, 0)]);
    let chain = refraction_chain(&trees[0]);
    assert_eq!(chain.len(), 5, "viewing ray and four refractions");
    for pair in chain.windows(2) {
        let (parent, child) = (pair[0], pair[1]);
        let hit = parent.hit.as_ref().unwrap();
        let snell = child.snell.unwrap();
        let d = parent.direction.unwrap();
        let t = child.direction.unwrap();
        let sin_i = hit.normal.cross(d).length();
        let sin_t = hit.normal.cross(t).length();
        assert!(
            (snell.eta_i * sin_i - snell.eta_t * sin_t).abs()
                <= 8.0 * U * snell.eta_i.max(snell.eta_t),
            "Snell's law at {}: {} sin θi = {}, {} sin θt = {}",
            hit.object,
            snell.eta_i,
            snell.eta_i * sin_i,
            snell.eta_t,
            snell.eta_t * sin_t
        );
        assert!(sin_i > 0.05, "the ray is really off-axis");
    }
    let etas: Vec<(f64, f64)> = chain[1..]
        .iter()
        .map(|n| (n.snell.unwrap().eta_i, n.snell.unwrap().eta_t))
        .collect();
    assert_eq!(etas, [(1.0, 1.5), (1.5, 1.0), (1.0, 1.5), (1.5, 1.0)]);
    assert!(chain[4].hit.is_none(), "the last ray leaves into the air");
}

#[test]
fn the_naive_kernels_fail_cases_that_the_robust_ones_pass() {
    let rows = robustness::run_all(Effort::QUICK);
    let failing: Vec<&str> = rows
        .iter()
        .filter(|r| r.naive.is_some_and(|(t, _)| t.failures > 0))
        .map(|r| r.case.id)
        .collect();
    for id in ["S1", "S2", "S4", "S6", "R2", "R4", "T1", "T2", "F1"] {
        assert!(
            failing.contains(&id),
            "naive kernels pass {id}: {failing:?}"
        );
    }
    assert!(rows.iter().all(|r| r.robust.0.failures == 0));
    let table = robustness::table(&rows);
    assert!(table.contains("cases failed: naive"), "{table}");
}

// ---------------------------------------------------------------------------------------
// The hard scenes, in pictures.

fn hard_scene(name: &str) -> whitted::Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes/hard")
        .join(name);
    scene::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The scene rendered at its own size with the given kernels, as the PNG stores it.
fn render_bytes(scene: &whitted::Scene, kernels: KernelChoice) -> Vec<u8> {
    let mut tracer = Tracer::new(scene);
    tracer.kernels = kernels;
    let (image, whitted::NoRecorder) =
        whitted::tracer::render::render(&tracer, whitted::tracer::render::RenderOptions::default())
            .unwrap();
    assert!(
        image
            .pixels
            .iter()
            .all(|p| p.is_finite() && p.min_element() >= 0.0),
        "a pixel is NaN, infinite or negative"
    );
    whitted::output::png::to_rgb8(&image, false)
}

/// The share of pixels whose three channels all lie within 1/255 of the other image's.
fn share_within_one_level(a: &[u8], b: &[u8]) -> f64 {
    assert_eq!(a.len(), b.len());
    let close = a
        .chunks(3)
        .zip(b.chunks(3))
        .filter(|(p, q)| p.iter().zip(q.iter()).all(|(x, y)| x.abs_diff(*y) <= 1))
        .count();
    close as f64 / (a.len() / 3) as f64
}

const HARD_SCENES: [&str; 8] = [
    "room.json",
    "room-scaled.json",
    "room-translated.json",
    "room-far.json",
    "tiny-sphere.json",
    "planet.json",
    "glass-on-mirror.json",
    "cube-edge.json",
];

#[test]
fn f6_every_hard_scene_renders_finite_pixels_with_both_kernels() {
    for name in HARD_SCENES {
        let scene = hard_scene(name);
        for kernels in [KernelChoice::Robust, KernelChoice::Naive] {
            let bytes = render_bytes(&scene, kernels);
            assert_eq!(
                bytes.len() as u32,
                3 * scene.camera.width * scene.camera.height,
                "{name}"
            );
        }
    }
}

#[test]
fn s8_r1_the_room_scaled_by_1e_minus_3_or_moved_by_1e5_renders_like_the_original() {
    let original = render_bytes(&hard_scene("room.json"), KernelChoice::Robust);
    for name in ["room-scaled.json", "room-translated.json"] {
        let share = share_within_one_level(
            &original,
            &render_bytes(&hard_scene(name), KernelChoice::Robust),
        );
        assert!(
            share >= 0.995,
            "{name}: only {:.2} % of pixels within 1/255 of the original",
            100.0 * share
        );
    }
    // The naive kernels' fixed epsilon (t > 1e-4) is a tenth of the room's unit once the
    // room is scaled by 1e-3: the small balls lose their shadows.
    let naive = share_within_one_level(
        &original,
        &render_bytes(&hard_scene("room-scaled.json"), KernelChoice::Naive),
    );
    assert!(
        naive < 0.995,
        "the naive kernels render the scaled room like the original ({:.2} %)",
        100.0 * naive
    );
}

#[test]
fn s8_r1_the_room_moved_by_1e12_renders_like_the_original_only_with_robust_kernels() {
    // At 10¹² an ulp is 1.2e-4, more than the naive epsilon: hit points land below their
    // surface and the surfaces shadow themselves (acne). Moved by only 10⁵ (ulp 1.5e-11),
    // f64 hides the problem from both variants.
    let original = render_bytes(&hard_scene("room.json"), KernelChoice::Robust);
    let far = hard_scene("room-far.json");
    let robust = share_within_one_level(&original, &render_bytes(&far, KernelChoice::Robust));
    assert!(robust >= 0.995, "robust: {:.2} %", 100.0 * robust);
    let naive = share_within_one_level(&original, &render_bytes(&far, KernelChoice::Naive));
    assert!(naive < 0.995, "naive: {:.2} %", 100.0 * naive);
    let moved = share_within_one_level(
        &original,
        &render_bytes(&hard_scene("room-translated.json"), KernelChoice::Naive),
    );
    assert!(
        moved >= 0.995,
        "naive, moved by 1e5: {:.2} %",
        100.0 * moved
    );
}

/// The pictures of `lessons/10-numerical-stability.md`: each is what
/// `whitted render scenes/hard/SCENE.json --kernels K -o 10-SCENE-K.png` makes.
#[test]
fn the_lessons_pictures_are_what_the_commands_make_today() {
    let images = Path::new(env!("CARGO_MANIFEST_DIR")).join("lessons/images");
    for name in [
        "room-scaled",
        "room-translated",
        "room-far",
        "tiny-sphere",
        "cube-edge",
    ] {
        let scene = hard_scene(&format!("{name}.json"));
        for (variant, kernels) in [
            ("naive", KernelChoice::Naive),
            ("robust", KernelChoice::Robust),
        ] {
            let file = images.join(format!("10-{name}-{variant}.png"));
            let committed = image::open(&file)
                .unwrap_or_else(|e| panic!("{}: {e}", file.display()))
                .to_rgb8();
            assert_eq!(
                (committed.width(), committed.height()),
                (scene.camera.width, scene.camera.height),
                "{}",
                file.display()
            );
            let fresh = render_bytes(&scene, kernels);
            let worst = committed
                .as_raw()
                .iter()
                .zip(&fresh)
                .map(|(a, b)| a.abs_diff(*b))
                .max()
                .unwrap_or(0);
            assert!(
                worst <= 1,
                "{}: differs by {worst}/255 from today's render",
                file.display()
            );
        }
    }
}

/// Viewing rays of the three middle columns that hit the cube but slip between the two
/// faces turned to the eye (they then hit a far face from inside, or nothing).
fn cracks(kernels: KernelChoice) -> usize {
    let scene = hard_scene("cube-edge.json");
    let mut tracer = Tracer::new(&scene);
    tracer.kernels = kernels;
    let (w, h) = (scene.camera.width, scene.camera.height);
    let pixels: Vec<(u32, u32)> = (w / 2 - 1..=w / 2 + 1)
        .flat_map(|x| (h / 4..3 * h / 4).map(move |y| (x, y)))
        .collect();
    trace_pixels(&tracer, &pixels)
        .iter()
        .filter(|tree| {
            let hit = tree.samples[0].hit.as_ref();
            !hit.is_some_and(|h| !h.inside && (h.object == "face -x" || h.object == "face -z"))
        })
        .count()
}

#[test]
fn t1_a_cube_of_polygons_seen_along_an_edge_shows_no_crack() {
    // The eye looks straight at the vertical edge where faces −x and −z meet.
    assert_eq!(cracks(KernelChoice::Robust), 0);
    assert!(
        cracks(KernelChoice::Naive) > 0,
        "the naive polygon test should let rays slip through the shared edge"
    );
}

#[test]
fn r4_the_tiny_sphere_casts_its_contact_shadow_only_with_robust_kernels() {
    // The ray through pixel (60, 72) meets the tile just beside the tiny ball, in its shadow.
    let scene = hard_scene("tiny-sphere.json");
    let shadow_of = |kernels| {
        let mut tracer = Tracer::new(&scene);
        tracer.kernels = kernels;
        let tree = trace_pixels(&tracer, &[(60, 72)]).remove(0);
        let viewing = &tree.samples[0];
        assert_eq!(
            viewing.hit.as_ref().map(|h| h.object.as_str()),
            Some("tile")
        );
        viewing.children[0].outcome
    };
    assert_eq!(
        shadow_of(KernelChoice::Robust),
        whitted::record::recorder::Outcome::Blocked
    );
    assert_eq!(
        shadow_of(KernelChoice::Naive),
        whitted::record::recorder::Outcome::Lit
    );
}
