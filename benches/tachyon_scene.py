#!/usr/bin/env python3
"""Writes a whitted JSON scene (as `whitted convert` makes it from an NFF file) as a
Tachyon scene file, so that Tachyon renders what whitted renders: the same view (the
JSON's `fov_deg`, not Tachyon's fixed 53.13° for NFF), point lights (radius 0, so no
light is a visible sphere), the same colours and coefficients, the same depth.

    tachyon_scene.py scene.json out.dat [--mirror]

What cannot be the same, and what is written instead (printed to stderr):
- Tachyon has no general polygon: a polygon becomes triangles (a fan when convex, ear
  clipping when concave), which Tachyon then tests one by one.
- Tachyon has no cone: a cone becomes a cylinder of the cone's mean radius.
- Tachyon's transmission does not bend rays (no index of refraction); OPACITY is 1 - Kt.
- Tachyon's ambient term has no global intensity: AMBIENT is Ia * Kd (Ia's first channel).
- `--mirror` reflects the scene through the plane of the view direction and the up
  vector: Tachyon's camera looks at the scene mirrored left to right from whitted's, so a
  mirrored scene gives the same picture as whitted's, pixel for pixel. Each triangle's
  vertices are then listed in the other order, so that its winding still agrees with its
  vertex normals, as Tachyon's smooth triangles need.
"""

import json
import math
import sys


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def mul(s, a):
    return [s * a[0], s * a[1], s * a[2]]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def normalize(a):
    n = math.sqrt(dot(a, a))
    return mul(1.0 / n, a)


def vec(v):
    return "%.9g %.9g %.9g" % tuple(v)


class View:
    """The camera's frame, and the reflection that undoes Tachyon's mirror image."""

    def __init__(self, camera, mirror):
        self.eye = camera["eye"]
        self.forward = normalize(sub(camera["look_at"], self.eye))
        up = camera.get("up", [0.0, 1.0, 0.0])
        self.up = normalize(sub(up, mul(dot(up, self.forward), self.forward)))
        self.right = normalize(cross(self.forward, self.up))
        self.mirror = mirror

    def point(self, p):
        """p' = p - 2((p - e)·r) r: the mirror image through the plane of forward and up."""
        if not self.mirror:
            return p
        return sub(p, mul(2.0 * dot(sub(p, self.eye), self.right), self.right))

    def direction(self, d):
        if not self.mirror:
            return d
        return sub(d, mul(2.0 * dot(d, self.right), self.right))


def texture(material, ambient):
    kd = material.get("kd", 0.0)
    kt = material.get("kt", 0.0)
    specular = material.get("specular")
    if specular is None:
        specular = material.get("ks", 0.0)
    return (
        "AMBIENT %.9g DIFFUSE %.9g SPECULAR %.9g OPACITY %.9g PHONG PLASTIC %.9g "
        "PHONG_SIZE %.9g COLOR %s TEXFUNC 0"
        % (
            ambient * kd,
            kd,
            material.get("ks", 0.0),
            1.0 - kt,
            specular,
            material.get("shininess", 1.0),
            vec(material.get("color", [1.0, 1.0, 1.0])),
        )
    )


def turn(a, b, c, normal):
    """Twice the signed area of the corner a, b, c, seen along the polygon's normal."""
    return dot(cross(sub(b, a), sub(c, b)), normal)


def newell(vertices):
    n = [0.0, 0.0, 0.0]
    for i, p in enumerate(vertices):
        q = vertices[(i + 1) % len(vertices)]
        n[0] += (p[1] - q[1]) * (p[2] + q[2])
        n[1] += (p[2] - q[2]) * (p[0] + q[0])
        n[2] += (p[0] - q[0]) * (p[1] + q[1])
    return n


def inside_triangle(p, a, b, c, normal):
    return turn(a, b, p, normal) >= 0 and turn(b, c, p, normal) >= 0 and turn(c, a, p, normal) >= 0


