"""Plots and animations. matplotlib is imported inside the functions, so the math imports fast and runs
headless."""

from vgnav.viz.landmark_plots import plot_gateways, plot_landmark
from vgnav.viz.nav_plots import animate_navigation, plot_navigation
from vgnav.viz.place_plots import plot_place_graph, plot_places
from vgnav.viz.run_plots import plot_door_run, plot_landmarks, plot_wall_run, plot_wall_runs
from vgnav.viz.servo_plots import plot_free_camera_run

__all__ = ["animate_navigation", "plot_navigation", "plot_gateways", "plot_landmark", "plot_place_graph", "plot_places", "plot_door_run",
           "plot_landmarks", "plot_wall_run", "plot_wall_runs", "plot_free_camera_run"]
