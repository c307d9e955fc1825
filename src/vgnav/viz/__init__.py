"""Plots. matplotlib is imported inside the functions, so the math imports fast and runs headless."""

from vgnav.viz.servo_plots import plot_free_camera_run

__all__ = ["plot_free_camera_run"]
