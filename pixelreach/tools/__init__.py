"""What users run over finished runs and sweeps: study tables and figures, the reproduction,
benchmarks, and the data of results tables (table_data). The generators of this repository's
pages are not here: they live in docsgen/, beside docs/, and are not installed."""
