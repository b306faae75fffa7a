"""A ``[flight_control]`` block between the inputs and the force models (docs/jsbsim.md,
"Flight control"), on the UETT preset: commands mixed to its two horizontal surfaces.

Independent answers: the same vehicle without a flight control, flown or trimmed with the
surface positions the channels compute by hand (a scale of 0.35 rad per unit command, the
port surface the negative of the starboard one); the rate limit of a kinematic from its
detents. Tolerances: 1e-12 where the same arithmetic runs, the trim solver's 1e-9 else.
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import airshipsim as asim
from airshipsim.core.dynamics import derivatives
from airshipsim.vehicle import load_vehicle
from airshipsim.vehicle.flight_control_spec import FlightControlSpec
from airshipsim.vehicle.validation import SpecError

SCALE = 0.35  # [rad] per unit command (the channel's range)
CHANNELS = """<system name="uett mixing">
 <channel name="Pitch">
  <summer name="Pitch Trim Sum">
   <input>fcs/pitch-cmd-norm</input>
   <input>fcs/pitch-trim-cmd-norm</input>
   <clipto><min>-1</min><max>1</max></clipto>
  </summer>
  <aerosurface_scale name="fcs/elevator-pos-rad">
   <input>fcs/pitch-trim-sum</input>
   <range><min>-0.35</min><max>0.35</max></range>
  </aerosurface_scale>
  <pure_gain name="fcs/port-elevator-pos-rad">
   <input>fcs/elevator-pos-rad</input>
   <gain>-1</gain>
  </pure_gain>
 </channel>
 <channel name="Swivel">
  <kinematic name="fcs/swivel-pos-rad">
   <input>fcs/swivel-cmd-norm</input>
   <traverse>
    <setting><position>0</position><time>0</time></setting>
    <setting><position>0.5</position><time>2</time></setting>
    <setting><position>1.0</position><time>2</time></setting>
   </traverse>
  </kinematic>
 </channel>
</system>
"""


def mixed(tmp_path, channels=("Pitch",), **changes):
    """The UETT with its horizontal surfaces set by the Pitch channel."""
    path = tmp_path / "mixing.xml"
    path.write_text(CHANNELS)
    table = {
        "channels": [{"file": str(path), "name": c} for c in channels],
        "commands": {
            "fcs/pitch-cmd-norm": "pitch_cmd",
            "fcs/pitch-trim-cmd-norm": "pitch_trim_cmd",
        },
        "positions": {
            "surface_starboard": "fcs/elevator-pos-rad",
            "surface_port": "fcs/port-elevator-pos-rad",
        },
    }
    table.update(changes)
    return dataclasses.replace(load_vehicle("uett"), flight_control=FlightControlSpec(**table))


def test_inputs_are_the_commands_and_the_other_positions(tmp_path):
    model = asim.build_model(mixed(tmp_path))
    assert model.input_names == ("pitch_cmd", "pitch_trim_cmd", "surface_top", "surface_bottom",
                                 "thrust_port", "thrust_starboard")  # fmt: skip
    assert model.position_names == asim.build_model("uett").input_names
    u = jnp.array([0.5, 0.7, 0.01, 0.02, 3.0, 4.0])  # the sum clips at 1
    positions = np.asarray(model.positions(u))
    assert positions.tolist() == [0.01, SCALE, 0.02, -SCALE, 3.0, 4.0]
    gradient = jax.grad(lambda c: model.positions(u.at[0].set(c))[1])(0.2)
    assert float(gradient) == pytest.approx(SCALE, rel=1e-15)  # inside the clip


def test_a_run_from_commands_is_the_run_from_their_positions(tmp_path):
    """Same trajectory to 1e-12 as the bare UETT given the positions the channel computes."""
    model = asim.build_model(mixed(tmp_path))
    bare = asim.build_model("uett")
    initial = asim.InitialState(velocity_b=(6.0, 0.0, 0.0))
    u = np.array([0.1, 0.05, 0.0, 0.0, 3.0, 3.0])
    u_bare = np.array([0.0, 0.15 * SCALE, 0.0, -0.15 * SCALE, 3.0, 3.0])
    a = asim.simulate(model, 5.0, 0.02, initial=initial, inputs=u)
    b = asim.simulate(bare, 5.0, 0.02, initial=initial, inputs=u_bare)
    np.testing.assert_allclose(a.states, b.states, rtol=1e-12, atol=1e-12)


def test_trim_solves_for_the_trim_command(tmp_path):
    """Trim frees the pitch trim command (the name holds "trim"); times the scale it is the
    bare UETT's elevator, and the thrust is the same."""
    with_fcs = asim.trim(asim.build_model(mixed(tmp_path)), airspeed=7.0)
    bare = asim.trim(asim.build_model("uett"), airspeed=7.0)
    assert set(with_fcs.variables) >= {"pitch_trim_cmd", "thrust", "rudder"}
    assert with_fcs.variables["pitch_trim_cmd"] * SCALE == pytest.approx(
        bare.variables["elevator"], rel=1e-9
    )
    assert with_fcs.variables["thrust"] == pytest.approx(bare.variables["thrust"], rel=1e-9)


