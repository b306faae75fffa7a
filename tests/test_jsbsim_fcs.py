"""JSBSim's flight-control channels imported (issue [K] item 1): normalized commands to surface
and swivel positions, checked against JSBSim run in this process.

Independent answer: JSBSim's own properties after a frame (``fcs/elevator-pos-rad``,
``fcs/rudder-pos-rad``, the swivel actuators' commands ``fcs/etc/*-swivel-cmd-rad``, the
actuators' positions, the propulsion forces). The commands are read back from JSBSim after
the frame (its autopilot channels, left out here, may set some), so both evaluate the same
inputs. Tolerance 1e-12 relative: the same arithmetic in another order (FGGain.cpp).
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

import jax.numpy as jnp
import numpy as np
import pytest

import airshipsim as asim
from airshipsim.core.dynamics import derivatives
from airshipsim.io.jsbsim import JSBSimFileError, import_tables, load_aircraft
from airshipsim.vehicle.jsbsim_fcs_xml import parse_channels
from airshipsim.vehicle.validation import SpecError

jsbsim = pytest.importorskip("jsbsim")  # the [jsbsim] extra; `make test` installs it

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))
from jsbsim_ref import _build_fdm, _quiet  # noqa: E402  (the bench's ZLT-NT with engines running)

ROOT = Path(jsbsim.get_default_root_dir())
LBF = 0.45359237 * 9.80665  # [N]
SAME_ARITHMETIC = 1e-12  # [-] relative
GIVEN = {
    "ZLT-NT": {"buoyant_forces/gas-cell/pressure-psf": 2116.0,
               "aero/constants/added-mass/tweak-factor": 1.0},
    "Submarine_Scout": {},
}  # fmt: skip


def skips(name):
    with pytest.raises(JSBSimFileError) as info:
        import_tables(name)
    return eval(str(info.value).split("pass skip=")[1].split(" (CLI")[0])


def imported(name):
    return asim.build_model(load_aircraft(name, skip=skips(name), given=GIVEN[name]))


def fresh(name, dt=1 / 120):
    with _quiet():
        fdm = jsbsim.FGFDMExec(str(ROOT), None)
        fdm.set_debug_level(0)
        fdm.load_model(name)
        fdm.set_dt(dt)
        fdm.run_ic()
    return fdm


def commands_of(model):
    """``{command property: input name}`` of the model's flight control."""
    pairs = zip(model.flight_control.commands, model.input_names, strict=True)
    return {prop: name for prop, name in pairs if prop is not None}


@pytest.mark.parametrize("name", ["ZLT-NT", "Submarine_Scout"])
def test_surface_positions_are_jsbsim_s(name):
    """300 random command sets (pitch and yaw beyond the +-1 clip, swivels in their domain):
    the elevator and rudder positions and the swivel actuators' commands agree with JSBSim's."""
    model = imported(name)
    fdm = fresh(name)
    rng = np.random.default_rng(7)
    checked = {"elevator": "fcs/elevator-pos-rad", "rudder": "fcs/rudder-pos-rad"}
    swivels = ["fcs/etc/side-engine-swivel-cmd-rad", "fcs/etc/rear-engine-swivel-cmd-rad"]
    swivels = swivels if name == "ZLT-NT" else []
    commands = commands_of(model)
    worst = 0.0
    for _ in range(300):
        for prop in commands:
            swivel = "swivel" in prop
            fdm[prop] = rng.uniform(0.0, 1.0) if swivel else rng.uniform(-1.4, 1.4)
        with _quiet():
            fdm.run()
        u = np.zeros(model.n_inputs)
        for k, prop in enumerate(model.flight_control.commands):
            if prop is not None:
                u[k] = fdm[prop]  # what JSBSim's channels read this frame
        positions = dict(zip(model.position_names, np.asarray(model.positions(jnp.asarray(u))),
                             strict=True))  # fmt: skip
        values = model.flight_control.properties(jnp.asarray(u))
        for position, prop in checked.items():
            assert positions[position] == pytest.approx(fdm[prop], rel=SAME_ARITHMETIC, abs=1e-15)
            worst = max(worst, abs(positions[position] - fdm[prop]))
        for prop in swivels:
            assert float(values[prop]) == pytest.approx(fdm[prop], rel=SAME_ARITHMETIC)
    assert worst < 1e-14


def test_swivel_actuators_move_at_jsbsim_s_rate_limit():
    """A step of the side-engine swivel command: JSBSim's actuator moves 0.5 rad/s; the
    imported lag's rate at the same error is the same, and its position states are named."""
    model = imported("ZLT-NT")
    blocks = dict((b[0], b) for b in model.layout.blocks)
    assert blocks["actuators"][2] == ("actuator_vector_engine0", "actuator_vector_engine1",
                                      "actuator_vector_engine2")  # fmt: skip
    dt = 1 / 120
    fdm = fresh("ZLT-NT", dt)
    fdm["fcs/side-engine-swivel-cmd-norm"] = 0.5
    with _quiet():
        fdm.run()
        before = fdm["propulsion/engine[0]/pitch-angle-rad"]
        fdm.run()
    jsbsim_rate = (fdm["propulsion/engine[0]/pitch-angle-rad"] - before) / dt
    assert jsbsim_rate == pytest.approx(0.5, rel=1e-9)
    u = np.zeros(model.n_inputs)
    u[model.input_names.index("side_engine_swivel_cmd")] = 0.5
    x = asim.InitialState(position_n=(0, 0, -300.0)).to_state(model)
    x_dot = derivatives(0.0, x, jnp.asarray(u), model, asim.Environment())
    rate = np.asarray(x_dot[model.layout.slice("actuators")])
    assert rate[0] == pytest.approx(jsbsim_rate, rel=1e-9)
    assert rate[1] == pytest.approx(jsbsim_rate, rel=1e-9)
    assert rate[2] == 0.0


