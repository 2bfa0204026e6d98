"""rotormj: rotor vibration analysis on flexible support structures."""

__version__ = "0.1.0"
