"""Vehicles described by their parts: envelope shapes, gas, fins, gondola, ballast, and the
mass properties, buoyancy and errors that follow (issue [B])."""

import numpy as np
import pytest

import airshipsim as asim
from airshipsim.vehicle import parallel_axis, rigid_body_properties
from airshipsim.vehicle.envelope import gas_density
from airshipsim.vehicle.mass import parts

UETT = """
name = "UETT hull"
[body]
origin = "centre_of_volume"
[envelope]
shape = "double_ellipsoid"
fore_length = 3.9
aft_length = 5.1
radius = 1.1
nose = [0.0, 0.0, 0.0]
fabric_areal_density = 0.12
[gas]
species = "helium"
[gondola]
shape = "box"
length = 1.0
width = 0.5
height = 0.4
position = [-4.0, 0.0, 1.3]
mass = 8.0
[fins]
root_chord = 1.2
tip_chord = 0.6
span = 0.9
sweep_deg = 30.0
root_le_station = 7.4
areal_density = 0.6
[[thrusters]]
name = "port"
position = [-4.35, -0.8, 1.2]
mass = 1.5
[[thrusters]]
name = "starboard"
position = [-4.35, 0.8, 1.2]
mass = 1.5
[ballast]
position = [-4.35, 0.0, 1.4]
neutral_altitude = 67.0
"""


def test_double_ellipsoid_envelope_places_the_centre_of_volume():
    # docs/papers 002.2: V = (2/3) pi b^2 (a1 + a2) = 22.808 m^3, CV 4.350 m aft of the nose.
    spec = asim.load_vehicle_text(UETT)
    env = spec.envelope
    assert env.displaced_volume == pytest.approx(2 / 3 * np.pi * 1.1**2 * 9.0, rel=1e-12)
    assert env.displaced_volume == pytest.approx(22.808, abs=5e-4)
    np.testing.assert_allclose(env.centre_of_volume, [-4.35, 0.0, 0.0], atol=5e-4)
    model = asim.build_model(spec)
    np.testing.assert_allclose(model.r_b, 0.0, atol=1e-12)
    assert float(model.volume) == pytest.approx(env.displaced_volume, rel=1e-15)


def test_neutral_ballast_makes_weight_equal_buoyancy_at_its_altitude():
    model = asim.build_model(asim.load_vehicle_text(UETT))
    # Heaviness W - B vanishes at 67 m (US 1976 density 1.21714 kg/m^3) to round-off ...
    assert float(asim.heaviness(model, 67.0)) == pytest.approx(0.0, abs=1e-9)
    # ... is positive above (thinner air) and negative below.
    assert float(asim.heaviness(model, 500.0)) > 0 > float(asim.heaviness(model, 0.0))
    rho0, rho67 = (float(asim.isa(h).density) for h in (0.0, 67.0))
    expected = (rho67 - rho0) * float(model.volume) * 9.80665
    assert float(asim.heaviness(model, 0.0)) == pytest.approx(expected, rel=1e-12)


def test_envelope_too_small_for_neutral_buoyancy_says_by_how_much():
    heavy = UETT.replace("mass = 8.0", "mass = 30.0")
    with pytest.raises(asim.VehicleFileError) as info:
        asim.load_vehicle_text(heavy, source="uett.toml")
    message = str(info.value)
    assert message.startswith("uett.toml: [ballast] neutral_altitude: the envelope is too small")
    assert "kg too heavy" in message


def test_mass_properties_are_the_sum_of_the_parts():
    spec = asim.load_vehicle_text(UETT)
    items = parts(spec)
    names = {p.name for p in items}
    assert {"lifting gas", "envelope fabric", "gondola", "ballast", "thruster port"} <= names
    assert sum(n.startswith("fin ") for n in names) == 4
    mass, cg, inertia = rigid_body_properties(spec)
    assert mass == pytest.approx(sum(p.mass for p in items), rel=1e-15)
    # Hand assembly with the parallel-axis theorem about the CG.
    by_hand = sum(parallel_axis(p.inertia, p.mass, p.position - cg) for p in items)
    np.testing.assert_allclose(inertia, by_hand, rtol=1e-13)
    # Fabric shell: areal density times the hull's surface area.
    fabric = next(p for p in items if p.name == "envelope fabric")
    assert fabric.mass == pytest.approx(0.12 * spec.envelope.hull.surface_area, rel=1e-14)
    # Lateral symmetry: no y offset, no xy or yz products.
    assert cg[1] == pytest.approx(0.0, abs=1e-12)
    assert abs(inertia[0, 1]) < 1e-10 and abs(inertia[1, 2]) < 1e-10


