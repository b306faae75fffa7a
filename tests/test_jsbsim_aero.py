"""JSBSim aerodynamics (``model = "jsbsim"``): function trees, tables, the force model against
JSBSim's own FGAerodynamics on the bundled ZLT-NT, the vehicle file, and bad input.

Tolerances
----------
- Node values and tables against closed forms: 1e-12 relative (float64 rounding of a few
  operations; the closed forms are evaluated in numpy).
- Gradients against central finite differences of step 1e-6: 1e-6 relative (the truncation
  error of the difference, O(h^2 f''') ~ 1e-12, and its rounding, ~1e-16 / 1e-6 = 1e-10,
  relative to O(1) derivatives).
- ZLT-NT against JSBSim 1.3.3, 600 states: 1e-6 relative (issue [K]) with an absolute floor
  of 1e-6 N and 1e-6 N m. The floor: the channels are sums of terms up to ~1e7 N (N m), whose
  float64 rounding is ~1e7 * 1e-16 = 1e-9; a channel that cancels to zero (the side force at
  zero sideslip) has no relative error to speak of. Measured: at most 6.7e-11 relative
  (fbz; 9e-13, 5e-13, 3e-13 for fbx, fby, l and 9e-12, 4e-12 for m, n).
"""

from __future__ import annotations

import math
import os
import textwrap
from pathlib import Path

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest

from airshipsim.environment.atmosphere import Air
from airshipsim.environment.environment import Environment
from airshipsim.forces.aerodynamics.function_tree import (
    Operation,
    Property,
    Table,
    Table3,
    Value,
    evaluate,
    property_names,
)
from airshipsim.forces.aerodynamics.jsbsim_aero import (
    FT,
    LBF,
    PROPERTIES,
    PSF,
    SLUG,
    JSBSimAero,
    input_factor,
)
from airshipsim.forces.context import FlightState
from airshipsim.vehicle.jsbsim_aero_xml import parse_aerodynamics, parse_function
from airshipsim.vehicle.jsbsim_xml import JSBSimFileError, XMLNode, number, read_xml

jsbsim = pytest.importorskip("jsbsim")

ROOT = Path(jsbsim.get_default_root_dir())
ZLT = ROOT / "aircraft" / "ZLT-NT"
IN = 0.0254  # [m] per inch
REL, FLOOR = 1e-6, 1e-6  # module docstring


def _op(name: str, *args: float) -> Operation:
    return Operation(name, tuple(Value(a) for a in args))


# --- (a) nodes against hand-computed values -------------------------------------------

CASES = [
    ("sum", (1.5, -2.0, 4.0), 3.5),
    ("product", (1.5, -2.0, 4.0), -12.0),
    ("difference", (10.0, 2.0, 3.0), 5.0),
    ("avg", (1.0, 2.0, 6.0), 3.0),
    ("min", (3.0, -1.0, 2.0), -1.0),
    ("max", (3.0, -1.0, 2.0), 3.0),
    ("quotient", (3.0, 4.0), 0.75),
    ("quotient", (3.0, 0.0), math.inf),
    ("pow", (2.0, 0.5), math.sqrt(2.0)),
    ("pow", (-3.0, 2.0), 9.0),
    ("pow", (0.0, 0.5), 0.0),
    ("sqrt", (2.25,), 1.5),
    ("sqrt", (-1.0,), -math.inf),
    ("exp", (1.0,), math.e),
    ("ln", (math.e,), 1.0),
    ("ln", (0.0,), -math.inf),
    ("log10", (1000.0,), 3.0),
    ("log2", (8.0,), 3.0),
    ("abs", (-2.5,), 2.5),
    ("sign", (-0.1,), -1.0),
    ("sign", (0.0,), 1.0),
    ("toradians", (180.0,), math.pi),
    ("todegrees", (math.pi / 2,), 90.0),
    ("sin", (0.3,), math.sin(0.3)),
    ("cos", (0.3,), math.cos(0.3)),
    ("tan", (0.3,), math.tan(0.3)),
    ("asin", (0.5,), math.pi / 6),
    ("acos", (0.5,), math.pi / 3),
    ("acos", (1.0,), 0.0),
    ("atan", (1.0,), math.pi / 4),
    ("atan2", (1.0, -1.0), 3 * math.pi / 4),
    ("atan2", (0.0, 0.0), 0.0),
    ("floor", (-1.5,), -2.0),
    ("ceil", (-1.5,), -1.0),
    ("fmod", (7.5, 2.0), 1.5),
    ("mod", (-7.9, 2.0), -1.0),
    ("fraction", (-2.25,), -0.25),
    ("integer", (-2.75,), -2.0),
    ("lt", (1.0, 2.0), 1.0),
    ("lt", (2.0, 2.0), 0.0),
    ("le", (2.0, 2.0), 1.0),
    ("gt", (3.0, 2.0), 1.0),
    ("ge", (1.0, 2.0), 0.0),
    ("eq", (2.0, 2.0), 1.0),
    ("nq", (2.0, 2.0), 0.0),
    ("and", (1.0, 1.0, 0.0), 0.0),
    ("or", (0.0, 0.0, 1.0), 1.0),
    ("not", (0.0,), 1.0),
    ("ifthen", (1.0, 5.0, 7.0), 5.0),
    ("ifthen", (0.0, 5.0, 7.0), 7.0),
]


