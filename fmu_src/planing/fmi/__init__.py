"""FMI 2.0 co-simulation slaves (pythonfmu) over the physics core, and their build step."""
