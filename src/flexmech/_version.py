"""The version of flexmech, in one place (read by pyproject.toml and stored in datasets)."""

__version__ = "0.1.0"
