"""herbertc: compiler and simulator for Connell's colony architecture."""
__version__ = "0.1.0"
