#!/usr/bin/env python3
"""JSBSim reference timing for `voltwake bench --vs-jsbsim`: a trimmed Cessna 172 cruise.

JSBSim (PyPI `jsbsim`, pinned in tests/python/requirements.txt) is a peer for comparison only,
never Voltwake's runtime. This script loads the c172 model shipped in the wheel
(`jsbsim.get_default_root_dir()`, default `c172x`) at JSBSim's default rate (120 Hz, dt 1/120 s,
not changed here), initialises a level cruise (default 4,000 ft, 100 KTAS), trims it (full trim,
`do_trim(1)`; a `TrimFailureError` or a trimmed state off the requested one is a failure), then
runs `--seconds` simulated seconds with every output disabled and the controls held at their
trimmed values.

Timing: `time.perf_counter` around the `fdm.run()` calls only (in 1 s chunks of 120 steps; the
altitude and airspeed are sampled between chunks, outside the timed part). Model loading,
initialisation and trim are excluded. Each of `--repeat` runs uses a fresh `FGFDMExec`; the
figures of every run, the best (least wall time) and the median are reported.

Sanity check of each run (`cruise_ok`): the trim converged and, over the run, the altitude stayed
within `--max-alt-drift-ft` of the trimmed one, the true airspeed within `--max-speed-drift-kt`
and the bank angle within 10 degrees.

Output: one JSON object on stdout (see `result` below). Exit status 0 when every run stayed in
cruise, 4 when a trim failed or a run left the cruise, 3 when jsbsim cannot be imported (the
caller reports how to install it), 2 for bad arguments.
"""
import argparse
import json
import math
import os
import platform
import statistics
import sys
import tempfile
import time

try:
    import jsbsim
except Exception as exc:  # pragma: no cover - environment check
    print(f"jsbsim not importable ({sys.executable}): {exc}", file=sys.stderr)
    sys.exit(3)

FULL_TRIM = 1  # JSBSim tFull: longitudinal and lateral
STEPS_PER_CHUNK = 120  # 1 simulated second at 120 Hz
OUTPUT_DIR = tempfile.TemporaryDirectory(prefix="jsbsim-bench-")


def finite(v):
    """The result with NaN and infinities as null (strict JSON)."""
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, dict):
        return {k: finite(x) for k, x in v.items()}
    if isinstance(v, list):
        return [finite(x) for x in v]
    return v


def quiet():
    """Silence JSBSim's console messages (model loading, the trim report)."""
    if hasattr(jsbsim, "set_logger") and hasattr(jsbsim, "DefaultLogger"):
        jsbsim.set_logger(jsbsim.DefaultLogger(jsbsim.LogLevel.ERROR))


def trimmed_cruise(args):
    """A fresh FGFDMExec with the aircraft trimmed in level cruise, and the trim's report."""
    fdm = jsbsim.FGFDMExec(None)  # the wheel's own data (aircraft/, engine/, systems/)
    fdm.set_debug_level(0)
    # c172x declares a CSV output, whose file is created (header only) when the model loads:
    # keep it out of the caller's working directory.
    fdm.set_output_path(OUTPUT_DIR.name)
    if not fdm.load_model(args.aircraft):
        raise SystemExit(f"cannot load aircraft {args.aircraft} from {jsbsim.get_default_root_dir()}")
    fdm.disable_output()  # nothing is logged during the run
    fdm["ic/h-sl-ft"] = args.alt_ft
    fdm["ic/vt-kts"] = args.ktas
    fdm["ic/gamma-deg"] = 0.0
    fdm["ic/phi-deg"] = 0.0
    fdm["ic/psi-true-deg"] = 200.0
    fdm["ic/lat-geod-deg"] = 28.0
    fdm["ic/long-gc-deg"] = -90.0
    if not fdm.run_ic():
        raise SystemExit("run_ic failed")
    fdm["fcs/mixture-cmd-norm"] = 1.0
    fdm["fcs/throttle-cmd-norm"] = 0.6  # starting guess, trimmed below
    fdm["propulsion/magneto_cmd"] = 3
    fdm["propulsion/set-running"] = -1  # every engine running
    trim = {"converged": False}
    try:
        fdm.do_trim(FULL_TRIM)
        trim["converged"] = fdm["simulation/trim-completed"] == 1.0
    except jsbsim.TrimFailureError as exc:
        trim["error"] = str(exc)
    trim.update(
        {
            "alt_ft": fdm["position/h-sl-ft"],
            "ktas": fdm["velocities/vtrue-kts"],
            "gamma_deg": fdm["flight-path/gamma-deg"],
            "alpha_deg": fdm["aero/alpha-deg"],
            "throttle": fdm["fcs/throttle-cmd-norm"],
            "pitch_trim": fdm["fcs/pitch-trim-cmd-norm"],
            "engine_rpm": fdm["propulsion/engine/engine-rpm"],
        }
    )
    # The trimmed state must be the requested one (the trim moves controls and attitude only).
    trim["on_condition"] = (
        abs(trim["alt_ft"] - args.alt_ft) < 1.0
        and abs(trim["ktas"] - args.ktas) < 0.5
        and abs(trim["gamma_deg"]) < 0.2
    )
    return fdm, trim


