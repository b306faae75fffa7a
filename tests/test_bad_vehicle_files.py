"""Bad vehicle files end in one ``VehicleFileError`` line naming the file and the table (what
``airshipsim check`` prints, exit 2), never a traceback, an unbounded size or a model with
``inf`` in it; files a vehicle names stay inside its folder and no message echoes their
contents. The seeded fuzzer (tests/fuzz_vehicles.py) checks the same over thousands of
mutations."""

from __future__ import annotations

import copy
import tomllib
from importlib import resources

import pytest
import tomli_w

import airshipsim as asim
from airshipsim.apps.gui.forms import FormError, load_spec, vehicle_text
from fuzz_vehicles import FULL_COUNT, GOOD, run


def preset(name):
    return tomllib.loads((resources.files("airshipsim") / "presets" / f"{name}.toml").read_text())


def check(tmp_path, data, name="vehicle.toml"):
    path = tmp_path / name
    path.write_text(tomli_w.dumps(data) if isinstance(data, dict) else data, encoding="utf-8")
    return asim.check_vehicle(path)


def refused(tmp_path, data, *fragments):
    """The check fails with one line that names the file and each fragment."""
    with pytest.raises(asim.VehicleFileError) as info:
        check(tmp_path, data)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(str(tmp_path / "vehicle.toml")), message
    for fragment in fragments:
        assert fragment in message, message
    return message


def edited(name, edit):
    data = copy.deepcopy(preset(name))
    edit(data)
    return data


def _table_file(path):
    def edit(d):
        d["aerodynamics"] = [
            *d.get("aerodynamics", []),
            {
                "model": "table",
                "parameters": {"file": path, "reference_area": 1.0, "reference_length": 1.0},
            },
        ]

    return edit


@pytest.mark.parametrize("path", ["/etc/passwd", "../outside/secret.csv", "/proc/self/environ"])
def test_a_vehicle_cannot_read_files_outside_its_folder(tmp_path, path):
    (tmp_path / "outside").mkdir()
    (tmp_path / "outside" / "secret.csv").write_text("top secret,line\n")
    folder = tmp_path / "vehicle"
    folder.mkdir()
    message = refused(folder, edited("micro_sphere", _table_file(path)), "[aerodynamics", "outside")
    assert "root:" not in message and "top secret" not in message


def test_a_table_in_the_vehicle_folder_is_read_and_its_contents_are_not_echoed(tmp_path):
    (tmp_path / "aero.csv").write_text("secret words,more\n1,2\n")
    message = refused(tmp_path, edited("micro_sphere", _table_file("aero.csv")), "alpha_deg")
    assert "secret words" not in message


def test_a_gui_vehicle_names_no_file_and_the_preset_field_takes_only_presets(tmp_path):
    text = tomli_w.dumps(edited("micro_sphere", _table_file("aero.csv")))
    with pytest.raises(FormError, match="cannot name other files"):
        load_spec(text, source="upload.toml")
    with pytest.raises(FormError, match="no preset"):
        vehicle_text("/etc/passwd", None, None)


