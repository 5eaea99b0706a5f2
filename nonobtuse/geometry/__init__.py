"""Geometry kernel: pure functions on float64 arrays (paper Sections 3-4).

``constructions`` computes coordinates (tangent disks, tangency points, radical
centres), each polished to full double precision; ``exact`` decides signs
exactly (filtered arithmetic) for the certificate.
"""
