"""JSBSim's ZLT-NT and the imported one, side by side for 60 s (docs/jsbsim.md, "Side by side").

Both fly from 300 m at 5 m/s (JSBSim's reset00, weighed off as in ``bench/jsbsim_ref.py``)
with the engines off and the thrust forced instead: a copy of the ZLT-NT with two external
forces at its side engines, along the body x axis, whose magnitude follows ``THRUST`` in
both tools (identical thrust by construction); the pitch trim command steps to 0.5 at 10 s.
airshipsim's vehicle takes from JSBSim what JSBSim sets at run time: the ballast its
static-trim channel sets, the fuel, the gas and ballonet contents. Printed:

1. the terms at JSBSim's states: airshipsim's aerodynamic wrench there against JSBSim's;
2. the largest differences of altitude, surge and heave speed and pitch over the 60 s, step
   by step: airshipsim as imported (gravity 9.80665 m/s^2); with the effective gravity of
   JSBSim's rotating WGS-84 Earth there (its gravitation less the centrifugal acceleration,
   the flat-Earth equivalent); with JSBSim's gas-cell buoyancy given as an input force (its
   slack cell and warming gas, not modelled yet); with the options that reproduce JSBSim's
   added mass and air data (``ModelOptions``: the environment at the CG, no added-mass
   Coriolis terms, the local density, JSBSim's 2-3 s ramp); and with the pitch and yaw added
   mass reversed, as the ZLT-NT's old force pairs apply them in JSBSim (docs/jsbsim.md).

``compare()`` returns the differences (``tests/test_jsbsim_side_by_side.py``).

How to run::

    python docs/scripts/jsbsim_side_by_side.py      # about a minute on 2 cores
"""

from __future__ import annotations

import os
import sys

import jax.numpy as jnp
import jsbsim
import numpy as np
import tomli_w

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "bench"))
from jsbsim_ref import _quiet  # noqa: E402  (the bench's JSBSim helpers)

import airshipsim as asim  # noqa: E402
from airshipsim.core.dynamics import wrenches  # noqa: E402
from airshipsim.environment import isa  # noqa: E402
from airshipsim.environment.gravity import ConstantGravity  # noqa: E402
from airshipsim.frames import euler_to_quat  # noqa: E402
from airshipsim.io.jsbsim import JSBSimFileError, import_tables  # noqa: E402
from airshipsim.sim.inputs import InputSchedule  # noqa: E402
from airshipsim.vehicle.io import load_vehicle_text  # noqa: E402

FT, LB = 0.3048, 0.45359237
LBF = LB * 9.80665
SLUG = LB * 32.174049  # JSBSim's slug, to read its outputs
MOLAR = {"helium": 0.00027409 * SLUG, "air": 0.0019186 * SLUG}  # [kg/mol] FGGasCell
DT = 1 / 120
STATE = ["position/h-sl-ft", "velocities/u-fps", "velocities/v-fps", "velocities/w-fps",
         "velocities/p-rad_sec", "velocities/q-rad_sec", "velocities/r-rad_sec",
         "attitude/phi-rad", "attitude/theta-rad", "attitude/psi-rad",
         "buoyant_forces/gas-cell/buoyancy-lbs", "simulation/sim-time-sec",
         "buoyant_forces/gas-cell/temp-R", "atmosphere/T-R"]  # fmt: skip
TERMS = {
    "weight X [N]": ("forces/fbx-weight-lbs", "gravity", 0, LBF),
    "aero X [N]": ("forces/fbx-aero-lbs", "aero_jsbsim", 0, LBF),
    "aero Z [N]": ("forces/fbz-aero-lbs", "aero_jsbsim", 2, LBF),
    "aero M [N m]": ("moments/m-aero-lbsft", "aero_jsbsim", 4, LBF * FT),
}
STEP_TIME, STEP = 10.0, 0.5  # [s], the pitch trim command
THRUST = ((0.0, 0.0), (5.0, 2000.0), (25.0, 800.0), (45.0, 0.0))  # [s], [N] on each side
FORCED = """  <force name="forced-thrust-{side}" frame="BODY">
   <location unit="M"><x> 25.5 </x><y> {y} </y><z> -3.5 </z></location>
   <direction><x> -1.0 </x><y> 0.0 </y><z> 0.0 </z></direction>
  </force>
"""  # at the side engines; the structural x axis points aft, so forward is -1


def thrust_at(time: np.ndarray) -> np.ndarray:
    """The forced thrust on each side [N] at ``time`` [s] (held between the rows)."""
    starts = np.array([row[0] for row in THRUST])
    values = np.array([row[1] for row in THRUST])
    return values[np.searchsorted(starts, time, side="right") - 1]


