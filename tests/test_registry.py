"""Every aerodynamic model name of the vehicle file has exactly one builder, and back."""

import pytest

from airshipsim.build.aerodynamics import AERODYNAMIC_BUILDERS
from airshipsim.vehicle.spec import AERODYNAMIC_MODELS


def test_every_aerodynamic_model_name_has_a_table_class_and_a_builder():
    assert set(AERODYNAMIC_BUILDERS) == set(AERODYNAMIC_MODELS)


@pytest.mark.slow
def test_each_preset_builds_through_the_registry():
    """The presets build through three of the builders (``constant_drag``, ``coefficients``,
    ``derivatives`` and ``table`` are built in tests/test_aero_simple.py and test_nesc.py)."""
    import airshipsim as asim

    seen = set()
    for name in asim.preset_names():
        spec = asim.load_vehicle(name)
        seen |= {table.model for table in spec.aerodynamics}
        model = asim.build_model(spec)
        assert model.n_inputs == len(model.input_names)
    assert seen >= {"polynomial", "hull_fin", "sphere"}