def test_helium_from_its_fill_condition_is_an_ideal_gas():
    # NIST: helium at 0 degC and 101325 Pa has 0.1786 kg/m^3 (ideal gas 0.17850, Z ~ 1.0005).
    assert gas_density("helium", 101325.0, 273.15) == pytest.approx(0.1786, rel=1e-3)
    assert gas_density("hydrogen", 101325.0, 273.15) == pytest.approx(0.08988, rel=1e-3)
    # US 1976 sea level, 288.15 K: rho_He / rho_air = M_He / M_air exactly for ideal gases.
    gas = asim.vehicle.Gas(species="helium")
    assert gas.density() == pytest.approx(1.225 * 4.002602 / 28.9644, rel=2e-5)
    # Superpressure raises, superheat lowers the density in proportion (p / T).
    warm = asim.vehicle.Gas(species="helium", superpressure=500.0, superheat=10.0)
    assert warm.density() == pytest.approx(
        gas.density() * (101825.0 / 101325.0) * (288.15 / 298.15), rel=1e-12
    )
    impure = asim.vehicle.Gas(species="helium", purity=0.95)
    assert impure.density() == pytest.approx(0.95 * gas.density() + 0.05 * 1.225, rel=2e-5)


SPHERE_000 = """
name = "seed 000 micro-airship"
[body]
origin = "centre_of_volume"
[envelope]
shape = "sphere"
diameter = 0.965447154
gas_density = 0.18
[[masses]]
name = "structure and gondola"
mass = 0.1
position = [0.0, 0.0, 0.0]
inertia = [[0.00932088, 0.0, 0.0], [0.0, 0.00932088, 0.0], [0.0, 0.0, 0.00932088]]
"""


def test_seed_000_sphere_mass_volume_and_inertia():
    # docs/papers 000.2: b = 38 in = (38/12)/3.28 m, Vol 0.47118 m^3, m = 0.18 Vol + 0.1
    # = 0.18481 kg, I = (2/5) m (b/2)^2 = 0.017226 kg m^2 (the paper prints 0.4712, 0.1848,
    # 0.0172). The 0.1 kg of structure is spread as a uniform sphere, as the paper assumes.
    model = asim.build_model(asim.load_vehicle_text(SPHERE_000))
    assert float(model.volume) == pytest.approx(0.47118, abs=5e-6)
    assert float(model.mass) == pytest.approx(0.18481, abs=5e-6)
    assert float(model.M_RB[5, 5]) == pytest.approx(0.017226, rel=1e-4)


@pytest.mark.parametrize(
    ("old", "new", "expected"),
    [
        ("span = 0.9", "span = -0.9", "[fins] span: must be > 0"),
        (
            "root_le_station = 7.4",
            "root_le_station = 8.5",
            "[fins] root_le_station: the root chord [8.5, 9.7] m must lie on the hull",
        ),
        (
            'shape = "double_ellipsoid"\nfore_length = 3.9\naft_length = 5.1\nradius = 1.1',
            'shape = "prolate_spheroid"\nlength = 2.0\ndiameter = 2.5',
            "[envelope] diameter: a prolate spheroid needs diameter <= length",
        ),
        ("radius = 1.1", "radius = -1.1", "[envelope] radius: must be > 0"),
        (
            "fore_length = 3.9",
            "fore_length = 3.9\nvolume = 22.0",
            "[envelope] volume: is computed from the shape",
        ),
        (
            "fore_length = 3.9",
            "fore_length = 3.9\ndiameter = 2.0",
            "[envelope] diameter: is not a parameter of shape 'double_ellipsoid'",
        ),
        ('species = "helium"', 'species = "neon"', "[gas] species: must be one of"),
        ('shape = "box"', 'shape = "sphere"', "[gondola] shape: must be one of"),
    ],
)
def test_impossible_geometry_names_the_key(old, new, expected):
    assert old in UETT
    with pytest.raises(asim.VehicleFileError) as info:
        asim.load_vehicle_text(UETT.replace(old, new, 1), source="uett.toml")
    assert str(info.value).startswith(f"uett.toml: {expected}"), str(info.value)


def test_shaped_vehicle_round_trips_through_toml():
    spec = asim.load_vehicle_text(UETT)
    assert asim.load_vehicle_text(asim.dump_vehicle(spec)) == spec


def _with_added_mass(text, table):
    return text + "\n[added_mass]\n" + table + "\n"


def test_ellipsoid_method_reproduces_the_explicit_spheroid_preset():
    # The preset's matrix is Lamb's fineness-4 factors times rho V and rho I_air at 1.225
    # kg/m^3, printed to 7 digits. US 1976 at 0 m gives 1.2249991 kg/m^3 (R = R*/M0), so
    # the geometric method agrees to 1e-6 relative.
    preset = asim.build_model("spheroid")
    text = asim.dump_vehicle(asim.load_vehicle("spheroid"))
    text = text.replace(
        "volume = 32.724923\n", 'shape = "prolate_spheroid"\nlength = 10.0\ndiameter = 2.5\n'
    ).replace("centre = [\n    0.0,\n    0.0,\n    0.0,\n]\n", "")
    text = text.replace('method = "explicit"', 'method = "ellipsoid"')
    text = text[: text.index("matrix = [")] if "matrix = [" in text else text
    spec = asim.load_vehicle_text(text)
    model = asim.build_model(spec)
    np.testing.assert_allclose(model.M_A, preset.M_A, rtol=1e-6, atol=1e-6)
    # Strip theory with Lamb's correction gives the same matrix for a bare spheroid.
    strip = asim.load_vehicle_text(text.replace('method = "ellipsoid"', 'method = "strip_theory"'))
    np.testing.assert_allclose(asim.build_model(strip).M_A, model.M_A, rtol=1e-9, atol=1e-9)