def aircraft_root(folder: str) -> str:
    """A JSBSim data folder holding a copy of the ZLT-NT with the two forced-thrust forces
    (its engine and system folders linked to JSBSim's own)."""
    import shutil

    base = jsbsim.get_default_root_dir()
    target = os.path.join(folder, "aircraft", "ZLT-NT")
    shutil.copytree(os.path.join(base, "aircraft", "ZLT-NT"), target)
    for name in ("engine", "systems"):
        os.symlink(os.path.join(base, name), os.path.join(folder, name))
    path = os.path.join(target, "ZLT-NT.xml")
    with open(path) as stream:
        text = stream.read()
    forces = FORCED.format(side="left", y=-8.6) + FORCED.format(side="right", y=8.6)
    text = text.replace(" <external_reactions>\n", " <external_reactions>\n" + forces, 1)
    with open(path, "w") as stream:
        stream.write(text)
    return folder


def fly_jsbsim(root: str):
    """JSBSim's 60 s: the records every 0.1 s and what airshipsim must take from it."""
    with _quiet():
        fdm = jsbsim.FGFDMExec(root, None)
        fdm.set_debug_level(0)
        fdm.load_model("ZLT-NT")
        fdm.load_ic("reset00", True)
        fdm["ic/h-agl-ft"], fdm["ic/u-fps"] = 300 / FT, 5 / FT
        fdm.set_dt(DT)
        fdm.run_ic()
        fdm.run()
        fdm["inertia/pointmass-weight-lbs[0]"] += (
            fdm["buoyant_forces/gas-cell[0]/buoyancy-lbs"] - fdm["inertia/weight-lbs"]
        )
        fdm.run()
        fdm.run()
        taken = {k: fdm[k] for k in (
            "inertia/pointmass-weight-lbs[0]", "inertia/pointmass-weight-lbs[1]",
            "inertia/pointmass-weight-lbs[2]", "buoyant_forces/gas-cell/contents-mol",
            "buoyant_forces/gas-cell/ballonet[0]/contents-mol",
            "buoyant_forces/gas-cell/ballonet[1]/contents-mol",
            "aero/constants/added-mass/tweak-factor", "accelerations/gravity-ft_sec2",
            "position/radius-to-vehicle-ft", "position/lat-gc-rad",
            *(f"propulsion/tank[{k}]/contents-lbs" for k in range(3)))}  # fmt: skip
        keys = STATE + [v[0] for v in TERMS.values()]
        rows, n = [[fdm[k] for k in keys]], 0
        while n < round(60 / DT):
            if n == round(STEP_TIME / DT):
                fdm["fcs/pitch-trim-cmd-norm"] = STEP
            for side in ("left", "right"):
                force = thrust_at(np.array(n * DT)) / LBF
                fdm[f"external_reactions/forced-thrust-{side}/magnitude"] = float(force)
            fdm.run()
            n += 1
            if n % 12 == 0:
                rows.append([fdm[k] for k in keys])
    record = np.array(rows)
    return {k: record[:, i] for i, k in enumerate(keys)}, taken


def imported(taken, root, reversed_rotation=False):
    """The imported ZLT-NT with JSBSim's run-time masses and a force input for its gas;
    ``reversed_rotation``: its pitch and yaw added mass (pure moments about the AERORP, the
    same about any point) of the opposite sign, ``M_A - 2 diag(0, 0, 0, 0, J_q, J_r)``."""
    try:
        import_tables("ZLT-NT", root=root)
    except JSBSimFileError as exc:
        skip = eval(str(exc).split("pass skip=")[1].split(" (CLI")[0])
    tweak = "aero/constants/added-mass/tweak-factor"
    tables = import_tables("ZLT-NT", root=root, skip=skip, given={tweak: taken[tweak]})
    masses = {m["name"]: m for m in tables["masses"]}
    for k, name in enumerate(("Ballast_Center", "Ballast_Forward", "Ballast_Aft")):
        masses[name]["mass"] = taken[f"inertia/pointmass-weight-lbs[{k}]"] * LB
    for k, tank in enumerate(tables["tanks"]):
        tank["mass"] = taken[f"propulsion/tank[{k}]/contents-lbs"] * LB
    for k, bag in enumerate(tables["ballonets"]):  # the air, at the fill condition
        air = taken[f"buoyant_forces/gas-cell/ballonet[{k}]/contents-mol"] * MOLAR["air"]
        bag["fill_volume"] = air / float(isa(0.0).density)
    tables.pop("gas", None)
    tables["envelope"]["gas_mass"] = taken["buoyant_forces/gas-cell/contents-mol"] * MOLAR["helium"]
    centre = np.array(tables["envelope"]["nose"]) - [tables["envelope"]["semi_axes"][0], 0, 0]
    tables["external_forces"] = [*tables.get("external_forces", []),
                                 {"name": "jsbsim_gas", "position": list(centre),
                                  "direction": [0.0, 0.0, -1.0], "frame": "local"}]  # fmt: skip
    text = tomli_w.dumps(_without_none(tables))
    folder = os.path.join(root, "aircraft", "ZLT-NT")
    model = asim.build_model(load_vehicle_text(text, folder=folder))
    if not reversed_rotation:
        return model
    rotation = np.zeros((6, 6))
    rotation[4, 4], rotation[5, 5] = (tables["added_mass"]["matrix"][i][i] for i in (4, 5))
    return model.replace(M_A=model.M_A - 2.0 * jnp.asarray(rotation))


