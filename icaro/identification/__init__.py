"""Identification of I.Ca.Ro.'s inertial parameters from measured motor forces."""
