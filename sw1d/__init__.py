"""sw1d package."""