def triangles(vertices):
    """A simple polygon's triangles: a fan when every corner turns the same way, else ear
    clipping (a corner is an ear when it turns with the polygon and no other vertex lies
    in its triangle)."""
    normal = newell(vertices)
    n = len(vertices)
    if all(turn(vertices[i - 1], vertices[i], vertices[(i + 1) % n], normal) >= 0 for i in range(n)):
        return [(vertices[0], vertices[i], vertices[i + 1]) for i in range(1, n - 1)]
    left = list(range(n))
    out = []
    while len(left) > 3:
        for k in range(len(left)):
            i, j, m = left[k - 1], left[k], left[(k + 1) % len(left)]
            a, b, c = vertices[i], vertices[j], vertices[m]
            if turn(a, b, c, normal) <= 0:
                continue
            if any(inside_triangle(vertices[o], a, b, c, normal) for o in left if o not in (i, j, m)):
                continue
            out.append((a, b, c))
            del left[k]
            break
        else:
            raise SystemExit("error: a polygon has no ear left to clip (not simple?)")
    out.append(tuple(vertices[i] for i in left))
    return out


def write(scene, out, mirror):
    view = View(scene["camera"], mirror)
    camera = scene["camera"]
    ambient = scene.get("ambient", [0.0, 0.0, 0.0])[0]
    zoom = 0.5 / math.tan(math.radians(camera["fov_deg"]) / 2.0)
    w = out.write
    w("BEGIN_SCENE\n")
    w("RESOLUTION %d %d\n" % (camera["width"], camera["height"]))
    w("CAMERA\n  ZOOM %.9g\n  ASPECTRATIO 1.0\n  ANTIALIASING 0\n  RAYDEPTH %d\n"
      % (zoom, scene.get("max_depth", 5)))
    w("  CENTER %s\n  VIEWDIR %s\n  UPDIR %s\nEND_CAMERA\n"
      % (vec(view.eye), vec(view.forward), vec(view.up)))
    w("BACKGROUND %s\n" % vec(scene.get("background", [0.0, 0.0, 0.0])))
    for light in scene["lights"]:
        w("LIGHT CENTER %s RAD 0 COLOR %s\n"
          % (vec(view.point(light["position"])), vec(light.get("color", [1.0, 1.0, 1.0]))))
    for name, material in scene["materials"].items():
        w("TEXDEF m_%s %s\n" % (name, texture(material, ambient)))
    kinds = {}
    for o in scene["objects"]:
        tex = "m_" + o["material"]
        (kind,) = [k for k in o if k != "material"]
        kinds[kind] = kinds.get(kind, 0) + 1
        shape = o[kind]
        p = view.point
        if kind == "sphere":
            w("SPHERE CENTER %s RAD %.9g %s\n" % (vec(p(shape["center"])), shape["radius"], tex))
        elif kind in ("polygon", "triangle") and "normals" not in shape:
            for a, b, c in triangles(shape["vertices"]):
                if view.mirror:
                    b, c = c, b
                w("TRI V0 %s V1 %s V2 %s %s\n" % (vec(p(a)), vec(p(b)), vec(p(c)), tex))
        elif kind == "triangle":
            (a, b, c), (na, nb, nc) = shape["vertices"], shape["normals"]
            if view.mirror:
                b, c, nb, nc = c, b, nc, nb
            d = view.direction
            w("STRI V0 %s V1 %s V2 %s N0 %s N1 %s N2 %s %s\n"
              % (vec(p(a)), vec(p(b)), vec(p(c)), vec(d(na)), vec(d(nb)), vec(d(nc)), tex))
        elif kind in ("cylinder", "cone"):
            base, top = p(shape["base"]), p(shape["top"])
            if kind == "cylinder":
                radius = shape["radius"]
            else:
                radius = 0.5 * (shape["base_radius"] + shape["top_radius"])
            w("FCYLINDER BASE %s APEX %s RAD %.9g %s\n" % (vec(base), vec(top), radius, tex))
        else:
            raise SystemExit("error: no Tachyon shape for a %s" % kind)
    w("END_SCENE\n")
    return kinds


def main():
    args = [a for a in sys.argv[1:] if a != "--mirror"]
    if len(args) != 2:
        raise SystemExit(__doc__)
    scene = json.load(open(args[0]))
    with open(args[1], "w") as out:
        kinds = write(scene, out, "--mirror" in sys.argv)
    notes = []
    if "polygon" in kinds:
        notes.append("%d polygons as triangles" % kinds["polygon"])
    if "cone" in kinds:
        notes.append("%d cones as cylinders of their mean radius" % kinds["cone"])
    if any(m.get("kt", 0) > 0 for m in scene["materials"].values()):
        notes.append("transmission without refraction")
    if notes:
        print("%s: %s" % (args[1], "; ".join(notes)), file=sys.stderr)


if __name__ == "__main__":
    main()
