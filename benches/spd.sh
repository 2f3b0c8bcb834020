#!/usr/bin/env bash
# The SPD benchmark: every scene of scenes/spd/ rendered by whitted (release build, its BVH)
# and by Tachyon doing the same work, at 512×512, depth 5, no weight cut-off, no
# antialiasing, on THREADS threads (1 unless set, e.g. THREADS="1 2"). CPU time is user +
# sys (GNU time), the minimum of RUNS runs (3 unless set), the renderers' runs interleaved
# so that a busy machine slows them alike. Prints a markdown table.
#
#   benches/spd.sh                   # every SPD scene
#   SCENES="balls1 teapot" benches/spd.sh
#
# The same work: Tachyon's own NFF reader does not render what the NFF file describes (it
# uses a 53.13° view for every scene, mirrors the picture, and makes every light a visible
# sphere of radius 1: on gears a light 0.04 from the eye covers the whole picture). So each
# scene is converted by `whitted convert` and written as a Tachyon scene file
# (benches/tachyon_scene.py: the NFF's view angle, point lights of radius 0, the same
# materials; it says what it cannot write the same). The table's "Tachyon s" is that file's
# render; "Tachyon NFF s" is Tachyon reading the NFF file itself, for reference. The two
# pictures are compared: the share of background pixels in each (they must agree within
# 0.02, or the row is marked "views differ") and their mean difference per channel.
#
# Tachyon comes from the Debian package tachyon-bin-nox, installed here if missing (as root,
# or with sudo).
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
size=${SIZE:-512}
depth=${DEPTH:-5}
runs=${RUNS:-3}
threads=${THREADS:-1}
scenes=${SCENES:-"balls1 balls2 balls3 balls4 balls5 gears mount rings teapot tetra tree"}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

if ! command -v tachyon >/dev/null; then
    echo "installing Tachyon (tachyon-bin-nox)" >&2
    if [ "$(id -u)" = 0 ]; then sudo=""; else sudo="sudo"; fi
    $sudo apt-get install -y tachyon-bin-nox >&2 || {
        echo "error: Tachyon could not be installed (apt-get install tachyon-bin-nox failed)" >&2
        exit 1
    }
fi
[ -x /usr/bin/time ] || { echo "error: GNU time (/usr/bin/time) is needed" >&2; exit 1; }

(cd "$root" && cargo build --release --locked --quiet)
whitted="$root/target/release/whitted"

# Runs a command, prints "cpu_seconds peak_kib" (user + sys; maximum resident set).
measure() {
    /usr/bin/time -f "%U %S %M" -o "$work/time" "$@" >/dev/null 2>"$work/err" || {
        echo "error: $* failed:" >&2
        cat "$work/err" >&2
        exit 1
    }
    awk '{ printf "%.3f %d\n", $1 + $2, $3 }' "$work/time"
}

min() { awk -v a="$1" -v b="$2" 'BEGIN { print (a == "" || b + 0 < a + 0) ? b : a }'; }
max() { awk -v a="$1" -v b="$2" 'BEGIN { print (a == "" || b + 0 > a + 0) ? b : a }'; }

echo "SPD at ${size}×${size}, depth ${depth}, min_weight 0, 1 sample, CPU s = user + sys, min of ${runs} interleaved runs"
echo "$(date -u '+%Y-%m-%d %H:%M UTC'); $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); Tachyon $(tachyon -version 2>&1 | head -1)"
echo
echo "| scene | objects | threads | whitted s | Tachyon s | whitted / Tachyon | Tachyon NFF s | background whitted / Tachyon | mean difference /255 | whitted Mrays/s | peak RSS whitted / Tachyon MB |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for name in $scenes; do
    scene="$root/scenes/spd/$name.nff"
    "$whitted" convert "$scene" -o "$work/scene.json" >/dev/null 2>"$work/err" || {
        cat "$work/err" >&2
        exit 1
    }
    python3 - "$work/scene.json" "$size" "$depth" <<'PY'
import json, sys
path, size, depth = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
scene = json.load(open(path))
scene["camera"]["width"] = scene["camera"]["height"] = size
scene["max_depth"], scene["min_weight"] = depth, 0.0
json.dump(scene, open(path, "w"))
PY
    python3 "$root/benches/tachyon_scene.py" "$work/scene.json" "$work/scene.dat" --mirror 2>&1 |
        sed "s|^$work/scene.dat|$name written for Tachyon|" >&2
    background=$(python3 -c 'import json, sys; print(*json.load(open(sys.argv[1])).get("background", [0, 0, 0]))' "$work/scene.json")
    for t in $threads; do
        w_best="" ; t_best="" ; n_best="" ; w_rss="" ; t_rss=""
        for _ in $(seq "$runs"); do
            read -r s k < <(measure "$whitted" render "$scene" --width "$size" --height "$size" \
                --max-depth "$depth" --min-weight 0 --samples 1 --accel bvh --threads "$t" \
                -o "$work/whitted.png")
            w_best=$(min "$w_best" "$s"); w_rss=$(max "$w_rss" "$k")
            read -r s k < <(measure tachyon "$work/scene.dat" -res "$size" "$size" \
                -raydepth "$depth" -numthreads "$t" -aasamples 0 -format PNG -o "$work/tachyon.png")
            t_best=$(min "$t_best" "$s"); t_rss=$(max "$t_rss" "$k")
            read -r s k < <(measure tachyon "$scene" -res "$size" "$size" -raydepth "$depth" \
                -numthreads "$t" -aasamples 0 -o "$work/tachyon-nff.tga")
            n_best=$(min "$n_best" "$s")
        done
        read -r wb tb diff _ < <(python3 "$root/benches/pictures.py" "$work/whitted.png" \
            "$work/tachyon.png" $background)
        # The rays and objects, from one more (untimed) render that counts them.
        "$whitted" render "$scene" --width "$size" --height "$size" --max-depth "$depth" \
            --min-weight 0 --samples 1 --accel bvh --threads "$t" -o "$work/whitted.png" \
            --stats-json "$work/stats.json" >/dev/null 2>&1
        read -r objects rays < <(python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))
print(s["accel"]["objects"], sum(v for v in s["rays"].values() if isinstance(v, int)))
' "$work/stats.json")
        awk -v n="$name" -v o="$objects" -v t="$t" -v w="$w_best" -v c="$t_best" -v f="$n_best" \
            -v r="$rays" -v wm="$w_rss" -v cm="$t_rss" -v wb="$wb" -v tb="$tb" -v d="$diff" 'BEGIN {
            views = (wb - tb > 0.02 || tb - wb > 0.02) ? " (views differ)" : ""
            printf "| %s | %d | %d | %.2f | %.2f | %.2f | %.2f | %.3f / %.3f%s | %.1f | %.2f | %.0f / %.0f |\n",
                n, o, t, w, c, (c > 0 ? w / c : 0), f, wb, tb, views, d,
                (w > 0 ? r / w / 1e6 : 0), wm / 1024, cm / 1024
        }'
    done
done
