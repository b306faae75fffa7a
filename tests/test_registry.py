"""Every aerodynamic model name of the vehicle file has exactly one builder, and back.

What each builder makes is checked by the tests of its model (test_aero_simple, test_nesc,
test_hull_fin, test_aero_polynomial, test_presets).
"""

from airshipsim.build.aerodynamics import AERODYNAMIC_BUILDERS
from airshipsim.vehicle.spec import AERODYNAMIC_MODELS


def test_every_aerodynamic_model_name_has_a_table_class_and_a_builder():
    assert set(AERODYNAMIC_BUILDERS) == set(AERODYNAMIC_MODELS)
