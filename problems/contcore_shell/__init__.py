"""contcore_shell: the finite-element shallow shell of the paper (Sect. 5)."""