def test_swivelled_thrust_is_jsbsim_s():
    """JSBSim's engines running, side engines swivelling: each engine's thrust and angle
    from JSBSim fed to the imported thrusters give JSBSim's propulsion force (x and z)."""
    model = imported("ZLT-NT")
    with _quiet():
        fdm = _build_fdm(1 / 120)
        fdm["fcs/side-engine-swivel-cmd-norm"] = 0.4
    thrusters = [f for f in model.forces if type(f).__name__ == "Thruster"]
    index = {n: k for k, n in enumerate(model.position_names)}
    for frame in range(240):
        with _quiet():
            fdm.run()
        if frame % 40 != 39:
            continue
        u_pos = np.zeros(len(model.position_names))
        for k in range(4):
            u_pos[index[f"thrust_engine{k}"]] = fdm[f"propulsion/engine[{k}]/thrust-lbs"] * LBF
        for k in range(3):
            u_pos[index[f"vector_engine{k}"]] = fdm[f"propulsion/engine[{k}]/pitch-angle-rad"]
        state = _flight_state(model, u_pos)
        total = sum(np.asarray(t(state)) for t in thrusters)
        assert total[0] == pytest.approx(fdm["forces/fbx-prop-lbs"] * LBF, rel=1e-9)
        assert total[2] == pytest.approx(fdm["forces/fbz-prop-lbs"] * LBF, rel=1e-9)
    assert fdm["propulsion/engine[0]/pitch-angle-rad"] > 0.5  # it did swivel


def _flight_state(model, u_pos):
    """The force models' ``FlightState`` with positions ``u_pos`` (no flight control, no
    lags, rigid body at 300 m)."""
    from airshipsim.core.dynamics import flight_state
    from airshipsim.state import RIGID_BODY_LAYOUT

    bare = dataclasses.replace(model, flight_control=None, actuators=None, variable_mass=None,
                               input_names=model.position_names, layout=RIGID_BODY_LAYOUT,
                               initial_extra=jnp.zeros(0))  # fmt: skip
    x = asim.InitialState(position_n=(0, 0, -300.0)).to_state(bare)
    return flight_state(0.0, x, jnp.asarray(u_pos), bare, asim.Environment())[0]


def test_the_imported_commands_fly():
    """The imported ZLT-NT flies from its commands: full nose-up pitch command deflects the
    elevator to JSBSim's +20 deg and pitches the airship; jit and grad go through the channels."""
    import jax

    model = imported("ZLT-NT")
    u = np.zeros(model.n_inputs)
    u[model.input_names.index("pilot_pitch_cmd")] = 1.0
    positions = dict(zip(model.position_names, np.asarray(model.positions(jnp.asarray(u))),
                         strict=True))  # fmt: skip
    assert positions["elevator"] == pytest.approx(0.3491)  # the file's range, 20.0 deg
    gradient = jax.grad(lambda c: model.positions(jnp.asarray(u).at[3].set(c))[0])(0.2)
    assert float(gradient) == pytest.approx(0.3491)  # d elevator / d pilot pitch in the clip
    assert model.input_names[3] == "pilot_pitch_cmd"


def test_bad_flight_control_is_one_line(tmp_path):
    """A channel with an unknown component, a missing channel, an unread command: one line
    naming the file (and line) or the table and key."""
    bad = tmp_path / "fcs.xml"
    bad.write_text(
        '<flight_control name="x">\n <channel name="P">\n'
        '  <pid name="fcs/p"><input>fcs/a</input></pid>\n'
        " </channel>\n</flight_control>\n"
    )
    with pytest.raises(JSBSimFileError, match=r"fcs.xml:3: <pid>: .*not imported"):
        parse_channels([(bad, "P")])
    with pytest.raises(JSBSimFileError, match=r"no <channel name='Q'>"):
        parse_channels([(bad, "Q")])
    good = tmp_path / "good.xml"
    good.write_text('<flight_control name="x">\n <channel name="P">\n'
                    '  <summer name="fcs/s"><input>fcs/a</input><input>-fcs/b</input>'
                    '<clipto><min>-1</min><max>1</max></clipto><output>fcs/elevator-pos-rad</output>'
                    "</summer>\n </channel>\n</flight_control>\n")  # fmt: skip
    (definition,) = [parse_channels([(good, "P")])]
    assert {c.name for c in definition.components} == {"fcs/s"}
    spec = load_aircraft("Submarine_Scout", skip=skips("Submarine_Scout"))
    table = dataclasses.replace(spec.flight_control, commands={"fcs/elevator-cmd-norm": "e"})
    with pytest.raises(SpecError, match=r"\[flight_control\] commands: the channels read"):
        asim.build_model(dataclasses.replace(spec, flight_control=table))
