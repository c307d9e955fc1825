"""The primitive processes of the task language (MODEL.md 7), run by :mod:`vgnav.language.runtime`."""

from vgnav.processes.looking import Features, LandmarkGeometry, LookingParams, Search, ServoC, Track, features_of

__all__ = ["Features", "LandmarkGeometry", "LookingParams", "Search", "ServoC", "Track", "features_of"]
