#!/usr/bin/env python3
"""Viewer fixtures and a dev page from `maarco paper` CSV output (format 1 of viewer.js).

Development aid until the simulator writes the viewer data itself: the per-body poses
are computed here from the CSV's state and arm angles with the MODEL.md section 3
geometry and the section 5 default parameters (the simulator will take them from the
generated model instead). Not part of any build.

    make_fixtures.py CSV_DIR --fixtures OUT_DIR   # the small committed fixtures
    make_fixtures.py CSV_DIR --page OUT_DIR       # all runs of CSV_DIR/index.html, full rate,
                                                  # embedded into a copy of that page
"""

import argparse
import csv
import json
import math
import shutil
from pathlib import Path

HERE = Path(__file__).resolve().parent
VIEWER = HERE.parent

# MODEL.md section 5 defaults.
D_LINK, L_LINK = 0.0127, 0.254
D_DRIVE, L_DRIVE = 0.0635, 0.3175
B = (D_LINK / 2 + L_DRIVE + D_LINK / 2) / 2
A = B / 2
MARKER = 0.018  # sliding-mass marker radius [m], only for the picture

BODIES = [
    {"name": "R", "shape": "ellipsoid", "size": [B, A, A], "axis": 0, "role": "chassis"},
    {"name": "L1", "shape": "cylinder", "size": [D_LINK / 2, L_LINK], "axis": 1, "role": "link"},
    {"name": "L2", "shape": "cylinder", "size": [D_DRIVE / 2, L_DRIVE], "axis": 0, "role": "drive"},
    {"name": "L3", "shape": "cylinder", "size": [D_LINK / 2, L_LINK], "axis": 1, "role": "link"},
    {"name": "L4", "shape": "cylinder", "size": [D_LINK / 2, L_LINK], "axis": 1, "role": "link"},
    {"name": "L5", "shape": "cylinder", "size": [D_DRIVE / 2, L_DRIVE], "axis": 0, "role": "drive"},
    {"name": "L6", "shape": "cylinder", "size": [D_LINK / 2, L_LINK], "axis": 1, "role": "link"},
]
POINTS = [{"name": "px", "radius": MARKER}, {"name": "py", "radius": MARKER}]


def qmul(p, q):
    w1, x1, y1, z1 = p
    w2, x2, y2, z2 = q
    return (
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
    )


def qrot(q, v):
    """Rotate v by unit quaternion q (body components to O components)."""
    w, x, y, z = q
    vx, vy, vz = v
    return (
        (1 - 2 * (y * y + z * z)) * vx + 2 * (x * y - w * z) * vy + 2 * (x * z + w * y) * vz,
        2 * (x * y + w * z) * vx + (1 - 2 * (x * x + z * z)) * vy + 2 * (y * z - w * x) * vz,
        2 * (x * z - w * y) * vx + 2 * (y * z + w * x) * vy + (1 - 2 * (x * x + y * y)) * vz,
    )


def qx(angle):
    return (math.cos(angle / 2), math.sin(angle / 2), 0.0, 0.0)


def body_frames(theta_a, theta_c):
    """(position of each cm in R, quaternion R <- body) for R, L1..L6 (MODEL.md sections 1, 3)."""
    # Unit vector from a hinge out along the arm: -j_L1 and -j_L4 written in R.
    n1 = (0.0, math.sin(theta_a), -math.cos(theta_a))
    n2 = (0.0, -math.sin(theta_c), -math.cos(theta_c))
    ax = lambda s, n, t: (s + t * n[0], t * n[1], t * n[2])  # noqa: E731
    half = D_LINK / 2 + L_DRIVE / 2
    cm1 = ax(-B, n1, L_LINK / 2)
    cm2 = ax(-B + half, n1, L_LINK)
    cm3 = ax(-B + 2 * half, n1, L_LINK / 2)
    cm6 = ax(B, n2, L_LINK / 2)
    cm5 = ax(B - half, n2, L_LINK)
    cm4 = ax(B - 2 * half, n2, L_LINK / 2)
    # L1[C]R = Rx(theta_A + pi/2), so R <- L1 turns by theta_A + pi/2 about i_R;
    # L4[C]R = Rx(theta_C + pi/2) Rz(pi): a turn about i_R, then a half turn about k_R.
    q1 = qx(theta_a + math.pi / 2)
    q4 = qmul((0.0, 0.0, 0.0, 1.0), qx(theta_c + math.pi / 2))
    return [((0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0)),
            (cm1, q1), (cm2, q1), (cm3, q1), (cm4, q4), (cm5, q4), (cm6, q4)]


