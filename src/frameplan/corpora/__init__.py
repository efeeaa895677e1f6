"""Data only: annotated corpora shipped with frameplan (read with importlib.resources)."""
