import numpy as np


def test_forced_response_table_matches_direct_solves_on_the_beam_window():
    from contcore_ssm import reduce
    from contcore_beam import beam
    from contcore_recipes.amplitudes import forced_response_table

    rom = reduce(beam(), master=(0, 1), order=3, resonance=(1, 2))
    omegas = np.linspace(39.2, 39.7, 401)
    table = forced_response_table(rom, omegas)
    for k in (0, 57, 200, 399):
        direct = rom.forced_response_coefficient(omegas[k])
        np.testing.assert_allclose(table[k], direct, rtol=0, atol=1e-9 * np.max(np.abs(direct)))