def _without_none(value):
    if isinstance(value, dict):
        return {k: _without_none(v) for k, v in value.items() if v is not None}
    if isinstance(value, list):
        return [_without_none(v) for v in value]
    return value


OMEGA_EARTH = 7.292115e-5  # [rad/s] WGS-84


def effective_gravity(taken) -> float:
    """JSBSim's gravitation there less the vertical centrifugal acceleration of the Earth's
    rotation, ``omega^2 r cos^2(latitude)`` [m/s^2]: the flat-Earth equivalent (its horizontal
    part cancels the gravitation's, along the geodetic vertical)."""
    r = taken["position/radius-to-vehicle-ft"] * FT
    centrifugal = OMEGA_EARTH**2 * r * np.cos(taken["position/lat-gc-rad"]) ** 2
    return taken["accelerations/gravity-ft_sec2"] * FT - centrifugal


def compare(verbose: bool = False) -> dict[str, list[float]]:
    """``{case: [max |altitude| m, |u| m/s, |w| m/s, |theta| deg]}`` of JSBSim minus airshipsim
    over the 60 s (module docstring); prints the terms and the table when ``verbose``."""
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        root = aircraft_root(folder)
        jsb, taken = fly_jsbsim(root)
        model = imported(taken, root)
        reversed_model = imported(taken, root, reversed_rotation=True)
    t = jsb["simulation/sim-time-sec"] - jsb["simulation/sim-time-sec"][0]
    g = effective_gravity(taken)
    names = model.input_names
    h = jsb["position/h-sl-ft"] * FT
    gas = jsb["buoyant_forces/gas-cell/buoyancy-lbs"] * LBF
    slack = gas - np.array([float(isa(x).density) for x in h]) * float(model.volume) * g
    u = np.zeros((len(t), model.n_inputs))
    u[t >= STEP_TIME, names.index("pitch_trim_cmd")] = STEP
    for side in ("left", "right"):  # JSBSim applies the magnitude set before each frame
        u[:, names.index(f"force_forced_thrust_{side}")] = thrust_at(t)
    if verbose:
        print(f"JSBSim {jsbsim.__version__}, ZLT-NT, 60 s, thrust {THRUST}, pitch trim {STEP} from "
              f"{STEP_TIME} s; effective gravity {g:.5f} m/s^2 (gravitation "
              f"{taken['accelerations/gravity-ft_sec2'] * FT:.5f})")  # fmt: skip
        print(f"JSBSim's gas cell against the full envelope: {slack[0]:.0f} N at 0 s, "
              f"{slack[-1]:.0f} N at 60 s (its slack and its gas warming)")  # fmt: skip
        temp, air = jsb["buoyant_forces/gas-cell/temp-R"], jsb["atmosphere/T-R"]
        print(f"JSBSim's gas: {temp[0]:.2f} degR at 0 s, {temp[-1]:.2f} degR at 60 s", end="")
        print(f"; the air {air[0]:.2f} degR")
        _print_air_data_point(jsb, model)
        _print_terms(jsb, t, u, model.with_options(environment_at="cg"), g)
    t0 = jsb["simulation/sim-time-sec"][0]
    tweak = taken["aero/constants/added-mass/tweak-factor"]
    jsbsim_like = {"environment_at": "cg", "added_mass_coriolis": False,
                   "added_mass_reference_density": 1.225,
                   "added_mass_ramp": (float(2.0 - t0), float(2.0 + tweak - t0))}  # fmt: skip
    cases = {
        "as imported": (model, {}, False, 9.80665),
        "effective gravity": (model, {}, False, g),
        "and JSBSim's gas given": (model, {}, True, g),
        "and the options": (model, jsbsim_like, True, g),
        "and pitch, yaw added mass reversed": (reversed_model, jsbsim_like, True, g),
    }
    start = asim.InitialState(
        position_n=(0.0, 0.0, -h[0]),
        velocity_b=(jsb["velocities/u-fps"][0] * FT, 0.0, jsb["velocities/w-fps"][0] * FT),
        euler=(jsb["attitude/phi-rad"][0], jsb["attitude/theta-rad"][0], 0.0),
    )
    out = {}
    for label, (vehicle, options, given, gravity) in cases.items():
        inputs = u.copy()
        if given:
            inputs[:, names.index("force_jsbsim_gas")] = slack
        env = asim.Environment(gravity=ConstantGravity(gravity))
        run = asim.simulate(vehicle.with_options(**options), 60.0, 0.01, initial=start,
                            inputs=InputSchedule(t, inputs), env=env)  # fmt: skip
        ours = {c: np.interp(t, np.asarray(run.time), np.asarray(run[c]))
                for c in ("altitude", "u", "w", "theta")}  # fmt: skip
        out[label] = [float(np.max(np.abs(ours["altitude"] - h))),
                      float(np.max(np.abs(ours["u"] - jsb["velocities/u-fps"] * FT))),
                      float(np.max(np.abs(ours["w"] - jsb["velocities/w-fps"] * FT))),
                      float(np.degrees(np.max(np.abs(ours["theta"] - jsb["attitude/theta-rad"])))),
                      float(h[-1]), float(ours["altitude"][-1])]  # fmt: skip
    if verbose:
        print("\n2. Largest differences over 60 s (JSBSim - airshipsim)")
        header = ("altitude [m]", "u [m/s]", "w [m/s]", "theta [deg]", "end altitude J, A [m]")
        print(f"{'case':36s} " + " ".join(f"{c:>13s}" for c in header))
        for label, row in out.items():
            cells = [f"{d:13.3f}" for d in row[:4]] + [f"{row[4]:6.1f}, {row[5]:5.1f}"]
            print(f"{label:36s} " + " ".join(cells))
    return out


