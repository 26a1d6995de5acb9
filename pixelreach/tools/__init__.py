"""Tools over finished runs and sweeps: study tables and figures, README pictures, benchmarks."""
