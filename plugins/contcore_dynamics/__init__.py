"""contcore_dynamics: time integration, Poincare sections, spectra, Lyapunov exponents,
attractor bifurcation diagrams, shooting, and batch execution."""