def check_geometry():
    """MODEL.md section 1 checks: at pi/2, L1[C]R = diag(1,-1,-1), L4[C]R = diag(-1,1,-1);
    drive 2 on +j_R, drive 5 on -j_R; at 0 both hang below."""
    frames = body_frames(math.pi / 2, math.pi / 2)
    e = [(1, 0, 0), (0, 1, 0), (0, 0, 1)]
    for k, diag in ((1, (1, -1, -1)), (4, (-1, 1, -1))):
        for i in range(3):
            col = qrot(frames[k][1], e[i])
            assert all(abs(col[j] - (diag[i] if i == j else 0)) < 1e-12 for j in range(3)), k
    assert frames[2][0][1] > 0.2 and frames[5][0][1] < -0.2
    low = body_frames(0.0, 0.0)
    assert low[2][0][2] < -0.2 and low[5][0][2] < -0.2
    assert abs(low[3][0][0] - B) < 1e-12 and abs(low[2][0][0]) < 1e-12
    # Away from pi/2: the rows of L1[C]R = Rx(th + pi/2) and L4[C]R = Rx(th + pi/2) Rz(pi).
    th = 0.3
    c, s = math.cos(th + math.pi / 2), math.sin(th + math.pi / 2)
    gen = body_frames(th, th)
    rows1 = [(1, 0, 0), (0, c, s), (0, -s, c)]
    rows4 = [(-1, 0, 0), (0, -c, s), (0, s, c)]
    for k, rows in ((1, rows1), (4, rows4)):
        for i in range(3):
            col = qrot(gen[k][1], e[i])
            assert all(abs(col[j] - rows[i][j]) < 1e-12 for j in range(3)), (k, i, col)


