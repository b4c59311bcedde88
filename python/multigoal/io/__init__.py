"""File formats: maps, goals."""