def one_run(args):
    fdm, trim = trimmed_cruise(args)
    dt = fdm.get_delta_t()
    if not (trim["converged"] and trim["on_condition"]):
        return {"dt_s": dt, "trim": trim, "cruise_ok": False}
    steps = int(round(args.seconds / dt))
    h0, v0 = fdm["position/h-sl-ft"], fdm["velocities/vtrue-kts"]
    dh_max = dv_max = phi_max = 0.0
    wall = 0.0
    done = 0
    ended_early = False
    run = fdm.run
    while done < steps:
        n = min(STEPS_PER_CHUNK, steps - done)
        t0 = time.perf_counter()
        for _ in range(n):
            if not run():
                ended_early = True
                break
        wall += time.perf_counter() - t0
        done += n
        if ended_early:
            break
        dh_max = max(dh_max, abs(fdm["position/h-sl-ft"] - h0))
        dv_max = max(dv_max, abs(fdm["velocities/vtrue-kts"] - v0))
        phi_max = max(phi_max, abs(fdm["attitude/phi-deg"]))
    sim_s = fdm.get_sim_time()
    drift = {
        "max_alt_drift_ft": dh_max,
        "max_speed_drift_kt": dv_max,
        "max_bank_deg": phi_max,
        "final_alt_ft": fdm["position/h-sl-ft"],
        "final_ktas": fdm["velocities/vtrue-kts"],
    }
    cruise_ok = (
        trim["converged"]
        and trim["on_condition"]
        and not ended_early
        and math.isfinite(dh_max)
        and dh_max <= args.max_alt_drift_ft
        and dv_max <= args.max_speed_drift_kt
        and phi_max <= 10.0
    )
    return {
        "dt_s": dt,
        "steps": done,
        "sim_seconds": sim_s,
        "wall_s": wall,
        "us_per_step": wall / max(done, 1) * 1e6,
        "us_per_sim_s": wall / sim_s * 1e6 if sim_s > 0 else float("nan"),
        "trim": trim,
        "drift": drift,
        "cruise_ok": cruise_ok,
    }


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--aircraft", default="c172x", help="JSBSim model (c172x or c172p)")
    p.add_argument("--seconds", type=float, default=600.0, help="simulated seconds per run")
    p.add_argument("--repeat", type=int, default=3, help="runs (fresh FGFDMExec each)")
    p.add_argument("--alt-ft", type=float, default=4000.0)
    p.add_argument("--ktas", type=float, default=100.0)
    p.add_argument("--max-alt-drift-ft", type=float, default=50.0)
    p.add_argument("--max-speed-drift-kt", type=float, default=2.0)
    args = p.parse_args()
    if args.seconds <= 0 or args.repeat < 1:
        p.error("--seconds must be > 0 and --repeat >= 1")
    # JSBSim writes some messages (trim diagnostics) straight to the C++ stdout: send everything
    # but the JSON result to stderr.
    out = os.fdopen(os.dup(1), "w")
    sys.stdout.flush()
    os.dup2(2, 1)
    quiet()
    runs = []
    for _ in range(args.repeat):
        runs.append(one_run(args))
        if "wall_s" not in runs[-1]:
            json.dump(finite({"peer": "jsbsim", "cruise_ok": False, "runs": runs}), out, indent=1)
            print(f"trim failed: {runs[-1]['trim']}", file=sys.stderr)
            return 4
    walls = [r["wall_s"] for r in runs]
    best = min(runs, key=lambda r: r["wall_s"])
    median_wall = statistics.median(walls)
    sim_s = best["sim_seconds"]
    result = {
        "peer": "jsbsim",
        "jsbsim_version": jsbsim.__version__,
        "python": platform.python_version(),
        "aircraft": args.aircraft,
        "dt_s": best["dt_s"],
        "rate_hz": 1.0 / best["dt_s"],
        "cruise": {"alt_ft": args.alt_ft, "ktas": args.ktas},
        "sim_seconds": sim_s,
        "steps": best["steps"],
        "repeat": args.repeat,
        "best": {
            "wall_s": best["wall_s"],
            "us_per_step": best["us_per_step"],
            "us_per_sim_s": best["us_per_sim_s"],
        },
        "median": {
            "wall_s": median_wall,
            "us_per_step": median_wall / best["steps"] * 1e6,
            "us_per_sim_s": median_wall / sim_s * 1e6,
        },
        "cruise_ok": all(r["cruise_ok"] for r in runs),
        "runs": runs,
    }
    json.dump(finite(result), out, indent=1)
    out.write("\n")
    out.flush()
    return 0 if result["cruise_ok"] else 4


if __name__ == "__main__":
    sys.exit(main())
