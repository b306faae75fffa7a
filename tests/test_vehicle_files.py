"""Vehicle files: round trip, mass properties, and one clear message per mistake that names
the file, the table and the key (docs/vehicles.md, docs/architecture.md)."""

import dataclasses

import numpy as np
import pytest

import airshipsim as asim
from airshipsim.vehicle import rigid_body_properties

GOOD = """
name = "two masses"
[body]
origin = "cg"
[[masses]]
name = "hull"
mass = 4.0
position = [0.0, 0.0, 0.0]
inertia = [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]]
[[masses]]
name = "ballast"
mass = 1.0
position = [1.0, 0.0, 0.5]
"""


def test_preset_round_trips_through_toml(tmp_path):
    spec = asim.load_vehicle("spheroid")
    assert asim.load_vehicle_text(asim.dump_vehicle(spec)) == spec
    path = asim.save_vehicle(spec, tmp_path / "copy.toml")
    assert asim.load_vehicle(path) == spec
    assert "spheroid" in asim.preset_names()


def test_mass_properties_by_parallel_axis():
    # Hand computation: CG at (0.2, 0, 0.1); each part's offset from it adds m (|d|^2 I - d d^T).
    spec = asim.load_vehicle_text(GOOD)
    mass, cg, inertia = rigid_body_properties(spec)
    assert mass == 5.0
    np.testing.assert_allclose(cg, [0.2, 0.0, 0.1], atol=1e-15)
    d_hull, d_ballast = np.array([-0.2, 0, -0.1]), np.array([0.8, 0, 0.4])
    expected = np.diag([1.0, 2.0, 2.0])
    for m, d in ((4.0, d_hull), (1.0, d_ballast)):
        expected = expected + m * (d @ d * np.eye(3) - np.outer(d, d))
    np.testing.assert_allclose(inertia, expected, atol=1e-14)
    assert inertia[0, 2] == pytest.approx(-(4 * 0.02 + 1 * 0.32))  # -sum m x z
    model = asim.build_model(spec)
    np.testing.assert_allclose(model.r_g, 0.0, atol=1e-15)
    np.testing.assert_allclose(model.M_RB[3:, 3:], inertia, atol=1e-14)


def test_gas_mass_is_part_of_the_vehicle_and_buoyancy_acts_at_the_centre():
    spec = asim.load_vehicle("spheroid")
    model = asim.build_model(spec)
    gas = spec.envelope.gas_density * spec.envelope.volume
    parts = sum(m.mass for m in spec.masses)
    assert float(model.mass) == pytest.approx(parts + gas, rel=1e-15)
    # Designed neutral at sea level: m = rho V to the 6 digits of the file.
    assert float(model.mass) == pytest.approx(1.225 * spec.envelope.volume, rel=1e-6)


def _error(text):
    with pytest.raises(asim.VehicleFileError) as info:
        asim.load_vehicle_text(text, source="bad.toml")
    return str(info.value)


@pytest.mark.parametrize(
    ("edit", "expected"),
    [
        (
            ("mass = 1.0\nposition", "mass = 1.0\ncolour = 'red'\nposition"),
            "bad.toml: [masses.ballast] colour: unknown key",
        ),
        (("mass = 1.0", "mass = -1.0"), "bad.toml: [masses.ballast] mass: must be > 0"),
        (
            (
                "inertia = [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]]",
                "inertia = [[1.0, 0.0, 0.0], [0.0, -2.0, 0.0], [0.0, 0.0, 2.0]]",
            ),
            "bad.toml: [masses.hull] inertia: inertia tensor must be positive definite",
        ),
        (
            (
                "inertia = [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]]",
                "inertia = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 5.0]]",
            ),
            "bad.toml: [masses.hull] inertia: principal moments violate the triangle inequality",
        ),
        (
            ("position = [1.0, 0.0, 0.5]", "position = [1.0, 0.5]"),
            "bad.toml: [masses.ballast] position: must have shape 3-vector",
        ),
        (('origin = "cg"', 'origin = "middle"'), "bad.toml: [body] origin: must be one of"),
        (
            ('origin = "cg"', 'origin = "centre_of_volume"'),
            "bad.toml: [body] origin: 'centre_of_volume' needs an [envelope]",
        ),
        (
            ('name = "hull"\nmass = 4.0\n', 'name = "hull"\n'),
            "bad.toml: [masses.hull] mass: required key is missing",
        ),
        (('[body]\norigin = "cg"', '[bodyy]\norigin = "cg"'), "bad.toml: [bodyy]: unknown table"),
        (
            ('name = "two masses"', 'name = "two masses"\n[envelope]\nvolume = 3.0'),
            "bad.toml: [envelope] gas_mass: give gas_mass [kg], gas_density [kg/m^3] or a [gas]",
        ),
    ],
)
def test_bad_files_fail_with_one_clear_message(edit, expected):
    old, new = edit
    assert old in GOOD
    message = _error(GOOD.replace(old, new, 1))
    assert message.startswith(expected), message
    assert "\n" not in message