def _print_air_data_point(jsb, model) -> None:
    """How far the centre of volume is above the CG, the pressure difference that makes, and
    the ZLT-NT's envelope drag factor (its file's table) at that overpressure and at none."""
    height = float(model.r_g[2] - model.r_b[2])  # FRD: z down
    h = jsb["position/h-sl-ft"][0] * FT
    dp = (float(isa(h).pressure) - float(isa(h + height).pressure)) / (LBF / FT**2)
    aero = next(f for f in model.forces if f.name == "aero_jsbsim")
    table = aero.steps[aero.step_names.index("aero/envelope/drag-force-factor")]
    factor = [float(table({"aero/envelope/pressure-psf": jnp.asarray(p)})) for p in (0.0, dp)]
    print(
        f"centre of volume {height:.2f} m above the CG: {dp:.3f} lbf/ft^2 less pressure; "
        f"envelope drag factor {factor[0]:.2f} at no overpressure, {factor[1]:.2f} at that"
    )


def _print_terms(jsb, t, u, model, g) -> None:
    print("\n1. Terms at JSBSim's states (environment at the CG, as JSBSim's)")
    env = asim.Environment(gravity=ConstantGravity(g))
    x0 = np.asarray(asim.InitialState().to_state(model))
    print(f"{'t [s]':>6s} " + " ".join(f"{k + ' J':>15s} {k + ' A':>15s}" for k in TERMS))
    for time in (1.0, 5.0, 20.0, 40.0, 60.0):
        k = int(np.argmin(np.abs(t - time)))
        x = x0.copy()
        x[2] = -jsb["position/h-sl-ft"][k] * FT
        euler = (jsb[f"attitude/{a}-rad"][k] for a in ("phi", "theta", "psi"))
        x[3:7] = np.asarray(euler_to_quat(*euler))
        x[7:10] = [jsb[f"velocities/{a}-fps"][k] * FT for a in "uvw"]
        x[10:13] = [jsb[f"velocities/{a}-rad_sec"][k] for a in "pqr"]
        w = wrenches(0.0, jnp.asarray(x), jnp.asarray(u[k]), model, env)
        cells = []
        for prop, term, axis, factor in TERMS.values():
            cells.append(f"{jsb[prop][k] * factor:15.2f} {float(w[term][axis]):15.2f}")
        print(f"{time:6.1f} " + " ".join(cells))


if __name__ == "__main__":
    compare(verbose=True)
