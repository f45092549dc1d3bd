"""pyins half of scripts/bench_vs_pyins.sh: the static 0.1 deg/h job in pyins, timed.

Run by the shell script inside its scratch virtual environment. The job is the one a pyins
user writes for "static INS with biased gyros" (the package's own tests do the same):
`pyins.sim.generate_imu` on a constant trajectory (increment-type IMU, as sinsrot's are),
`pyins.inertial_sensor.apply_imu_parameters` with a constant gyro bias,
`pyins.strapdown.compute_increments_from_imu` (coning/sculling) and
`pyins.strapdown.Integrator` (numba), then `pyins.transform.compute_state_difference`
against the true trajectory.

Prints one line per timed run (`time <phase> <seconds>`) and the final errors
(`final <name> <value>`), which the shell script turns into its table.
"""

import argparse
import time

import numpy as np
from pyins import inertial_sensor, sim, strapdown, transform

# 0.1 deg/h in rad/s: pyins takes SI rates.
BIAS_RAD_S = np.deg2rad(0.1) / 3600.0
# pyins' body frame is x forward, y right, z down; sinsrot's is x right, y forward, z up.
# sinsrot's +0.1 deg/h on each of its gyros is, on pyins' axes, +0.1 forward, +0.1 right and
# -0.1 down: the same physical bias, so that the two runs are one job.
GYRO_BIAS_FRD = BIAS_RAD_S * np.array([1.0, 1.0, -1.0])


def job(duration_s, rate_hz, lat_deg, lon_deg, height_m):
    """One whole run; returns (seconds in IMU generation + errors, seconds navigating, errors)."""
    t0 = time.perf_counter()
    dt = 1.0 / rate_hz
    n = round(duration_s * rate_hz) + 1
    t = np.arange(n) * dt
    lla = np.tile([lat_deg, lon_deg, height_m], (n, 1))
    rph = np.zeros((n, 3))  # level, heading north (sinsrot's static start)
    truth, imu = sim.generate_imu(t, lla, rph, sensor_type="increment")
    gyro = inertial_sensor.Parameters(bias=GYRO_BIAS_FRD)
    imu = inertial_sensor.apply_imu_parameters(imu, "increment", gyro_parameters=gyro)
    t1 = time.perf_counter()
    increments = strapdown.compute_increments_from_imu(imu, "increment")
    # Height held at truth, as sinsrot's static scenario does (nav.vertical = "fixed").
    integrator = strapdown.Integrator(truth.iloc[0], with_altitude=False)
    nav = integrator.integrate(increments)
    err = transform.compute_state_difference(nav, truth).iloc[-1]
    t2 = time.perf_counter()
    return t1 - t0, t2 - t1, err


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--duration-s", type=float, default=3600.0)
    p.add_argument("--rate-hz", type=float, default=50.0)
    a = p.parse_args()
    args = (a.duration_s, a.rate_hz, 20.0, 110.0, 500.0)

    # Warm-up: the first call compiles pyins' numba kernels (no on-disk cache in pyins).
    gen, navt, _ = job(*args)
    print(f"warmup total {gen + navt:.4f}", flush=True)
    err = None
    for _ in range(a.repeats):
        gen, navt, err = job(*args)
        print(f"time total {gen + navt:.4f}")
        print(f"time sim {gen:.4f}")
        print(f"time nav {navt:.4f}")
    # compute_state_difference: nav - truth; north/east in m, angles in deg.
    print(f"final heading_deg {err['heading']:.6e}")
    print(f"final north_m {err['north']:.6e}")
    print(f"final east_m {err['east']:.6e}")
    print(f"final vel_north_mps {err['VN']:.6e}")
    print(f"final vel_east_mps {err['VE']:.6e}")


if __name__ == "__main__":
    main()