def test_a_part_mass_under_mass_properties_is_refused():
    """[mass_properties] replaces the sum of the parts: a 2 kg payload beside it used to load
    and change nothing (the GUI even offered it for editing)."""
    text = (asim.vehicle.io.resources.files("airshipsim") / "presets" / "uett.toml").read_text()
    extra = '\n[[masses]]\nname = "payload"\nmass = 2.0\nposition = [0.0, 0.0, 0.5]\n'
    with pytest.raises(asim.VehicleFileError, match=r"\[masses.payload\] mass: 2 kg is ignored"):
        asim.load_vehicle_text(text + extra, source="uett+payload.toml")


@pytest.mark.parametrize(
    "extra, expected",
    [
        ('[envelope]\nvolume = 3.0\ngas_mass = 0.5\nfabric_areal_density = 0.2\n',
         "[envelope] fabric_areal_density: needs a shape"),
        ('[[aerodynamics]]\nmodel = "sphere"\ncontrols = true\n',
         "[aerodynamics] controls: model 'sphere' reads no control inputs"),
        ('[added_mass]\nmethod = "ellipsoid"\nn_slices = 100\n',
         "[added_mass] n_slices: is not used by method 'ellipsoid'"),
        ('[added_mass]\nmethod = "ellipsoid"\npoint = [0.0, 0.0, 0.0]\n',
         "[added_mass] point: is not used by method 'ellipsoid'"),
    ],
)  # fmt: skip
def test_keys_the_model_would_not_read_are_refused(extra, expected):
    """Each of these loaded and changed nothing in the built model (found by building every
    preset with each number moved); now the key is named."""
    message = _error(GOOD + extra)
    assert expected in message, message


def test_fin_added_mass_efficiency_needs_strip_theory():
    text = (asim.vehicle.io.resources.files("airshipsim") / "presets" / "uett.toml").read_text()
    edited = text.replace(
        "control_surface_fraction = 0.3",
        "control_surface_fraction = 0.3\nadded_mass_efficiency = 0.8",
        1,
    )
    with pytest.raises(asim.VehicleFileError, match="added_mass_efficiency: is used by"):
        asim.load_vehicle_text(edited, source="uett.toml")


def test_missing_table_and_syntax_errors_name_the_file(tmp_path):
    assert _error('name = "x"').startswith("bad.toml: [masses]: no mass")
    assert _error("name = ").startswith("bad.toml: not valid TOML")
    with pytest.raises(asim.VehicleFileError, match="nope.toml: cannot read: No such file"):
        asim.load_vehicle(tmp_path / "nope.toml")
    with pytest.raises(asim.VehicleFileError, match="no such file and no bundled preset"):
        asim.load_vehicle("zeppelin-nt-42")
    path = tmp_path / "neg.toml"
    path.write_text(GOOD.replace("mass = 1.0", "mass = -1.0"))
    with pytest.raises(asim.VehicleFileError, match=r"neg\.toml: \[masses\.ballast\] mass"):
        asim.load_vehicle(path)


def test_added_mass_must_be_symmetric_psd_and_total_mass_matrix_pd():
    spec = asim.load_vehicle("spheroid")
    bad = np.array(spec.added_mass.matrix)
    bad[0, 1] = 1.0
    with pytest.raises(asim.SpecError, match=r"\[added_mass\] matrix: .*symmetric"):
        dataclasses.replace(spec.added_mass, matrix=bad.tolist())
    neg = np.array(spec.added_mass.matrix)
    neg[1, 1] = -1.0
    with pytest.raises(asim.SpecError, match="positive semi-definite"):
        dataclasses.replace(spec.added_mass, matrix=neg.tolist())


def test_vehicle_without_envelope_is_valid_and_has_no_buoyancy():
    model = asim.build_model(asim.load_vehicle_text(GOOD))
    assert float(model.volume) == 0.0
    np.testing.assert_allclose(model.M_A, 0.0)


def test_the_documented_example_with_every_table_is_a_real_vehicle():
    """docs/vehicles.md includes examples/vehicles/every_table.toml: it loads and builds,
    with every part the listing shows (fins, gondola, thruster, rotor, ballast, strip-theory
    added mass, four aerodynamic models, surfaces)."""
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "examples" / "vehicles" / "every_table.toml"
    assert (
        f'--8<-- "examples/vehicles/{path.name}"'
        in (path.parents[2] / "docs" / "vehicles.md").read_text()
    )
    model = asim.check_vehicle(path)
    spec = asim.load_vehicle(path)
    assert spec.fins is not None and spec.gondola is not None and spec.ballast is not None
    assert len(spec.thrusters) == 1 and len(spec.rotors) == 1 and len(spec.aerodynamics) == 3
    assert spec.added_mass.method == "strip_theory" and spec.control_surfaces is not None
    assert {"aero_hull", "aero_sphere", "thruster_port", "rotor_front"} <= {
        f.name for f in model.forces
    }