def test_a_kinematic_is_a_rate_limited_lag(tmp_path):
    """Detents 0, 0.5, 1 rad reached in 2 s each: 0.25 rad/s, a lag of time_constant."""
    spec = mixed(tmp_path, channels=("Pitch", "Swivel"), time_constant=0.1)
    commands = {**spec.flight_control.commands, "fcs/swivel-cmd-norm": "swivel_cmd"}
    positions = {**spec.flight_control.positions, "vector_engine": "fcs/swivel-pos-rad"}
    table = dataclasses.replace(spec.flight_control, commands=commands, positions=positions)
    spec = dataclasses.replace(spec, flight_control=table)
    with pytest.raises(SpecError, match=r"positions\.vector_engine: no force model reads it"):
        asim.build_model(spec)
    spec = dataclasses.replace(spec, thrusters=tuple(
        dataclasses.replace(t, vector_axis=(0.0, 1.0, 0.0)) if t.name == "port" else t
        for t in spec.thrusters))  # fmt: skip
    positions = {**spec.flight_control.positions, "vector_port": "fcs/swivel-pos-rad"}
    positions.pop("vector_engine")
    spec = dataclasses.replace(
        spec, flight_control=dataclasses.replace(spec.flight_control, positions=positions)
    )
    model = asim.build_model(spec)
    assert model.layout.names[13:] == ("actuator_vector_port",)
    x = asim.InitialState().to_state(model)
    u = np.zeros(model.n_inputs)
    u[model.input_names.index("swivel_cmd")] = 0.8  # 0.8 rad: far, so at the rate limit
    rate = derivatives(0.0, x, jnp.asarray(u), model, asim.Environment())[13]
    assert float(rate) == pytest.approx(0.25, rel=1e-12)
    x = x.at[13].set(0.79)  # 0.01 rad short: the lag, (0.8 - 0.79) / 0.1
    rate = derivatives(0.0, x, jnp.asarray(u), model, asim.Environment())[13]
    assert float(rate) == pytest.approx(0.1, rel=1e-9)
    u[model.input_names.index("swivel_cmd")] = 1.7  # beyond the last detent: held at 1 rad
    assert float(model.positions(jnp.asarray(u))[model.position_names.index("vector_port")]) == 1.0


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"commands": {"fcs/pitch-cmd-norm": "pitch_cmd"}},
         r"commands: the channels read \['fcs/pitch-trim-cmd-norm'\]"),
        ({"commands": {"fcs/pitch-cmd-norm": "a", "fcs/pitch-trim-cmd-norm": "b", "fcs/x": "c"}},
         r"commands: no channel reads \['fcs/x'\]"),
        ({"positions": {"surface_starboard": "fcs/nothing"}},
         r"positions\.surface_starboard: no component of the channels sets 'fcs/nothing'"),
        ({"commands": {"fcs/pitch-cmd-norm": "thrust_port", "fcs/pitch-trim-cmd-norm": "b"}},
         r"commands: \['thrust_port'\] are also force-model inputs"),
    ],
)  # fmt: skip
def test_bad_flight_control_tables_are_one_line(tmp_path, changes, message):
    with pytest.raises(SpecError, match=message) as info:
        asim.build_model(mixed(tmp_path, **changes))
    assert "\n" not in str(info.value)


def test_a_vehicle_file_names_its_channel_file(tmp_path):
    """``[flight_control]`` in a vehicle file: its channel file is confined to the file's
    folder like any other file it names."""
    (tmp_path / "mixing.xml").write_text(CHANNELS)
    text = asim.vehicle.dump_vehicle(mixed(tmp_path)).replace(str(tmp_path / "mixing.xml"),
                                                              "mixing.xml")  # fmt: skip
    (tmp_path / "v.toml").write_text(text)
    assert asim.build_model(str(tmp_path / "v.toml")).input_names[0] == "pitch_cmd"
    (tmp_path / "w.toml").write_text(text.replace('"mixing.xml"', '"../mixing.xml"'))
    with pytest.raises(asim.vehicle.VehicleFileError, match=r"flight_control.*channels\.#1\.file"):
        asim.build_model(str(tmp_path / "w.toml"))
