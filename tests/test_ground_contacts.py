"""Ground contacts (``[[ground_contacts]]``, ``forces/ground.py``): the force law in closed
form, a vehicle settling and sliding on the ground, and the ZLT-NT's landing gear imported
from JSBSim against JSBSim's strut force.

Independent answers: Hooke's law with a linear damper and Coulomb's friction written out by
hand; the static equilibrium ``k d = W - B`` of a heavy vehicle on one contact; the
deceleration ``mu F_n / (m + m_A,xx)`` of one sliding on it; JSBSim 1.3.3's
``gear/unit[i]/compression-ft`` and ``forces/fbz-gear-lbs`` after ``run_ic`` (its friction at
``run_ic`` is its own static-friction constraint, not compared). Tolerances are stated where
they are used.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import jax.numpy as jnp
import numpy as np
import pytest

import airshipsim as asim
from airshipsim.environment.atmosphere import isa
from airshipsim.forces.aerostatics import heaviness
from airshipsim.forces.context import FlightState
from airshipsim.forces.ground import GroundContacts
from airshipsim.frames import euler_to_dcm
from airshipsim.vehicle import load_vehicle
from airshipsim.vehicle.ground_spec import Ground, GroundContact
from airshipsim.vehicle.validation import SpecError

FT, IN, LBF = 0.3048, 0.0254, 0.45359237 * 9.80665


def state(p_n, euler=(0.0, 0.0, 0.0), nu=(0.0,) * 6):
    R_nb = euler_to_dcm(*euler)
    nu = jnp.asarray(nu, dtype=float)
    air = isa(0.0)
    return FlightState(jnp.zeros(()), jnp.zeros(13), jnp.zeros(0), R_nb, nu, nu, air,
                       jnp.asarray(9.80665), jnp.asarray(0.0), jnp.asarray(p_n, dtype=float),
                       asim.Environment())  # fmt: skip


def test_the_force_law_in_closed_form():
    """A point 0.1 m into the ground, compressing at 0.2 m/s and sliding at (0.6, 0.8) m/s:
    F_n = k d + c d_dot; friction mu_roll along the (level) body x, mu_side across, each
    times F_n and its share of the slip; the moment is r x F. 1e-12 relative."""
    ground = GroundContacts(r=[[1.0, 0.5, 2.0]], k=1000.0, c=50.0, mu_roll=0.1, mu_side=0.4)
    s = state(p_n=(0.0, 0.0, -1.9), nu=(0.6, 0.8, 0.2, 0.0, 0.0, 0.0))  # point at depth 0.1
    F = np.asarray(ground.point_forces(s))[0]
    f_n = 1000.0 * 0.1 + 50.0 * 0.2
    np.testing.assert_allclose(F, [-0.1 * f_n * 0.6, -0.4 * f_n * 0.8, -f_n], rtol=1e-12)
    wrench = np.asarray(ground(s))
    np.testing.assert_allclose(wrench[3:], np.cross([1.0, 0.5, 2.0], F), rtol=1e-12)
    # pulling out faster than the spring pushes: no force (never pulls); above ground: none
    s = state(p_n=(0.0, 0.0, -1.9), nu=(0.0, 0.0, -3.0, 0.0, 0.0, 0.0))
    assert np.all(np.asarray(ground(s)) == 0.0)
    assert np.all(np.asarray(ground(state(p_n=(0.0, 0.0, -2.1)))) == 0.0)


def test_friction_turns_with_the_heading():
    """The rolling direction is the body x axis on the ground: yawed 90 deg, a slip to the
    north is across the wheel (mu_side); below v_eps friction is viscous."""
    ground = GroundContacts(r=[[0.0, 0.0, 0.0]], k=1000.0, c=0.0, mu_roll=0.1, mu_side=0.4)
    s = state(p_n=(0.0, 0.0, 0.1), euler=(0.0, 0.0, np.pi / 2), nu=(0.0, -1.0, 0.0, 0, 0, 0))
    F = np.asarray(ground.point_forces(s))[0]  # body v = -1 at psi = 90 deg: moving north
    np.testing.assert_allclose(F, [-0.4 * 100.0, 0.0, -100.0], rtol=1e-12, atol=1e-12)
    slow = state(p_n=(0.0, 0.0, 0.1), nu=(1e-4, 0.0, 0.0, 0, 0, 0))
    F = np.asarray(ground.point_forces(slow))[0]
    assert F[0] == pytest.approx(-0.1 * 100.0 * 1e-4 / 1e-3, rel=1e-12)


def heavy_spheroid(extra_mass=10.0, friction=0.3):
    """The spheroid preset 10 kg heavy, on one contact 1.4 m below its centre."""
    spec = load_vehicle("spheroid")
    masses = (*spec.masses, dataclasses.replace(spec.masses[-1], name="load", mass=extra_mass))
    contact = GroundContact(name="skid", position=(0.0, 0.0, 1.4), spring=2000.0, damping=300.0,
                            friction=friction)  # fmt: skip
    return dataclasses.replace(spec, masses=masses, ground_contacts=(contact,),
                               ground=Ground(altitude=0.0))  # fmt: skip


def test_a_heavy_vehicle_settles_at_its_static_deflection():
    """Dropped from 2 cm above the ground it comes to rest at k d = W - B (the heaviness at
    the ground), within 1e-4 m after 20 s (the damped oscillation has decayed by e^-40)."""
    spec = heavy_spheroid()
    model = asim.build_model(spec)
    env = asim.Environment()
    heaviness = 10.0 * 9.80665  # the preset is neutrally buoyant at sea level
    start = asim.InitialState(position_n=(0.0, 0.0, -1.42))
    traj = asim.simulate(model, 20.0, 0.002, initial=start, env=env)
    d = 1.4 - traj["altitude"][-1]  # the skid 1.4 m below the origin, the ground at 0
    assert d == pytest.approx(heaviness / 2000.0, abs=1e-4)


def test_a_sliding_vehicle_stops_at_the_coulomb_rate():
    """The spheroid, 10 kg heavy, without aerodynamics or added mass, its origin at its CG
    and its skid there (no moment about the CG): pushed to 0.5 m/s it slows at
    ``mu (W - B) / m`` and stops, started at its static deflection. 1e-6 relative while it
    slides (the regularization acts only below 1e-3 m/s)."""
    spec = heavy_spheroid()
    cg = asim.vehicle.rigid_body_properties(spec)[1]
    skid = dataclasses.replace(spec.ground_contacts[0], position=tuple(cg))
    spec = dataclasses.replace(spec, ground_contacts=(skid,), aerodynamics=(), added_mass=None,
                               body=dataclasses.replace(spec.body, origin="cg"))  # fmt: skip
    model = asim.build_model(spec)
    rest = 0.0  # the static deflection [m], k d = W - B at the depth d (a fixed point)
    for _ in range(3):
        f_n = float(heaviness(model, -(rest + float(model.r_b[2]))))
        rest = f_n / 2000.0
    assert f_n == pytest.approx(10.0 * 9.80665, rel=1e-3)  # the preset: 10 kg heavy
    start = asim.InitialState(position_n=(0.0, 0.0, rest), velocity_b=(0.5, 0.0, 0.0))
    traj = asim.simulate(model, 1.2, 0.001, initial=start)
    rate = 0.3 * f_n / float(model.mass)
    u, t = np.asarray(traj["u"]), np.asarray(traj.time)
    sliding = (t > 0.1) & (u > 0.05)
    slope = np.polyfit(t[sliding], u[sliding], 1)[0]
    assert -slope == pytest.approx(rate, rel=1e-6)
    assert abs(u[-1]) < 1e-3  # stopped (0.5 / rate = 0.82 s)


def test_bad_contacts_are_one_line():
    for bad, says in (
        ({"spring": 0.0}, "spring: must be > 0"),
        ({"friction": -0.1}, "friction: must be >= 0"),
        ({"position": (0.0, 0.0)}, "position"),
    ):
        with pytest.raises(SpecError, match=says):
            GroundContact(**{"name": "x", "position": (0.0, 0.0, 0.0), "spring": 1.0, **bad})
    with pytest.raises(SpecError, match="slip_speed: must be > 0"):
        Ground(slip_speed=0.0)


def test_the_zlt_nt_landing_gear_is_jsbsim_s():
    """The ZLT-NT's car gear pressed into the ground at three depths: the imported spring
    gives JSBSim's strut force (1e-6: JSBSim turns 50,000 N/m into 3426.0900 lbf/ft, a
    factor 5.1e-7 below the exact 1/14.5939029, measured here), and the depth from the
    imported geometry at JSBSim's state is JSBSim's compression to 3e-5 m: JSBSim measures it
    above its round WGS-84 ground, which falls away by x^2 / 2R = (14.6 m)^2 / (2 x 6.37e6
    m) = 1.7e-5 m at the gear, 14.6 m ahead of the CG (measured: 1.68e-5 m)."""
    jsbsim = pytest.importorskip("jsbsim")
    from airshipsim.io.jsbsim import JSBSimFileError, import_tables, load_aircraft

    root = Path(jsbsim.get_default_root_dir())
    with pytest.raises(JSBSimFileError) as info:
        import_tables("ZLT-NT")
    skip = eval(str(info.value).split("pass skip=")[1].split(" (CLI")[0])
    given = {"buoyant_forces/gas-cell/pressure-psf": 2116.0,
             "aero/constants/added-mass/tweak-factor": 1.0}  # fmt: skip
    model = asim.build_model(load_aircraft("ZLT-NT", skip=skip, given=given))
    (ground,) = [f for f in model.forces if isinstance(f, GroundContacts)]
    fdm = jsbsim.FGFDMExec(str(root))
    fdm.set_debug_level(0)
    fdm.load_model("ZLT-NT")
    fdm.load_ic("reset00", True)
    for height in (20.1, 19.8, 19.5):
        fdm["ic/h-agl-ft"], fdm["ic/u-fps"], fdm["ic/w-fps"] = height, 0.0, 0.0
        fdm.run_ic()
        compression = fdm["gear/unit[0]/compression-ft"] * FT
        assert compression > 0.0 and fdm["gear/unit[1]/WOW"] == 0.0
        assert -fdm["forces/fbz-gear-lbs"] * LBF == pytest.approx(5e4 * compression, rel=1e-6)
        # JSBSim's altitude is that of its CG (its ballonets' air moves it off the imported one)
        cg = IN * np.array(
            [-fdm["inertia/cg-x-in"], fdm["inertia/cg-y-in"], -fdm["inertia/cg-z-in"]]
        )
        r_cg = cg - np.asarray(model.origin_datum)
        s = state(p_n=(0.0, 0.0, -fdm["position/h-agl-ft"] * FT - r_cg[2]))  # level
        forces = np.asarray(ground.point_forces(s))
        assert -forces[0, 2] / 5e4 == pytest.approx(compression, abs=3e-5)
        assert np.all(forces[1:] == 0.0)  # the rear gear and the structure points are clear