def test_sphere_added_mass_is_half_the_displaced_air():
    # Potential flow: 0.5 rho V for a sphere (Lamb 1932 §92); seed 000's "0.30 kg" is
    # (8/3)(b/2)^3, a volume without rho (docs/papers 000.4, docs/added_mass.md).
    model = asim.build_model(
        asim.load_vehicle_text(_with_added_mass(SPHERE_000, 'method = "ellipsoid"'))
    )
    expected = 0.5 * float(asim.isa(0.0).density) * float(model.volume)
    np.testing.assert_allclose(np.diag(model.M_A)[:3], expected, rtol=1e-12)
    assert expected == pytest.approx(0.2886, abs=5e-5)
    np.testing.assert_allclose(np.diag(model.M_A)[3:], 0.0, atol=1e-15)


def test_strip_theory_with_fins_couples_sway_and_yaw_about_the_centre():
    spec = asim.load_vehicle_text(
        _with_added_mass(UETT, 'method = "strip_theory"\nreference_altitude = 67.0')
    )
    M = np.asarray(asim.build_model(spec).M_A)
    np.testing.assert_allclose(M, M.T, atol=1e-12)
    # Fins aft of the centre of volume: the increments sit at x < 0, so M26 = +int m' x < 0
    # and M35 = -int m' x > 0 (seed 003: m_F35 = -m_F26).
    assert M[1, 5] < 0 < M[2, 4]
    assert M[1, 5] == pytest.approx(-M[2, 4], rel=1e-12)
    assert M[3, 3] > 0  # roll added inertia from the fins only
    bare = asim.load_vehicle_text(
        _with_added_mass(
            UETT.replace(UETT[UETT.index("[fins]") : UETT.index("[[thrusters]]")], ""),
            'method = "strip_theory"\nreference_altitude = 67.0',
        )
    )
    M_bare = np.asarray(asim.build_model(bare).M_A)
    assert M[1, 1] > M_bare[1, 1] and M_bare[3, 3] == 0.0


def test_geometric_methods_check_the_shape():
    with pytest.raises(
        asim.VehicleFileError, match=r"\[added_mass\] method: 'ellipsoid' needs an ellipsoidal"
    ):
        asim.load_vehicle_text(_with_added_mass(UETT, 'method = "ellipsoid"'))
    with pytest.raises(
        asim.VehicleFileError, match=r"\[added_mass\] matrix: is required for method 'explicit'"
    ):
        asim.load_vehicle_text(_with_added_mass(UETT, 'method = "explicit"'))


from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@pytest.mark.slow
@given(
    fore=st.floats(1.0, 6.0),
    aft=st.floats(1.0, 8.0),
    radius=st.floats(0.3, 1.5),
    chord=st.floats(0.2, 1.0),
    span=st.floats(0.1, 1.0),
    gondola_z=st.floats(0.0, 2.0),
    cg_x=st.floats(-1.0, 1.0),
    origin=st.sampled_from(["centre_of_volume", "cg", "nose"]),
)
def test_every_mass_matrix_built_from_a_file_is_symmetric_positive_definite(
    fore, aft, radius, chord, span, gondola_z, cg_x, origin
):
    length = fore + aft
    text = f"""
name = "random"
[body]
origin = "{origin}"
[envelope]
shape = "double_ellipsoid"
fore_length = {fore}
aft_length = {aft}
radius = {radius}
fabric_areal_density = 0.1
[gas]
species = "helium"
[fins]
root_chord = {chord}
tip_chord = {0.5 * chord}
span = {span}
root_le_station = {length - chord}
areal_density = 0.5
[gondola]
length = 0.5
width = 0.3
height = 0.3
position = [{cg_x}, 0.0, {radius + gondola_z}]
mass = 1.0
[added_mass]
method = "strip_theory"
n_slices = 60
"""
    model = asim.build_model(asim.load_vehicle_text(text))
    M = np.asarray(model.mass_matrix)
    np.testing.assert_allclose(M, M.T, atol=1e-10 * np.abs(M).max())
    assert np.linalg.eigvalsh(M)[0] > 0.0
    assert np.linalg.eigvalsh(np.asarray(model.M_A))[0] > -1e-10 * np.abs(M).max()
