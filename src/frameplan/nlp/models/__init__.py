"""Data only: trained models shipped with frameplan."""