@pytest.mark.parametrize(("op", "args", "expected"), CASES)
def test_operation_values(op: str, args: tuple[float, ...], expected: float) -> None:
    got = float(evaluate(_op(op, *args), {}))
    assert got == pytest.approx(expected, rel=1e-12, abs=1e-15)


def test_value_and_property() -> None:
    node = Operation("product", (Value(2.0), Property("aero/qbar-psf")))
    assert float(evaluate(node, {"aero/qbar-psf": jnp.asarray(3.0)})) == 6.0
    assert property_names(node) == {"aero/qbar-psf"}


GRID = np.array([-10.0, 0.0, 5.0, 20.0])
DATA = np.array([1.0, -2.0, 4.0, 3.5])
COLS = np.array([-1.0, 0.5, 2.0])
DATA2 = np.array([[1.0, 2.0, 0.0], [3.0, -1.0, 5.0], [0.5, 0.25, 7.0], [2.0, 2.0, -3.0]])


@pytest.mark.parametrize("x", [-50.0, -10.0, -3.3, 0.0, 2.5, 12.0, 20.0, 70.0])
def test_table_1d_interpolates_and_clamps(x: float) -> None:
    table = Table(("a",), (jnp.asarray(GRID),), jnp.asarray(DATA))
    expected = np.interp(x, GRID, DATA)  # linear inside, the end values outside
    assert float(table({"a": jnp.asarray(x)})) == pytest.approx(expected, rel=1e-12)


def _bilinear(r: float, c: float) -> float:
    """Closed form: clamp both keys, then the bilinear interpolant of the enclosing cell."""
    r, c = np.clip(r, GRID[0], GRID[-1]), np.clip(c, COLS[0], COLS[-1])
    i = min(np.searchsorted(GRID, r, side="right") - 1, len(GRID) - 2)
    j = min(np.searchsorted(COLS, c, side="right") - 1, len(COLS) - 2)
    tr = (r - GRID[i]) / (GRID[i + 1] - GRID[i])
    tc = (c - COLS[j]) / (COLS[j + 1] - COLS[j])
    d = DATA2
    return float(
        (1 - tr) * (1 - tc) * d[i, j]
        + tr * (1 - tc) * d[i + 1, j]
        + (1 - tr) * tc * d[i, j + 1]
        + tr * tc * d[i + 1, j + 1]
    )


KEYS_2D = [(-30.0, -5.0), (-3.0, 0.0), (0.0, 0.5), (7.0, 1.9), (25.0, 9.0), (4.0, -9.0)]


@pytest.mark.parametrize(("r", "c"), KEYS_2D)
def test_table_2d_interpolates_and_clamps(r: float, c: float) -> None:
    table = Table(("r", "c"), (jnp.asarray(GRID), jnp.asarray(COLS)), jnp.asarray(DATA2))
    got = float(table({"r": jnp.asarray(r), "c": jnp.asarray(c)}))
    assert got == pytest.approx(_bilinear(r, c), rel=1e-12, abs=1e-15)


