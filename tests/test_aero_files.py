"""Every aerodynamic model is selectable in the vehicle file, alone or combined (issue [C])."""

import numpy as np
import pytest

import airshipsim as asim
from test_vehicle_parts import SPHERE_000

SPHERE_AERO = (
    SPHERE_000
    + """
[added_mass]
method = "ellipsoid"
[[aerodynamics]]
model = "sphere"
parameters = { drag_coefficient = 0.125, yaw_damping_coefficient = 0.023 }
"""
)


@pytest.mark.slow
def test_sphere_model_from_the_file_decelerates_as_the_analytic_solution():
    # (m + A) x'' = -k x'^2, k = 1/2 rho Vol^(2/3) C_D: x(t) = ((m + A)/k) ln(1 + k v0 t/(m + A))
    model = asim.build_model(asim.load_vehicle_text(SPHERE_AERO))
    rho = 1.225
    env = asim.Environment(
        atmosphere=asim.ConstantDensityAtmosphere(rho), gravity=asim.ConstantGravity(0.0)
    )
    v0 = 0.774
    traj = asim.simulate(
        model, 5.0, 0.01, initial=asim.InitialState(velocity_b=[v0, 0, 0]), env=env
    )
    m_eff = float(model.mass + model.M_A[0, 0])
    k = 0.5 * rho * float(model.volume) ** (2 / 3) * 0.125
    x = m_eff / k * np.log1p(k * v0 * traj.time / m_eff)
    # RK4 at dt = 0.01 s on a smooth decay: 1e-8 relative.
    np.testing.assert_allclose(traj["north"], x, rtol=1e-8, atol=1e-12)
    assert "aero_sphere_X" in traj.names


@pytest.mark.slow
def test_models_combine_and_controls_are_inputs(tmp_path):
    csv = tmp_path / "aero.csv"
    rows = ["alpha_deg,beta_deg,CX,CY,CZ,Cl,Cm,Cn"]
    for a in (-10.0, 0.0, 10.0):
        for b in (-10.0, 0.0, 10.0):
            rows.append(f"{a},{b},-0.02,{-0.01 * b},{-0.01 * a},0,0,0")
    csv.write_text("\n".join(rows) + "\n")
    text = (
        SPHERE_AERO
        + f"""
[[aerodynamics]]
model = "derivatives"
controls = true
[aerodynamics.parameters]
reference_area = 0.6
span = 0.97
chord = 0.97
coefficients = {{ C_m_q = -1.0, C_m_de = -0.3 }}
[[aerodynamics]]
model = "table"
parameters = {{ file = "{csv}", reference_area = 0.6, reference_length = 0.97 }}
"""
    )
    model = asim.build_model(asim.load_vehicle_text(text, folder=tmp_path))
    assert model.input_names == ("elevator", "rudder", "aileron")
    assert [f.name for f in model.forces] == ["aero_sphere", "aero_derivatives", "aero_table"]
    x = asim.InitialState(velocity_b=[1.0, 0.0, 0.1]).to_state(model)
    tau = asim.wrenches(0.0, x, np.array([0.1, 0.0, 0.0]), model, asim.Environment())
    assert float(tau["aero_derivatives"][4]) < 0.0  # positive elevator: nose down (C_m_de < 0)
    # The table's CZ = -0.01 alpha_deg: Z < 0 at positive alpha (w > 0), > 0 at negative.
    assert float(tau["aero_table"][2]) < 0.0
    x_up = asim.InitialState(velocity_b=[1.0, 0.0, -0.1]).to_state(model)
    assert (
        float(asim.wrenches(0.0, x_up, np.zeros(3), model, asim.Environment())["aero_table"][2]) > 0
    )


def test_bad_aerodynamics_parameters_name_the_table_and_key():
    bad = SPHERE_AERO.replace("drag_coefficient = 0.125", "drag_coefficient = 0.125, colour = 1")
    with pytest.raises(asim.SpecError, match=r"\[aerodynamics\] parameters: sphere: .*colour"):
        asim.build_model(asim.load_vehicle_text(bad))
    with pytest.raises(asim.VehicleFileError, match=r"\[aerodynamics\] model: must be one of"):
        asim.load_vehicle_text(SPHERE_AERO.replace('model = "sphere"', 'model = "magic"'))
