"""Depth and heading control of the MAARCO rover by LQR, in the loop of the simulator.

1. Trim the rover at a cruise (both drives at the same thrust, neutral ballast):
   `maarco.trim` gives the speeds with u' = 0 and the linearization there.
2. Design an LQR (python-control's `control.lqr`) on the states that matter for depth
   and heading: z, the three small rotations, the six speeds (x and y are left out: the
   dynamics do not depend on them). Actuators: the two thrusts (their difference turns
   the rover), the two ballasts (their sum moves it up and down, their difference rolls
   it) and the x sliding mass (pitch).
3. Simulate the closed loop with `maarco.simulate(controller=...)`, a digital controller
   sampled every 0.05 s whose outputs are held between samples, against a 30 degree step
   in commanded heading at t = 5 s, a current gust from 10 to 15 s (0.15 m/s across the
   track and 0.1 m/s down) and a 0.5 m dive commanded at t = 20 s; and the open loop (the
   trim inputs held) beside it.
4. Save a figure (matplotlib, Agg) and print how well each settles.

Run from the repository's root:

    python bindings/python/examples/lqr_depth_heading.py [--out DIR]

`cargo xtask test` runs it (bindings/python/tests/test_example.py checks that the closed
loop settles, heading error under 2 degrees after t = 20 s and depth error under 5 cm
after t = 30 s, where the open loop does not).
"""

import argparse
import math
import pathlib

import control
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import maarco  # noqa: E402

THRUST = 6.0  # N on each drive at the cruise
HEADING_STEP = math.radians(30.0)  # commanded at STEP_AT
STEP_AT = 5.0  # s
GUST = 0.15  # m/s along y_O, from 10 to 15 s (ramps of 1 s)
DOWNWELLING = -0.1  # m/s along z_O, with the gust
DIVE = -0.5  # m, commanded at DIVE_AT
DIVE_AT = 20.0  # s
SAMPLE = 0.05  # s, the controller's interval
DURATION = 40.0  # s
SETTLED_AFTER = 20.0  # s: the heading error is judged from here on
DEPTH_SETTLED_AFTER = 30.0  # s: the depth error from here on

# The actuators the controller moves, and their limits around the trim.
ACTUATORS = ["T2", "T5", "B2", "B5", "x_p"]
LIMITS = {"T2": 15.0, "T5": 15.0, "B2": 3.0, "B5": 3.0, "x_p": 0.07}
# The states of the design, as the linearization names them (local coordinates).
STATES = ["z", "rot_1", "rot_2", "rot_3", "u1", "u2", "u3", "u4", "u5", "u6"]


def scenario(neutral, u0=(0.0,) * 6):
    """The cruise, with the gust; `neutral` is the ballast that makes the rover neutral,
    `u0` the initial speeds."""
    return f"""
name = "lqr_depth_heading"
description = "cruise at {THRUST} N per drive, a heading step and a cross gust"
duration = {DURATION}
output_interval = {SAMPLE}
[inputs]
T2 = {THRUST}
T5 = {THRUST}
B2 = {neutral}
B5 = {neutral}
vF = [0, {{ table = [[10, 0], [11, {GUST}], [14, {GUST}], [15, 0]] }},
      {{ table = [[10, 0], [11, {DOWNWELLING}], [14, {DOWNWELLING}], [15, 0]] }}]
aF = [0, {{ step = [[10, {GUST}], [11, 0], [14, {-GUST}], [15, 0]] }},
      {{ step = [[10, {DOWNWELLING}], [11, 0], [14, {-DOWNWELLING}], [15, 0]] }}]
[initial]
u = {[float(x) for x in u0]}
"""


def neutral_ballast(model):
    """(m_px + m_py) g / 2 from the model's parameter defaults: what keeps it neutral."""
    p = {d["name"]: d["default"] for d in model.params}
    return (p["m_px"] + p["m_py"]) * p["g"] / 2.0


def wrap(angle):
    """An angle in (-pi, pi]."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def design(text):
    """The trim point, and the LQR gain on STATES for ACTUATORS there."""
    trim = maarco.trim(text)
    rows = [trim["state_names"].index(s) for s in STATES]
    cols = [trim["input_names"].index(a) for a in ACTUATORS]
    a = trim["A"][np.ix_(rows, rows)]
    b = trim["B"][np.ix_(rows, cols)]
    # Heading and depth matter most; rates are cheap; the sliding mass moves little.
    q = np.diag([40.0, 4.0, 4.0, 60.0, 1.0, 1.0, 1.0, 0.5, 0.5, 1.0])
    r = np.diag([0.02, 0.02, 0.5, 0.5, 200.0])
    k, _, poles = control.lqr(a, b, q, r)
    return trim, np.asarray(k), poles


def heading_reference(t):
    return HEADING_STEP if t >= STEP_AT else 0.0


def depth_reference(t, z0):
    return z0 + (DIVE if t >= DIVE_AT else 0.0)


def controller_for(trim, k):
    """controller(t, state) -> the actuators' values: u = u* - K (x - x*), saturated."""
    u_trim = trim["u"]
    z0 = trim["q"][2]
    w_trim = np.array([trim["input_values"][trim["input_names"].index(a)] for a in ACTUATORS])

    def controller(t, state):
        q, u = state["q"], state["u"]
        # At a level cruise the local rotations are the Euler angles' changes.
        error = np.concatenate(
            [[q[2] - depth_reference(t, z0), q[3], q[4], wrap(q[5] - heading_reference(t))],
             u - u_trim]
        )
        w = w_trim - k @ error
        return {
            a: float(np.clip(x, w0 - LIMITS[a], w0 + LIMITS[a]))
            for a, x, w0 in zip(ACTUATORS, w, w_trim)
        }

    return controller