def f4(v):
    s = f"{v:.4f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def dump(v):
    """Compact JSON with 4 decimals (0.1 mm, 1e-4 of a unit quaternion)."""
    if isinstance(v, float):
        return f4(v)
    if isinstance(v, (list, tuple)):
        return "[" + ",".join(dump(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ",".join(json.dumps(k) + ":" + dump(x) for k, x in v.items()) + "}"
    return json.dumps(v)


def run_from_rows(name, title, rows, step):
    """Format-1 run from CSV rows (every `step`-th row and the last)."""
    idx = list(range(0, len(rows), step))
    if idx[-1] != len(rows) - 1:
        idx.append(len(rows) - 1)
    rows = [rows[i] for i in idx]
    g = lambda r, k: float(r[k])  # noqa: E731
    t, pos, quat, pts, flow = [], [], [], [], []
    for r in rows:
        q = tuple(g(r, k) for k in ("qw", "qx", "qy", "qz"))
        p0 = tuple(g(r, k) for k in ("x", "y", "z"))
        world = lambda v: tuple(a + b for a, b in zip(p0, qrot(q, v)))  # noqa: E731
        frames = body_frames(g(r, "theta_A"), g(r, "theta_C"))
        t.append(g(r, "t"))
        pos.append([world(p) for p, _ in frames])
        quat.append([qmul(q, qb) for _, qb in frames])
        pts.append([world((g(r, "x_p"), 0.0, 0.0)), world((0.0, g(r, "y_p"), 0.0))])
        flow.append([g(r, k) for k in ("vF_x", "vF_y", "vF_z")])
    series = [
        {"name": "z", "unit": "m", "values": [g(r, "z") for r in rows]},
        {"name": "roll phi", "unit": "rad", "values": [g(r, "phi") for r in rows]},
        {"name": "pitch theta", "unit": "rad", "values": [g(r, "theta") for r in rows]},
        {"name": "yaw psi", "unit": "rad", "values": [g(r, "psi") for r in rows]},
    ]
    return {
        "version": 1,
        "name": name,
        "title": title,
        "t": t,
        "bodies": BODIES,
        "points": POINTS,
        "pose": {"pos": pos, "quat": quat},
        "point_pos": pts,
        "flow": flow if any(any(v != 0 for v in f) for f in flow) else None,
        "series": series,
    }


def synthetic_rows():
    """Not a simulation: arms swing from hanging to sideways, a slow drift and a cross
    current, a sliding mass oscillating; only to exercise what the paper cases do not."""
    rows = []
    for i in range(61):
        t = i * 0.1
        arm = math.pi / 4 * (1 - math.cos(math.pi * t / 6))
        yaw = 0.3 * t
        q = (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))
        r = {"t": t, "x": 0.1 * t, "y": 0.02 * t * t, "z": 0.05 * t, "phi": 0, "theta": 0, "psi": yaw,
             "qw": q[0], "qx": q[1], "qy": q[2], "qz": q[3], "theta_A": arm, "theta_C": arm,
             "x_p": 0.07 * math.sin(t), "y_p": 0.0, "vF_x": 0.0, "vF_y": 0.3, "vF_z": 0.0}
        rows.append({k: str(v) for k, v in r.items()})
    return rows


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def titles(csv_dir):
    """Run names and descriptions in page order, from the index's headings."""
    import re
    html = (csv_dir / "index.html").read_text()
    return re.findall(r'<h2 id="([^"]+)">[^<]*</h2>\n<p>([^&<]*) &mdash;', html)


def script_block(run):
    # "</" would end the script element early; "<\/" is the same JSON string.
    return ('<script type="application/json" class="rv-data">'
            + dump(run).replace("</", "<\\/") + "</script>\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv_dir", type=Path)
    ap.add_argument("--fixtures", type=Path)
    ap.add_argument("--page", type=Path)
    a = ap.parse_args()
    check_geometry()
    if a.fixtures:
        a.fixtures.mkdir(parents=True, exist_ok=True)
        named = dict(titles(a.csv_dir))
        # Every 4th frame (0.2 s) keeps the per-frame turn far below half a turn in these two.
        for name in ("roll_buoyancy", "pitch_sliding_mass"):
            run = run_from_rows(name, named[name], read_rows(a.csv_dir / f"{name}.csv"), 4)
            (a.fixtures / f"{name}.json").write_text(dump(run) + "\n")
        run = run_from_rows("synthetic_arms_flow", "synthetic: arms swing, cross current (not a simulation)",
                            synthetic_rows(), 1)
        (a.fixtures / "synthetic_arms_flow.json").write_text(dump(run) + "\n")
        # The least a run can be: one frame, no points, no plots.
        run = run_from_rows("single_frame", "one frame, no points, no plots", read_rows(a.csv_dir / "forward_thrust.csv")[:1], 1)
        run.update(points=[], point_pos=[[]], series=[])
        (a.fixtures / "single_frame.json").write_text(dump(run) + "\n")
    if a.page:
        a.page.mkdir(parents=True, exist_ok=True)
        html = (a.csv_dir / "index.html").read_text()
        for name, title in titles(a.csv_dir):
            shutil.copy(a.csv_dir / f"{name}.svg", a.page / f"{name}.svg")
            run = run_from_rows(name, title, read_rows(a.csv_dir / f"{name}.csv"), 1)
            img = f'<img src="{name}.svg" alt="{name} figure">\n'
            html = html.replace(img, script_block(run) + img)
        csp = ('<meta http-equiv="Content-Security-Policy" content="default-src \'none\'; '
               "img-src 'self' file: data:; style-src 'unsafe-inline'; script-src 'unsafe-inline'\">\n")
        css = "<style>\n" + (VIEWER / "viewer.css").read_text() + "</style>\n"
        js = "<script>\n" + (VIEWER / "viewer.js").read_text() + "</script>\n"
        html = html.replace("<title>", csp + "<title>", 1).replace("</head>", css + "</head>", 1)
        html = html.replace("</body>", js + "</body>", 1)
        (a.page / "index.html").write_text(html)


if __name__ == "__main__":
    main()
