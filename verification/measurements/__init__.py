"""Measurements the code and docs/bodies.md cite that are not sections of the page: each
prints its table.

    python -m verification.measurements.far_wake_velocity [--quick]
    python -m verification.measurements.panel_convergence
    python -m verification.measurements.pair_sum_timing [N]
    python -m verification.measurements.pse_image_limit [--quick]
"""
