"""Geometry layer: poses and quaternions, triangle meshes, curvature, geodesics, distortions."""
