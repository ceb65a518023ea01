"""mkdocs hooks (placeholder)."""