@pytest.mark.parametrize("k", [-5.0, 1.0, 1.75, 3.0, 8.0])
def test_table_3d_interpolates_between_subtables(k: float) -> None:
    grids = (jnp.asarray(GRID), jnp.asarray(COLS))
    sub = (
        Table(("r", "c"), grids, jnp.asarray(DATA2)),
        Table(("r", "c"), grids, jnp.asarray(2.0 * DATA2 + 1.0)),
    )
    table = Table3("k", jnp.asarray([1.0, 3.0]), sub)
    r, c = 3.0, 1.2
    t = np.clip((k - 1.0) / 2.0, 0.0, 1.0)
    v0 = _bilinear(r, c)
    expected = (1 - t) * v0 + t * (2.0 * v0 + 1.0)
    got = float(table({"r": jnp.asarray(r), "c": jnp.asarray(c), "k": jnp.asarray(k)}))
    assert got == pytest.approx(expected, rel=1e-12)


def _xml(tmp_path: Path, body: str, name: str = "aero.xml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(body).lstrip())
    return path


def test_parsed_3d_table_matches_the_layout(tmp_path: Path) -> None:
    path = _xml(
        tmp_path,
        """
        <function name="f">
          <table>
            <independentVar lookup="row">r</independentVar>
            <independentVar lookup="column">c</independentVar>
            <independentVar lookup="table">k</independentVar>
            <tableData breakPoint="0">
                  0.0  1.0
              0.0 1.0  2.0
              1.0 3.0  4.0
            </tableData>
            <tableData breakPoint="10">
                  0.0  1.0
              0.0 11.0 12.0
              1.0 13.0 14.0
            </tableData>
          </table>
        </function>
        """,
    )
    node = parse_function(read_xml(path))
    keys = {"r": jnp.asarray(0.5), "c": jnp.asarray(0.25), "k": jnp.asarray(2.5)}
    # bilinear in each sub-table: 2.25 and 12.25; a quarter of the way from one to the other
    assert float(node(keys)) == pytest.approx(2.25 + 0.25 * 10.0, rel=1e-12)


# --- (b) jit, vmap, grad -------------------------------------------------------------


def test_jit_vmap_and_grad_of_a_function_tree() -> None:
    table = Table(("a",), (jnp.asarray(GRID),), jnp.asarray(DATA))
    node = Operation(
        "product",
        (
            Operation("pow", (Property("a"), Value(2.0))),
            Operation("acos", (Operation("cos", (Property("b"),)),)),
            table,
        ),
    )

    def f(a: jax.Array, b: jax.Array) -> jax.Array:
        return evaluate(node, {"a": a, "b": b, "x": a})

    a = jnp.linspace(-15.0, 25.0, 9)
    b = jnp.full_like(a, 0.4)
    batch = jax.jit(jax.vmap(f))(a, b)
    one_by_one = np.array([float(f(x, y)) for x, y in zip(a, b, strict=True)])
    np.testing.assert_allclose(batch, one_by_one, rtol=1e-14)
    for x in (-7.0, 3.0, 11.0):
        g = jax.grad(f)(jnp.asarray(x), jnp.asarray(0.4))
        h = 1e-6
        fd = f(jnp.asarray(x + h), jnp.asarray(0.4)) - f(jnp.asarray(x - h), jnp.asarray(0.4))
        assert float(g) == pytest.approx(float(fd) / (2 * h), rel=1e-6)
    # at the singular points of acos(cos b) and pow(0, 0.5) the gradient is finite
    assert np.isfinite(float(jax.grad(f, argnums=1)(jnp.asarray(3.0), jnp.asarray(0.0))))
    root = Operation("pow", (Property("a"), Value(0.5)))
    assert float(jax.grad(lambda a: evaluate(root, {"a": a}))(jnp.asarray(0.0))) == 0.0


# --- (c) ZLT-NT against JSBSim ---------------------------------------------------------

_OUT_F = ("forces/fbx-aero-lbs", "forces/fby-aero-lbs", "forces/fbz-aero-lbs")
_OUT_M = ("moments/l-aero-lbsft", "moments/m-aero-lbsft", "moments/n-aero-lbsft")
_READ = (
    *_OUT_F, *_OUT_M, "fcs/elevator-pos-rad", "fcs/rudder-pos-rad", "aero/envelope/pressure-psf",
    "atmosphere/P-psf", "atmosphere/rho-slugs_ft3", "atmosphere/T-R", "atmosphere/a-fps",
    "inertia/cg-x-in", "inertia/cg-y-in", "inertia/cg-z-in", "metrics/aero-rp-x-in",
    "metrics/aero-rp-y-in", "metrics/aero-rp-z-in", "velocities/u-aero-fps",
    "velocities/v-aero-fps", "velocities/w-aero-fps", "velocities/p-aero-rad_sec",
    "velocities/q-aero-rad_sec", "velocities/r-aero-rad_sec",
)  # fmt: skip
N_STATES = 600
SURFACE_LIMIT = 0.3491  # [rad] the ZLT-NT FCS's elevator and rudder range (ZLT-NT.xml)


def _states(n: int) -> np.ndarray:
    """Columns u, v, w [m/s], p, q, r [rad/s], altitude [m], elevator, rudder command [-]:
    airspeed 0.3-40 m/s, alpha all round, beta +-86 deg, rates +-0.5 rad/s, 0-3000 m, surfaces
    over their whole range; plus the axis cases (alpha = beta = 0, pure sideslip, backwards)."""
    rng = np.random.default_rng(20240611)
    speed = rng.uniform(0.3, 40.0, n)
    alpha = rng.uniform(-np.pi, np.pi, n)
    beta = rng.uniform(-1.5, 1.5, n)
    special = [(8.0, 0.0, 0.0), (8.0, 0.0, 0.7), (8.0, np.pi, 0.0), (5.0, 0.0, np.pi / 2)]
    for k, (v, a, b) in enumerate(special):
        speed[k], alpha[k], beta[k] = v, a, b
    uvw = speed[:, None] * np.stack(
        [np.cos(alpha) * np.cos(beta), np.sin(beta), np.sin(alpha) * np.cos(beta)], axis=1
    )
    pqr = rng.uniform(-0.5, 0.5, (n, 3))
    pqr[:4] = 0.0
    altitude = rng.uniform(0.0, 3000.0, n)
    commands = rng.uniform(-1.0, 1.0, (n, 2))
    return np.column_stack([uvw, pqr, altitude, commands])


@pytest.fixture(scope="module")
def zlt_reference() -> tuple[np.ndarray, list[dict[str, float]], dict[str, float]]:
    """JSBSim's aerodynamic wrench of ZLT-NT at each state: ``run_ic`` runs every model once
    with the integration suspended (FGFDMExec::RunIC), so forces/... are those of that state.
    The surfaces are set through the FCS (its pure-gain trim channels), so they stick."""
    fdm = jsbsim.FGFDMExec(str(ROOT))
    fdm.set_debug_level(0)
    fdm.load_model("ZLT-NT")
    states = _states(N_STATES)
    rows = []
    for u, v, w, p, q, r, h, de, dr in states:
        for key, value in (
            ("ic/h-sl-ft", h / FT),
            ("ic/u-fps", u / FT),
            ("ic/v-fps", v / FT),
            ("ic/w-fps", w / FT),
            ("ic/p-rad_sec", p),
            ("ic/q-rad_sec", q),
            ("ic/r-rad_sec", r),
            ("fcs/pitch-trim-cmd-norm", de),
            ("fcs/yaw-trim-cmd-norm", dr),
        ):
            fdm[key] = value
        fdm.run_ic()
        rows.append({name: fdm[name] for name in _READ})
    metrics = {k: fdm[k] for k in ("metrics/Sw-sqft", "metrics/bw-ft", "metrics/cbarw-ft")}
    return states, rows, metrics


def _zlt_model(metrics: dict[str, float]) -> JSBSimAero:
    definition = parse_aerodynamics(ZLT / "ZLT-NT.xml")
    controls = {
        "fcs/elevator-pos-deg": 0,
        "fcs/rudder-pos-deg": 1,
        "buoyant_forces/gas-cell/pressure-psf": 2,
    }
    definition.check_properties(set(PROPERTIES) | set(controls))
    # JSBSim's own metrics: it converts 1000 m^2 with 10.76391045 ft^2/m^2, 3.0e-9 above
    # 1/0.3048^2, and the span and chord likewise (1.5e-9); the importer's are exact.
    return JSBSimAero(
        definition.steps(),
        definition.force_frame,
        definition.moment_frame,
        reference_area=metrics["metrics/Sw-sqft"] * FT**2,
        span=metrics["metrics/bw-ft"] * FT,
        chord=metrics["metrics/cbarw-ft"] * FT,
        r_aerorp=(0.0, 0.0, 0.0),
        controls=controls,
        constants=definition.declared,
    )


def _flight_state(nu: jax.Array, altitude: jax.Array, air: Air, u: jax.Array) -> FlightState:
    p_n = jnp.stack([jnp.zeros(()), jnp.zeros(()), -altitude])
    return FlightState(
        jnp.zeros(()), jnp.zeros(13), u, jnp.eye(3), nu, nu, air, jnp.asarray(9.80665),
        altitude, p_n, Environment(),
    )  # fmt: skip


def test_zlt_nt_aerodynamics_match_jsbsim(zlt_reference) -> None:
    states, rows, metrics = zlt_reference
    col = {k: np.array([row[k] for row in rows]) for k in _READ}
    # the state JSBSim flew is the state set, and the surfaces are where the FCS put them
    np.testing.assert_allclose(col["velocities/u-aero-fps"] * FT, states[:, 0], atol=1e-12)
    np.testing.assert_allclose(col["velocities/q-aero-rad_sec"], states[:, 4], atol=1e-12)
    np.testing.assert_allclose(col["fcs/elevator-pos-rad"], SURFACE_LIMIT * states[:, 7], 1e-12)
    np.testing.assert_allclose(col["fcs/rudder-pos-rad"], SURFACE_LIMIT * states[:, 8], 1e-12)
    # body origin at JSBSim's CG (FGMassBalance::StructuralToBody: x aft, z up in inches)
    r_rp = IN * np.stack(
        [
            col["inertia/cg-x-in"] - col["metrics/aero-rp-x-in"],
            col["metrics/aero-rp-y-in"] - col["inertia/cg-y-in"],
            col["inertia/cg-z-in"] - col["metrics/aero-rp-z-in"],
        ],
        axis=1,
    )
    air = Air(
        temperature=jnp.asarray(col["atmosphere/T-R"] / 1.8),
        pressure=jnp.asarray(col["atmosphere/P-psf"] * PSF),
        density=jnp.asarray(col["atmosphere/rho-slugs_ft3"] * SLUG / FT**3),
        speed_of_sound=jnp.asarray(col["atmosphere/a-fps"] * FT),
        viscosity=jnp.full(len(rows), 1.8e-5),
    )
    gas_pa = (col["aero/envelope/pressure-psf"] + col["atmosphere/P-psf"]) * PSF
    inputs = np.column_stack([col["fcs/elevator-pos-rad"], col["fcs/rudder-pos-rad"], gas_pa])
    model = _zlt_model(metrics)

    @jax.jit
    @jax.vmap
    def wrench(r, nu, h, air, u):
        moved = eqx.tree_at(lambda m: m.r_aerorp, model, r)
        return moved(_flight_state(nu, h, air, u))

    ours = np.asarray(
        wrench(
            r_rp, jnp.asarray(states[:, :6]), jnp.asarray(states[:, 6]), air, jnp.asarray(inputs)
        )
    )
    ref = np.column_stack([col[k] * LBF for k in _OUT_F] + [col[k] * LBF * FT for k in _OUT_M])
    error = np.abs(ours - ref)
    assert np.all(error <= REL * np.abs(ref) + FLOOR), np.max(error / np.abs(ref), axis=0)
    assert np.max(np.abs(ref)) > 1e6  # the comparison is not one of zeros


# --- the vehicle file ----------------------------------------------------------------

VEHICLE = """
name = "zlt_aero"
[mass_properties]
mass = 8000.0
cg = [35.0, 0.0, 4.0]
inertia = [[1e6, 0, 0], [0, 5e6, 0], [0, 0, 5e6]]
[body]
origin = "cg"
[[aerodynamics]]
model = "jsbsim"
file = "aero.xml"
reference_area = 1000.0
span = 14.1
chord = 75.0
aerorp = [34.3, 0.0, 0.0]
[aerodynamics.controls]
"fcs/elevator-pos-deg" = "elevator"
"fcs/rudder-pos-deg" = "rudder"
[aerodynamics.constants]
"buoyant_forces/gas-cell/pressure-psf" = 2130.0
"""


def test_vehicle_file_builds_the_model(tmp_path: Path) -> None:
    from airshipsim.build.model import build_model
    from airshipsim.vehicle.io import dump_vehicle, load_vehicle, load_vehicle_text

    (tmp_path / "aero.xml").write_text((ZLT / "Systems" / "datcom_aero.xml").read_text())
    path = tmp_path / "zlt.toml"
    path.write_text(VEHICLE)
    spec = load_vehicle(path)
    assert load_vehicle_text(dump_vehicle(spec), folder=tmp_path) == spec
    model = build_model(spec)
    assert model.input_names[:2] == ("elevator", "rudder")
    built = next(f for f in model.forces if isinstance(f, JSBSimAero))
    direct = JSBSimAero(
        parse_aerodynamics(tmp_path / "aero.xml").steps(), "wind", "body", 1000.0, 14.1, 75.0,
        r_aerorp=(-0.7, 0.0, -4.0),  # datum [34.3, 0, 0] - CG [35, 0, 4], FRD datum axes
        controls={"fcs/elevator-pos-deg": 0, "fcs/rudder-pos-deg": 1},
        constants={"buoyant_forces/gas-cell/pressure-psf": 2130.0},
    )  # fmt: skip
    air = Environment().atmosphere(jnp.asarray(500.0))
    s = _flight_state(
        jnp.array([12.0, 1.0, 2.0, 0.1, -0.05, 0.02]),
        jnp.asarray(500.0),
        air,
        jnp.array([0.1, -0.2]),
    )
    np.testing.assert_allclose(built(s), direct(s), rtol=1e-14)
    assert input_factor("fcs/elevator-pos-deg") == pytest.approx(180.0 / math.pi)


def test_vehicle_file_refuses_an_unknown_property(tmp_path: Path) -> None:
    from airshipsim.build.model import build_model
    from airshipsim.vehicle.io import load_vehicle

    (tmp_path / "aero.xml").write_text((ZLT / "Systems" / "datcom_aero.xml").read_text())
    path = tmp_path / "zlt.toml"
    path.write_text(VEHICLE.split("[aerodynamics.constants]")[0])
    with pytest.raises(ValueError) as info:
        build_model(load_vehicle(path))
    message = str(info.value)
    assert "\n" not in message
    assert "aero.xml:72: <property>" in message
    assert "buoyant_forces/gas-cell/pressure-psf" in message


# --- (d) bad input: one line naming the file, the element and the line -------------------


def _refused(path: Path, line: int, tag: str, words: str) -> None:
    with pytest.raises(JSBSimFileError) as info:
        definition = parse_aerodynamics(path)
        definition.check_properties(PROPERTIES)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{path}:{line}: <{tag}>:"), message
    assert words in message


def test_malformed_xml(tmp_path: Path) -> None:
    _refused(
        _xml(tmp_path, "<aerodynamics>\n<axis name='DRAG'>\n</aerodynamics>\n"),
        3,
        "xml",
        "not well-formed",
    )


def _table_case(table: str) -> str:
    """A DRAG function holding one table: the table's first line is line 5 of the file."""
    return (
        '<aerodynamics>\n <axis name="DRAG">\n  <function name="d">\n   <table>\n'
        + textwrap.dedent(table).strip("\n")
        + "\n   </table>\n  </function>\n </axis>\n</aerodynamics>\n"
    )


BAD = {
    "unknown element": (
        """
        <aerodynamics>
          <axis name="DRAG">
            <function name="d">
              <product><value>1</value><hypot><value>2</value></hypot></product>
            </function>
          </axis>
        </aerodynamics>
        """, 4, "hypot", "unsupported element",
    ),
    "unknown property": (
        """
        <aerodynamics>
          <axis name="LIFT">
            <function name="l">
              <product>
                <property>aero/qbar-psf</property>
                <property>fcs/flap-pos-deg</property>
              </product>
            </function>
          </axis>
        </aerodynamics>
        """, 6, "property", "fcs/flap-pos-deg",
    ),
    "unsorted rows": (
        _table_case(
        """
                <independentVar>aero/alpha-deg</independentVar>
                <tableData>
                  0.0 1.0
                  5.0 2.0
                  4.0 3.0
                </tableData>
        """), 9, "tableData", "strictly increasing",
    ),
    "unsorted columns": (
        _table_case(
        """
                <independentVar lookup="row">aero/alpha-deg</independentVar>
                <independentVar lookup="column">aero/beta-deg</independentVar>
                <tableData>
                      0.0  2.0  1.0
                  0.0 1.0  2.0  3.0
                  5.0 2.0  3.0  4.0
                </tableData>
        """), 8, "tableData", "column breakpoints",
    ),
    "row size": (
        _table_case(
        """
                <independentVar lookup="row">aero/alpha-deg</independentVar>
                <independentVar lookup="column">aero/beta-deg</independentVar>
                <tableData>
                      0.0  1.0
                  0.0 1.0  2.0
                  5.0 2.0
                </tableData>
        """), 10, "tableData", "got 2 numbers",
    ),
    "unsorted breakpoints": (
        _table_case(
        """
                <independentVar lookup="row">aero/alpha-deg</independentVar>
                <independentVar lookup="column">aero/beta-deg</independentVar>
                <independentVar lookup="table">velocities/mach</independentVar>
                <tableData breakPoint="0.5">
                      0.0  1.0
                  0.0 1.0  2.0
                  5.0 2.0  3.0
                </tableData>
                <tableData breakPoint="0.2">
                      0.0  1.0
                  0.0 1.0  2.0
                  5.0 2.0  3.0
                </tableData>
        """), 13, "tableData", "table breakpoints",
    ),
    "unknown axis": (
        """
        <aerodynamics>
          <axis name="THRUST"/>
        </aerodynamics>
        """, 2, "axis", "unknown axis",
    ),
    "wrong arity": (
        """
        <aerodynamics>
          <axis name="DRAG">
            <function name="d">
              <quotient><value>1</value></quotient>
            </function>
          </axis>
        </aerodynamics>
        """, 4, "quotient", "takes 2 arguments",
    ),
    "read before evaluated": (
        """
        <aerodynamics>
          <function name="aero/a"><property>aero/b</property></function>
          <function name="aero/b"><property>aero/qbar-psf</property></function>
        </aerodynamics>
        """, 2, "property", "previous step",
    ),
    "missing include": (
        """
        <aerodynamics file="Systems/nowhere"/>
        """, 1, "aerodynamics", "does not exist",
    ),
}  # fmt: skip


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_aerodynamics_are_refused(tmp_path: Path, case: str) -> None:
    body, line, tag, words = BAD[case]
    _refused(_xml(tmp_path, body), line, tag, words)


def test_unknown_unit_is_refused(tmp_path: Path) -> None:
    path = _xml(tmp_path, '<metrics>\n  <wingarea unit="ACRE"> 1.0 </wingarea>\n</metrics>\n')
    element: XMLNode = read_xml(path).require("wingarea")
    with pytest.raises(JSBSimFileError) as info:
        number(element, "area", "FT2")
    assert str(info.value).startswith(f"{path}:2: <wingarea>: unknown unit 'ACRE'")


FCS = ("fcs/elevator-pos-deg", "fcs/rudder-pos-deg")


def test_bundled_airships_parse_or_name_what_they_need() -> None:
    """Every function of the three bundled airships is imported; what a file reads from
    outside its aerodynamics (the gas cell, the parachute area) is named with its line."""
    for path in (
        ZLT / "Systems" / "gerris_aero.xml",
        ROOT / "aircraft" / "Submarine_Scout" / "Systems" / "gerris_aero.xml",
    ):
        definition = parse_aerodynamics(path)
        assert definition.force_frame == "wind" and len(definition.functions) > 20
        definition.check_properties(
            {*PROPERTIES, "aero/constants/volume-ft3_2_3", *FCS, "aero/constants/volume-ft3"}
        )
    balloon = parse_aerodynamics(ROOT / "aircraft" / "weather-balloon" / "weather-balloon.xml")
    with pytest.raises(JSBSimFileError, match=r"weather-balloon.xml:239: <property>: .*volume"):
        balloon.check_properties(PROPERTIES)
    assert os.path.basename(balloon.file) == "weather-balloon.xml"
