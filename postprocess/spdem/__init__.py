"""spdem."""
