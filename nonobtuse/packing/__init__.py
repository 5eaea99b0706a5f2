"""Stage 1: disk packing (paper Section 3)."""

from .pack import Packing, RemainderRegion, pack

__all__ = ["Packing", "RemainderRegion", "pack"]
