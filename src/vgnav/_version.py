"""The package's version, in one place (``pyproject.toml`` reads it; saved place graphs record it)."""

__version__ = "0.1.0"
