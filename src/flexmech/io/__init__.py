"""Labelled datasets and files: the variable registry, case datasets, storage, provenance."""
