"""Flight models: a JSBSim aircraft with the water's loads as external reactions."""