CASES = [
    ("source text", "micro_sphere", lambda d: d.update(source="paper X"), ["[source]"]),
    ("source array", "micro_sphere", lambda d: d.update(source=[1, 2]), ["[source]"]),
    ("name table", "micro_sphere", lambda d: d.update(name={"a": 1}), ["[vehicle] name"]),
    (
        "model array",
        "micro_sphere",
        lambda d: d["aerodynamics"][0].update(model=["a"]),
        ["[aerodynamics] model"],
    ),
    (
        "two thrusters of one name",
        "micro_sphere",
        lambda d: d["thrusters"].append(copy.deepcopy(d["thrusters"][0])),
        ["[thrusters] name", "thruster_left"],
    ),
    (
        "two rotors of one name",
        "mc500",
        lambda d: d["rotors"].append(copy.deepcopy(d["rotors"][0])),
        ["[rotors] name", "rotor_front"],
    ),
    ("huge gondola", "mc500", lambda d: d["gondola"].update(length=1e300), ["[gondola] length"]),
    (
        "huge envelope",
        "uett",
        lambda d: d["envelope"].update(radius=1e300),
        ["[envelope] radius"],
    ),
    (
        "tiny envelope",
        "uett",
        lambda d: d["envelope"].update(radius=1e-300),
        ["[envelope] radius"],
    ),
    ("gas above the atmosphere", "mc500", lambda d: d["gas"].update(altitude=1e6), ["86000"]),
    (
        "ten million strips",
        "uett",
        lambda d: d["aerodynamics"][0].update(n_strips=10_000_000),
        ["n_strips", "2000"],
    ),
    ("100000 fins", "uett", lambda d: d["fins"].update(count=100_000), ["[fins] count"]),
    (
        "numeric strings",
        "spheroid",
        lambda d: d["masses"][1].update(position=["0.0", "0.0", "1.6"]),
        ["position", "'0.0'"],
    ),
    (
        "booleans for a size",
        "mc500",
        lambda d: d["envelope"].update(semi_axes=[True, True, True]),
        ["semi_axes", "True"],
    ),
    ("boolean spin", "mc500", lambda d: d["rotors"][0].update(spin=True), ["spin"]),
    (
        "negative drag",
        "micro_sphere",
        lambda d: d["aerodynamics"][0]["parameters"].update(drag_coefficient=-0.5),
        ["drag_coefficient", ">= 0"],
    ),
    (
        "cg far away",
        "uett",
        lambda d: d["mass_properties"].update(cg=[1e300, 0.0, 0.976]),
        ["[mass_properties] cg"],
    ),
    ("tiny fin", "uett", lambda d: d["fins"].update(root_chord=1e-300), ["[fins] root_chord"]),
    (
        "huge thrust direction",
        "uett",
        lambda d: d["thrusters"][0].update(direction=[1e300, 0.0, 0.0]),
        ["direction"],
    ),
    ("superheat", "mc500", lambda d: d["gas"].update(superheat=-400.0), ["[gas] superheat"]),
]


@pytest.mark.parametrize(("label", "name", "edit", "fragments"), CASES, ids=[c[0] for c in CASES])
def test_each_cause_the_users_met_is_one_line_naming_file_and_table(
    tmp_path, label, name, edit, fragments
):
    refused(tmp_path, edited(name, edit), *fragments)


def test_a_byte_order_mark_is_allowed(tmp_path):
    text = "\ufeff" + tomli_w.dumps(preset("spheroid"))
    model = check(tmp_path, text)
    assert float(model.mass) == pytest.approx(float(asim.build_model("spheroid").mass), rel=1e-15)


def test_a_non_finite_matrix_or_derivative_is_named(micro_sphere_model):
    """check_model_finite names a NaN in M_inv, and finds a NaN force through the
    derivative probe (a drag coefficient set to NaN behind the file's checks gives a NaN
    drag at 1 m/s forward)."""
    import equinox as eqx
    import jax.numpy as jnp

    from airshipsim.build.check import check_model_finite

    model = micro_sphere_model
    check_model_finite(model)
    bad = eqx.tree_at(lambda m: m.M_inv, model, model.M_inv.at[0, 0].set(jnp.nan))
    with pytest.raises(asim.SpecError, match="inverse of M_RB"):
        check_model_finite(bad)
    index = next(i for i, f in enumerate(model.forces) if hasattr(f, "drag_coefficient"))
    bad = eqx.tree_at(lambda m: m.forces[index].drag_coefficient, model, jnp.asarray(jnp.nan))
    with pytest.raises(asim.SpecError, match=r"the state derivative d\w+/dt is not finite"):
        check_model_finite(bad)


FUZZ_SAMPLE = 300  # of the FULL_COUNT files `make fuzz` checks


def test_fuzzed_vehicle_files_are_refused_cleanly_or_give_finite_models(tmp_path):
    """The first FUZZ_SAMPLE of the seeded fuzz set: every file is accepted (finite model)
    or refused with one line naming file and table; none leaks, hangs or crashes, and each
    nonsense mutation is refused."""
    assert FUZZ_SAMPLE < FULL_COUNT
    results = run(FUZZ_SAMPLE, tmp_path, limit_s=60.0)  # the watchdog only stops a hang
    bad = [f"{o}: {c.mutation}: {m}" for c, o, m in results if o not in GOOD]
    assert not bad, bad
    refusals = [m for _, o, m in results if o == "refused"]
    assert all("[" in m for m in refusals), [m for m in refusals if "[" not in m]
    outcomes = {o for _, o, _ in results}
    assert outcomes == {"accepted", "refused"}
