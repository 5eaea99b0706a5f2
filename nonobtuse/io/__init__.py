"""File formats: reading regions (GeoJSON, WKT, Triangle .poly, CG:SHOP 2025, JSON rings).

Readers import their heavy dependencies inside the functions that need them.
"""

from nonobtuse.io.readers import read_region, read_regions

__all__ = ["read_region", "read_regions"]
