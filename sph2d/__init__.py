"""sph2d package."""
