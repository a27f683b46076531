"""contcore_ep: equilibria of vector fields and their bifurcations."""
