//! The gallery of student stages, graded as a student's program grades them: every case in
//! a child process of this program, with a time limit.
//!
//! Each worked answer of `lessons/coursework/README.md` and each other correct way of writing a
//! formula must get full marks (the naive quadratic all but the numerically hard cases);
//! each template placeholder none; each common mistake must fail with the quantity it gets
//! wrong named at the ray (or unit input) where it goes wrong; a departure from the lecture
//! that changes no colour is a note; a panic, an endless loop and a stack overflow end
//! their cases, and the grader goes on. Run alone: `cargo test --test coursework_gallery`
//! (an argument keeps only the students whose name contains it).

mod correct;
mod more;
mod wrong;

use std::process::ExitCode;
use std::time::{Duration, Instant};

use whitted::coursework::commands::cases_for;
use whitted::coursework::grade::grade;
use whitted::coursework::{
    child_main, Assignment, CaseResult, CheckOptions, Report, Runner, Status,
};

/// Runs `$body` with `$k` bound to the stages of the student named `$name`.
macro_rules! dispatch {
    ($name:expr, |$k:ident| $body:expr) => {
        match $name {
            "answer sphere" => {
                let $k = &correct::sphere::MyStages;
                $body
            }
            "answer polygon" => {
                let $k = &correct::polygon::MyStages;
                $body
            }
            "answer shading" => {
                let $k = &correct::shading::MyStages;
                $body
            }
            "answer shadows" => {
                let $k = &correct::shadows::MyStages;
                $body
            }
            "answer reflection" => {
                let $k = &correct::reflection::MyStages;
                $body
            }
            "answer refraction" => {
                let $k = &correct::refraction::MyStages;
                $body
            }
            "answer recursion" => {
                let $k = &correct::recursion::MyStages;
                $body
            }
            "placeholder sphere" => {
                let $k = &correct::placeholder::sphere::MyStages;
                $body
            }
            "placeholder polygon" => {
                let $k = &correct::placeholder::polygon::MyStages;
                $body
            }
            "placeholder shading" => {
                let $k = &correct::placeholder::shading::MyStages;
                $body
            }
            "placeholder shadows" => {
                let $k = &correct::placeholder::shadows::MyStages;
                $body
            }
            "placeholder reflection" => {
                let $k = &correct::placeholder::reflection::MyStages;
                $body
            }
            "placeholder refraction" => {
                let $k = &correct::placeholder::refraction::MyStages;
                $body
            }
            "placeholder recursion" => {
                let $k = &correct::placeholder::recursion::MyStages;
                $body
            }
            "naive quadratic" => {
                let $k = &correct::NaiveQuadratic;
                $body
            }
            "polygon with the unit normal" => {
                let $k = &correct::PolygonUnitNormal;
                $body
            }
            "Heckbert's refraction" => {
                let $k = &correct::Heckbert;
                $body
            }
            "pbrt's refraction" => {
                let $k = &correct::Pbrt;
                $body
            }
            "shading another way" => {
                let $k = &correct::ShadingOtherwise;
                $body
            }
            "textbook offset" => {
                let $k = &correct::TextbookOffset;
                $body
            }
            "geometric sphere test" => {
                let $k = &correct::GeometricSphere;
                $body
            }
            "Householder reflection" => {
                let $k = &correct::Householder;
                $body
            }
            "fused sum" => {
                let $k = &correct::FusedSum;
                $body
            }
            "far root" => {
                let $k = &wrong::FarRoot;
                $body
            }
            "t < 0 accepted" => {
                let $k = &wrong::NegativeT;
                $body
            }
            "A forgotten" => {
                let $k = &wrong::ForgotA;
                $body
            }
            "edges reversed" => {
                let $k = &wrong::EdgesReversed;
                $body
            }
            "edges strict" => {
                let $k = &wrong::StrictEdges;
                $body
            }
            "ambient missing" => {
                let $k = &wrong::NoAmbient;
                $body
            }
            "light's colour missing" => {
                let $k = &wrong::NoReaching;
                $body
            }
            "mirrored the wrong way" => {
                let $k = &wrong::MirroredWrongSign;
                $body
            }
            "rv unclamped" => {
                let $k = &wrong::RvUnclamped;
                $body
            }
            "no offset" => {
                let $k = &wrong::NoOffset;
                $body
            }
            "past the light" => {
                let $k = &wrong::PastTheLight;
                $body
            }
            "1 − Kt" => {
                let $k = &wrong::OneMinusKt;
                $body
            }
            "normal not turned" => {
                let $k = &wrong::NormalNotTurned;
                $body
            }
            "both by Ks" => {
                let $k = &wrong::BothByKs;
                $body
            }
            "always shoots" => {
                let $k = &wrong::AlwaysShoots;
                $body
            }
            "reflection flipped" => {
                let $k = &wrong::ReflectionFlipped;
                $body
            }
            "eta inverted" => {
                let $k = &wrong::EtaInverted;
                $body
            }
            "TIR ignored" => {
                let $k = &wrong::TirIgnored;
                $body
            }
            "I = d" => {
                let $k = &wrong::IncomingNotReversed;
                $body
            }
            "weights multiplied" => {
                let $k = &wrong::WeightsMultiplied;
                $body
            }
            "panics" => {
                let $k = &wrong::Panics;
                $body
            }
            "loops" => {
                let $k = &wrong::Loops;
                $body
            }
            "loops in a scene" => {
                let $k = &more::LoopsInAScene;
                $body
            }
            "shadow direction not unit" => {
                let $k = &more::ShadowNotUnit;
                $body
            }
            other if other.starts_with("mutant: ") => {
                let $k = &wrong::Mutant(wrong::Mutation::named(other));
                $body
            }
            other => panic!("no student named {other:?}"),
        }
    };
}

