"""Independent numpy test oracles for the project's FMUs (written from MODEL.md only)."""
