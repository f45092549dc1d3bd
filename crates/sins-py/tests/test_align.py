"""sinsrot.align: the core's alignment entry point, as sinsrot align gives it."""

import math

import pytest

import sinsrot


def test_align_gives_the_history_and_the_final_values():
    s = sinsrot.Scenario.shipped("static")
    df = sinsrot.align(s, **{"imu.preset": "navigation", "alignment.table": "still"})
    # 300 s at 1 Hz.
    assert len(df) == 300
    assert df["t_s"].iloc[-1] == pytest.approx(300.0)
    assert set(df["stage"]) == {"coarse", "fine"}
    a = df.attrs
    for key in (
        "phi_arcsec",
        "body_phi_arcsec",
        "sigma_arcsec",
        "closed_form_arcsec",
        "gyro_bias_estimate_dph",
        "accel_bias_estimate_ug",
    ):
        assert key in a, key
    # The last row is the final state; the still table has a closed form.
    assert df["phi_u_arcsec"].iloc[-1] == pytest.approx(a["phi_arcsec"][2], abs=1e-9)
    assert a["closed_form_arcsec"] is not None
    # The coarse stage has no filter sigma.
    assert math.isnan(df["sigma_u_arcsec"].iloc[0])


def test_a_bad_alignment_key_names_it():
    s = sinsrot.Scenario.shipped("static")
    with pytest.raises(sinsrot.ScenarioError) as e:
        sinsrot.align(s, **{"alignment.duration_s": 30})
    assert e.value.key == "alignment.duration_s"
