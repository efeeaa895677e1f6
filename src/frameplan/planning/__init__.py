"""See README.md in this directory for the convention of this layer."""
