"""calforge's figures (matplotlib), one module per figure family; common.py
holds the shared settings and helpers. Used by scripts/report.py."""
