"""Stage 2: triangulating the augmented remainder regions (paper Section 4)."""

from .assemble import assemble, triangulate_region

__all__ = ["assemble", "triangulate_region"]