/// What a student's report must show.
enum Expect {
    /// Every case passes, without a note.
    Full,
    /// Every case not marked hard passes.
    FullWithoutHard,
    /// No case passes.
    Zero,
    /// Every case passes, and this one has a note containing the text.
    Note(&'static str, &'static str),
    /// These cases fail: (case, quantity, where: the ray path's end or the unit input,
    /// text the hint contains).
    Wrong(&'static [(&'static str, &'static str, &'static str, &'static str)]),
    /// These cases end with this status and a summary containing the text (the pixel, ray
    /// and method where the student's code was), and every case has a result.
    Ends(&'static [(&'static str, Status, &'static str)]),
    /// A unit case fails: a mutant of the reference's stages.
    FailsAUnitCase,
    /// This scene case fails on an answer the guard would not let the tracer use: (case,
    /// quantity, the end of the ray's path, text the finding's detail contains).
    Guarded(&'static str, &'static str, &'static str, &'static str),
}

struct Student {
    name: &'static str,
    assignment: Assignment,
    expect: Expect,
}

fn students() -> Vec<Student> {
    use Assignment::*;
    use Expect::*;
    let s = |name, assignment, expect| Student {
        name,
        assignment,
        expect,
    };
    let mut list = Vec::new();
    for assignment in Assignment::ALL {
        let answer: &'static str = Box::leak(format!("answer {assignment}").into_boxed_str());
        let placeholder: &'static str =
            Box::leak(format!("placeholder {assignment}").into_boxed_str());
        list.push(s(answer, assignment, Full));
        list.push(s(placeholder, assignment, Zero));
    }
    list.extend([
        s("naive quadratic", Sphere, FullWithoutHard),
        s("polygon with the unit normal", Polygon, Full),
        s("Heckbert's refraction", Refraction, Full),
        s("pbrt's refraction", Refraction, Full),
        s("shading another way", Shading, Full),
        s("textbook offset", Sphere, Full),
        s("geometric sphere test", Sphere, Full),
        s("Householder reflection", Reflection, Full),
        s("fused sum", Recursion, Full),
        s(
            "far root",
            Sphere,
            Wrong(&[
                ("ordinary rays", "t", "1 of 4", "far root"),
                ("the spheres scene", "t", "#1 viewing", "far root"),
            ]),
        ),
        s(
            "t < 0 accepted",
            Sphere,
            Wrong(&[
                ("the ray starts inside", "t", "1 of 2", "t < 0"),
                ("the spheres scene", "t", "viewing", "t < 0"),
            ]),
        ),
        s(
            "A forgotten",
            Sphere,
            Wrong(&[("directions that are not unit", "t", "1 of 3", "A forgotten")]),
        ),
        s(
            "edges reversed",
            Polygon,
            Wrong(&[
                ("ordinary rays", "t", "1 of 4", "rejected"),
                ("the lesson's polygons", "t", "#1 viewing", "rejected"),
            ]),
        ),
        s(
            "edges strict",
            Polygon,
            Wrong(&[("on an edge", "t", "1 of 3", "an edge counts as inside")]),
        ),
        s(
            "ambient missing",
            Shading,
            Wrong(&[
                (
                    "the ambient term",
                    "local",
                    "1 of 2",
                    "ambient term is missing",
                ),
                (
                    "two lights",
                    "local",
                    "#1 viewing",
                    "ambient term is missing",
                ),
            ]),
        ),
        s(
            "light's colour missing",
            Shading,
            Wrong(&[(
                "coloured and filtered light",
                "local",
                "1 of 2",
                "Sj · Ij missing",
            )]),
        ),
        s(
            "mirrored the wrong way",
            Shading,
            Wrong(&[
                ("the highlight", "local", "1 of 4", "Rl = 2 (n · L) n − L"),
                (
                    "two lights",
                    "local",
                    "#1 viewing (light 0)",
                    "Rl = 2 (n · L) n − L",
                ),
            ]),
        ),
        s(
            "rv unclamped",
            Shading,
            Wrong(&[
                ("the highlight", "local", "4 of 4", "Rl · V < 0"),
                ("two lights", "local", "#1 viewing (light 0)", "Rl · V < 0"),
            ]),
        ),
        s(
            "no offset",
            Sphere,
            Wrong(&[
                (
                    "the origin on the surface, rounded",
                    "t",
                    "1 of 3",
                    "shadow acne",
                ),
                (
                    "the spheres scene",
                    "t",
                    "viewing > shadow (light 0)",
                    "shadow acne",
                ),
                (
                    "the lesson's ball",
                    "t",
                    "viewing > shadow (light 0)",
                    "shadow acne",
                ),
            ]),
        ),
        s(
            "past the light",
            Shadows,
            // No shipped scene has an object behind a light: only the unit cases see it.
            Wrong(&[("the shadow ray", "t_max", "1 of 3", "goes past its light")]),
        ),
        s(
            "1 − Kt",
            Shadows,
            Wrong(&[
                (
                    "what a surface lets through",
                    "transmittance",
                    "1 of 4",
                    "(1 − Kt)",
                ),
                (
                    "shadows through glass",
                    "transmittance",
                    "#2 viewing > shadow (light 0)",
                    "(1 − Kt)",
                ),
            ]),
        ),
        s(
            "normal not turned",
            Refraction,
            Wrong(&[
                (
                    "glass to air",
                    "direction",
                    "1 of 2",
                    "turn it to face the ray",
                ),
                (
                    "the lesson's glass ball",
                    "direction",
                    "viewing > refraction > refraction",
                    "turn it to face the ray",
                ),
            ]),
        ),
        s(
            "both by Ks",
            Recursion,
            Wrong(&[
                (
                    "the weights of the children",
                    "weight",
                    "1 of 3",
                    "both branches weighted by Ks",
                ),
                (
                    "mirrors and glass",
                    "weight",
                    "#6 viewing > refraction",
                    "both branches weighted by Ks",
                ),
            ]),
        ),
        s(
            "always shoots",
            Shadows,
            Note("which lights need a shadow ray", "N · L ≤ 0"),
        ),
        s(
            "reflection flipped",
            Reflection,
            Wrong(&[
                ("by hand", "direction", "1 of 2", "sign is flipped"),
                (
                    "the lesson's mirror ball",
                    "direction",
                    "viewing > reflection",
                    "sign is flipped",
                ),
            ]),
        ),
        s(
            "eta inverted",
            Refraction,
            Wrong(&[
                ("air to glass", "direction", "1 of 3", "η inverted"),
                (
                    "the lesson's glass ball",
                    "direction",
                    "viewing > refraction",
                    "η inverted",
                ),
            ]),
        ),
        s(
            "TIR ignored",
            Refraction,
            Wrong(&[
                (
                    "total internal reflection",
                    "direction",
                    "1 of 3",
                    "total internal reflection ignored",
                ),
                (
                    "the glass cube",
                    "direction",
                    "> refraction",
                    "total internal reflection ignored",
                ),
            ]),
        ),
        s(
            "I = d",
            Refraction,
            Wrong(&[
                ("air to glass", "direction", "1 of 3", "I = −d"),
                (
                    "the lesson's glass ball",
                    "direction",
                    "viewing > refraction",
                    "I = −d",
                ),
            ]),
        ),
        s(
            "weights multiplied",
            Recursion,
            Wrong(&[
                (
                    "the sum by hand",
                    "color",
                    "1 of 2",
                    "multiplied instead of added",
                ),
                (
                    "mirrors and glass",
                    "color",
                    "viewing",
                    "multiplied instead of added",
                ),
            ]),
        ),
        s(
            "panics",
            Reflection,
            Ends(&[
                ("by hand", Status::Panicked, "(input 1 of 2: reflect(d = "),
                (
                    "the lesson's mirror ball",
                    Status::Panicked,
                    "while tracing pixel (27, 9), ray #1 viewing, in reflect",
                ),
            ]),
        ),
        s(
            "loops",
            Reflection,
            Ends(&[(
                "straight on and grazing",
                Status::TimedOut,
                "(an endless loop?) at input 2 of 3: reflect(d = (1, -1e-8, 0)",
            )]),
        ),
        s(
            "loops in a scene",
            Reflection,
            Ends(&[(
                "the lesson's mirror ball",
                Status::TimedOut,
                "(an endless loop?) while tracing pixel (29, 9), ray #1 viewing, in reflect",
            )]),
        ),
        s(
            "shadow direction not unit",
            Shadows,
            Wrong(&[("the shadow ray", "direction", "1 of 3", "not normalised")]),
        ),
        s(
            "shadow direction not unit",
            Shadows,
            Guarded(
                "the lesson's shadow",
                "direction",
                "#2 viewing > shadow (light 0)",
                "the shadow ray's direction is not unit",
            ),
        ),
    ]);
    // Each mutant of the reference's stages, graded in the assignment of its method.
    for (name, mutation) in wrong::Mutation::ALL {
        use wrong::Mutation as M;
        let assignment = match mutation {
            M::AmbientWithoutKd
            | M::AmbientWithoutColor
            | M::DiffuseUnclamped
            | M::DiffuseDropped
            | M::HighlightDropped
            | M::RvFlipped
            | M::RvUnclamped
            | M::ReachingDropped => Shading,
            M::ShootsFlipped | M::FilterDropped => Shadows,
            M::NormalNotFaced | M::TirFlipped | M::TirIgnored => Refraction,
            _ => Recursion,
        };
        list.push(s(name, assignment, FailsAUnitCase));
    }
    list
}

/// What is wrong with `results` for `expect`, if anything.
fn judge(expect: &Expect, results: &[CaseResult]) -> Vec<String> {
    let mut problems = Vec::new();
    let find = |name: &str| results.iter().find(|r| r.name == name);
    match expect {
        Expect::Full | Expect::Note(..) => {
            for r in results.iter().filter(|r| r.status != Status::Passed) {
                problems.push(format!(
                    "{} should pass: {} {:?}",
                    r.name, r.summary, r.finding
                ));
            }
            if let Expect::Note(case, text) = expect {
                if !find(case).is_some_and(|r| r.notes.iter().any(|n| n.contains(text))) {
                    problems.push(format!("{case} should have a note saying {text:?}"));
                }
            } else if let Some(r) = results.iter().find(|r| !r.notes.is_empty()) {
                problems.push(format!("{} has a note: {:?}", r.name, r.notes));
            }
        }
        Expect::FullWithoutHard => {
            for r in results
                .iter()
                .filter(|r| r.status != Status::Passed && !r.hard)
            {
                problems.push(format!(
                    "{} should pass: {} {:?}",
                    r.name, r.summary, r.finding
                ));
            }
        }
        Expect::Zero => {
            for r in results.iter().filter(|r| r.score > 0.0) {
                problems.push(format!("{} should earn nothing: {}", r.name, r.summary));
            }
        }
        Expect::Wrong(checks) => {
            for (case, quantity, at, hint) in *checks {
                let Some(r) = find(case) else {
                    problems.push(format!("no case {case}"));
                    continue;
                };
                let Some(f) = r.finding.as_ref().filter(|_| r.status == Status::Failed) else {
                    problems.push(format!(
                        "{case} should fail with a finding: {:?} {}",
                        r.status, r.summary
                    ));
                    continue;
                };
                let place = f
                    .ray
                    .clone()
                    .or_else(|| f.input.clone())
                    .unwrap_or_default();
                let hinted = f.hint.as_deref().unwrap_or("");
                if f.quantity != *quantity
                    || !(place.ends_with(at) || place == *at)
                    || !hinted.contains(hint)
                {
                    problems.push(format!(
                        "{case}: expected {quantity} at {at} with a hint saying {hint:?}; found {} at {place} ({hinted:?})",
                        f.quantity
                    ));
                }
            }
        }
        Expect::FailsAUnitCase => {
            if !results
                .iter()
                .any(|r| r.kind == "unit" && r.status != Status::Passed)
            {
                problems.push(
                    "every unit case passes: a branch of the reference that no unit case exercises"
                        .to_string(),
                );
            }
        }
        Expect::Guarded(case, quantity, at, detail) => {
            let finding = find(case)
                .filter(|r| r.status == Status::Failed)
                .and_then(|r| r.finding.as_ref());
            let shown = finding.map(|f| (&f.quantity, f.ray.as_deref(), &f.detail));
            if !finding.is_some_and(|f| {
                f.quantity == *quantity
                    && f.ray.as_deref().is_some_and(|r| r.ends_with(at))
                    && f.detail.contains(detail)
            }) {
                problems.push(format!(
                    "{case}: expected {quantity} at {at} saying {detail:?}; found {shown:?}"
                ));
            }
        }
        Expect::Ends(ends) => {
            for (case, status, text) in *ends {
                if !find(case).is_some_and(|r| r.status == *status && r.summary.contains(text)) {
                    problems.push(format!(
                        "{case} should end {} saying {text:?}: {:?}",
                        status.name(),
                        find(case).map(|r| &r.summary)
                    ));
                }
            }
        }
    }
    problems
}

/// The most lines a report may spend on one mistake: its finding once, and a line for each
/// other case it breaks.
const MOST_LINES_PER_MISTAKE: usize = 25;

/// What is wrong with the length of a report of one mistake, and with its ray numbers: a
/// number of the student's tree (`B: #`) is explained where it is first used.
fn too_long(expect: &Expect, text: &str) -> Vec<String> {
    let mut problems = Vec::new();
    // A mistake shown in full has its call (a unit case) or its first ray (a scene case);
    // each other case it breaks is one line.
    let details = text.lines().filter(|l| l.starts_with("      ")).count();
    let shown = text
        .lines()
        .filter(|l| l.starts_with("      call:") || l.starts_with("      first:"))
        .count()
        .max(1);
    if matches!(expect, Expect::Wrong(_)) && details > MOST_LINES_PER_MISTAKE * shown {
        problems.push(format!(
            "{details} lines for {shown} mistake(s) (at most {MOST_LINES_PER_MISTAKE} each):\n{text}"
        ));
    }
    let lines: Vec<&str> = text.lines().collect();
    let first = lines.iter().position(|l| l.contains("(B: #"));
    if first.is_some_and(|i| !lines[i + 1].contains("B: # is the same ray's")) {
        problems.push(format!(
            "(B: #…) is not explained where it is first used:\n{text}"
        ));
    }
    problems
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    // A child: NAME __case FILE INDEX.
    if let Some(at) = args.iter().position(|a| a == "__case") {
        let (Some(name), Some(file), Some(index)) = (
            at.checked_sub(1).and_then(|i| args.get(i)),
            args.get(at + 1),
            args.get(at + 2).and_then(|i| i.parse().ok()),
        ) else {
            eprintln!("usage: NAME __case FILE INDEX");
            return ExitCode::from(2);
        };
        return match dispatch!(name.as_str(), |k| child_main(k, file, index)) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        };
    }
    let filters: Vec<&String> = args.iter().filter(|a| !a.starts_with('-')).collect();
    // `--report`: print each student's report as `check` prints it.
    let show = args.iter().any(|a| a == "--report");
    let program = std::env::current_exe().expect("this program's path");
    let started = Instant::now();
    let mut failures = Vec::new();
    let mut count = 0;
    for student in students() {
        if !filters.is_empty() && !filters.iter().any(|f| student.name.contains(f.as_str())) {
            continue;
        }
        count += 1;
        let mut cases = cases_for(student.assignment, &CheckOptions::default())
            .expect("the built-in cases read")
            .cases;
        for case in &mut cases {
            case.time_limit = Duration::from_secs(4);
        }
        let runner = Runner::Child {
            program: program.clone(),
            args: vec![student.name.to_string()],
        };
        let at = Instant::now();
        let results = dispatch!(student.name, |k| grade(k, &cases, &runner, 2));
        assert_eq!(
            results.len(),
            cases.len(),
            "{}: every case has a result",
            student.name
        );
        let score: f64 = results.iter().map(|r| r.score).sum();
        let max: f64 = results.iter().map(|r| r.points).sum();
        let report = Report {
            assignment: student.assignment,
            files: Vec::new(),
            skipped: Vec::new(),
            results: results.clone(),
            seconds: 0.0,
        };
        if show {
            println!("{}", report.to_text());
        }
        let mut problems = judge(&student.expect, &results);
        problems.extend(too_long(&student.expect, &report.to_text()));
        println!(
            "{} {}: {score}/{max} ({:.1} s)",
            if problems.is_empty() { "ok  " } else { "FAIL" },
            student.name,
            at.elapsed().as_secs_f64()
        );
        for problem in &problems {
            println!("       {problem}");
        }
        failures.extend(
            problems
                .into_iter()
                .map(|p| format!("{}: {p}", student.name)),
        );
    }
    println!(
        "\n{count} students graded in {:.1} s, {} problem(s)",
        started.elapsed().as_secs_f64(),
        failures.len()
    );
    if failures.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