def heading_error(run):
    """The heading error [rad] at every row."""
    ref = np.array([heading_reference(t) for t in run["t"]])
    return np.array([wrap(p - r) for p, r in zip(run["psi"], ref)])


def depth_error(run, z0):
    """The depth error [m] at every row."""
    return run["z"] - np.array([depth_reference(t, z0) for t in run["t"]])


def figure(closed, open_, z0, path):
    t = closed["t"]
    fig, ax = plt.subplots(4, 1, figsize=(9, 11), sharex=True)
    ref = np.degrees([heading_reference(x) for x in t])
    ax[0].plot(t, ref, "k--", lw=1, label="commanded")
    ax[0].plot(t, np.degrees(closed["psi"]), label="closed loop (LQR)")
    ax[0].plot(open_["t"], np.degrees(open_["psi"]), label="open loop (trim inputs)")
    ax[0].axvspan(10, 15, color="0.9", label="cross gust")
    ax[0].set_ylabel("heading psi [deg]")
    ax[0].legend(loc="lower right")
    ax[1].plot(t, [depth_reference(x, z0) for x in t], "k--", lw=1, label="commanded")
    ax[1].plot(t, closed["z"], label="closed loop")
    ax[1].plot(open_["t"], open_["z"], label="open loop")
    ax[1].axvspan(10, 15, color="0.9")
    ax[1].set_ylabel("depth z [m] (k_O up)")
    ax[1].legend(loc="lower left")
    for name in ["T2", "T5"]:
        ax[2].step(t, closed[name], where="post", label=name)
    for name in ["B2", "B5"]:
        ax[2].step(t, closed[name], where="post", label=name)
    ax[2].set_ylabel("thrust, ballast [N]")
    ax[2].legend(loc="upper right", ncol=4)
    ax[3].step(t, 1000 * closed["x_p"], where="post", label="x_p [mm]")
    ax[3].plot(t, 100 * closed["vF_y"], label="gust vF_y [cm/s]")
    ax[3].plot(t, 100 * closed["vF_z"], label="gust vF_z [cm/s]")
    ax[3].plot(t, np.degrees(closed["phi"]), label="roll phi [deg]")
    ax[3].plot(t, np.degrees(closed["theta"]), label="pitch theta [deg]")
    ax[3].set_ylabel("sliding mass, gust, attitude")
    ax[3].set_xlabel("t [s]")
    ax[3].legend(loc="upper right", ncol=2)
    for a in ax:
        a.grid(True, lw=0.3)
    fig.suptitle(
        f"MAARCO: LQR depth and heading control at {THRUST} N per drive, sampled every "
        f"{SAMPLE} s (zero-order hold)"
    )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(out=pathlib.Path(".")):
    """Design, simulate, draw; returns the numbers the test checks."""
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    model = maarco.Model("maarco")
    neutral = neutral_ballast(model)
    trim, k, poles = design(scenario(neutral))
    # Both runs start at the cruise.
    text = scenario(neutral, trim["u"])
    closed = maarco.simulate(text, controller=controller_for(trim, k), control_interval=SAMPLE)
    open_ = maarco.simulate(text)
    late = closed["t"] >= SETTLED_AFTER
    deep = closed["t"] >= DEPTH_SETTLED_AFTER
    z0 = trim["q"][2]
    result = {
        "cruise_speed": float(trim["u"][0]),
        "closed_poles": poles,
        "closed_heading_error_deg": float(np.degrees(np.max(np.abs(heading_error(closed)[late])))),
        "open_heading_error_deg": float(np.degrees(np.max(np.abs(heading_error(open_)[late])))),
        "closed_depth_error_m": float(np.max(np.abs(depth_error(closed, z0)[deep]))),
        "open_depth_error_m": float(np.max(np.abs(depth_error(open_, z0)[deep]))),
        "figure": out / "lqr_depth_heading.png",
    }
    figure(closed, open_, z0, result["figure"])
    return result


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", default=".", help="folder for the figure")
    r = main(pathlib.Path(parser.parse_args().out))
    print(f"cruise speed u1 = {r['cruise_speed']:.4f} m/s")
    print(f"closed-loop poles: {np.round(r['closed_poles'], 3)}")
    for loop in ["closed", "open"]:
        print(
            f"{loop:>6} loop: heading error up to {r[loop + '_heading_error_deg']:.3f} deg "
            f"after t = {SETTLED_AFTER} s, depth error up to "
            f"{r[loop + '_depth_error_m']:.4f} m after t = {DEPTH_SETTLED_AFTER} s"
        )
    print(f"figure: {r['figure']}")
