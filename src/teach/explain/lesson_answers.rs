//! The coding answers of the lessons, compiled and run as doctests so that they cannot rot.

#[doc = include_str!("../../../lessons/answers/00-notation.md")]
struct Answers00;
#[doc = include_str!("../../../lessons/answers/01-camera-and-viewing-rays.md")]
struct Answers01;
#[doc = include_str!("../../../lessons/answers/02-ray-sphere-intersection.md")]
struct Answers02;
#[doc = include_str!("../../../lessons/answers/03-ray-polygon-intersection.md")]
struct Answers03;
#[doc = include_str!("../../../lessons/answers/04-local-illumination.md")]
struct Answers04;
#[doc = include_str!("../../../lessons/answers/05-shadows.md")]
struct Answers05;
#[doc = include_str!("../../../lessons/answers/06-reflection.md")]
struct Answers06;
#[doc = include_str!("../../../lessons/answers/07-refraction.md")]
struct Answers07;
#[doc = include_str!("../../../lessons/answers/08-recursion-and-the-ray-tree.md")]
struct Answers08;
#[doc = include_str!("../../../lessons/answers/09-textures.md")]
struct Answers09;
#[doc = include_str!("../../../lessons/answers/10-numerical-stability.md")]
struct Answers10;
#[doc = include_str!("../../../lessons/answers/14-a-gallery-of-student-bugs.md")]
struct Answers14;
