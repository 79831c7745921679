"""PySPH's own 2-D dam break (`pysph.examples.dam_break_2d`, WCSPH scheme, its defaults: a
1 m x 2 m column in a 4 m x 4 m tank, dx = 0.03 m, h = 1.3 dx, Wendland quintic, alpha = 0.1,
c0 = 10 sqrt(2 g H), PEC integrator with an adaptive step), run serially (one thread) to
T = t sqrt(2 g / a) = 2.95, as the baseline of `benches/sph.rs`.

Prints the particle counts, the number of steps, the wall time of the run (PySPH's own "Run
took", without its set-up and code generation), the particle-steps per second, and the surge
front (the farthest fluid particle, as PySPH's post-processing reads it, and measured from the
wall face half a spacing beyond the first boundary particle as Splash measures it) at the
Martin & Moyce times.

    python3 -m pip install pysph    # needs Cython, NumPy and a C compiler
    python3 benches/baselines/pysph_dam_break.py [OUTPUT_DIR]

Without OUTPUT_DIR, PySPH's files go to a temporary directory that is removed afterwards.
"""

import json
import sys
import tempfile

import numpy as np
from pysph.examples.dam_break_2d import DamBreak2D
from pysph.solver.utils import get_files, iter_output

# Martin & Moyce (1952) times, T = t sqrt(2 g / a), a = 1 m.
TIMES = [0.832, 0.849, 1.212, 1.219, 1.602, 1.997, 2.283, 2.547, 2.950]
SCALE = np.sqrt(2.0 * 9.81 / 1.0)


class Baseline(DamBreak2D):
    def configure_scheme(self):
        super().configure_scheme()
        solver = self.scheme.get_solver()
        solver.tf = TIMES[-1] / SCALE + 1e-4
        solver.output_at_times = np.array([t / SCALE for t in TIMES])
        solver.pfreq = 10**9


def main():
    if len(sys.argv) > 1:
        run(sys.argv[1])
    else:
        with tempfile.TemporaryDirectory(prefix="pysph_dam_break_") as out:
            run(out)


def run(out):
    sys.argv = [sys.argv[0], "-d", out, "--no-openmp", "-q"]
    app = Baseline(fname="dam_break_2d")
    app.run()
    solver = app.scheme.get_solver()
    fluid, boundary = app.particles
    nf, nb = fluid.get_number_of_particles(), boundary.get_number_of_particles()
    steps = solver.count
    # PySPH's own timing of the run (its "Run took"), without set-up and code generation.
    with open(app.info_filename) as f:
        run_s = json.load(f)["cpu_time"]
    print(f"particles: {nf} fluid + {nb} boundary = {nf + nb}")
    print(f"steps: {steps} in {run_s:.2f} s (one thread)")
    print(f"particle-steps/s: {nf * steps / run_s:.3e} fluid, {(nf + nb) * steps / run_s:.3e} all")
    dx = 0.03
    for sd, arr in iter_output(get_files(out, "dam_break_2d"), "fluid"):
        t = sd["t"] * SCALE
        if t < 0.5:
            continue
        x = arr.get("x").max()
        # The first boundary particle is at x = 0 and the fluid starts at x = dx, so the wall
        # face is at dx/2 and the column is a = 1 m wide from it.
        print(f"T = {t:.3f}: Z (farthest particle) = {x:.3f}, from the wall face {x - 0.5 * dx:.3f}")


if __name__ == "__main__":
    main()
