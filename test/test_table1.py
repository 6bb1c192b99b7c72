"""Table I in simulation: the drive options change the drive, bad values are refused."""

from adaptive_gripper.experiments import table1
import pytest


def simulated_rows(text: str) -> dict:
    """Return the printed simulated times, {scheme: [T1, T2, C, P]} (None: failed)."""
    rows = {}
    for line in text.splitlines():
        if line.startswith('simulation, '):
            words = line.split()
            rows[words[1]] = [None if value == 'failed' else float(value)
                              for value in words[2:6]]
    return rows


def test_a_slower_drive_locates_later_and_names_what_it_does_not_locate(capsys):
    # At 6 V P with joint B locked reaches S and tips off it each time (docs/sim/adaptive.md,
    # "A slower drive"): the table says so, and exits 1.
    status = table1.main(['--close-voltage', '6'])
    printed = capsys.readouterr().out
    assert printed.startswith('drive: 6 V closing, gear ratio 750')
    slow = simulated_rows(printed)
    failed = [(part, scheme) for scheme in table1.SCHEMES
              for part, value in zip(table1.PARTS, slow[scheme]) if value is None]
    assert status == (1 if failed else 0) and len(failed) <= 2, failed
    assert all(f'{part} {scheme}:' in printed for part, scheme in failed)
    runs = table1.run_table()
    for scheme in table1.SCHEMES:
        default = [runs[part, scheme].location_time for part in table1.PARTS]
        assert all(later is None or later > time
                   for later, time in zip(slow[scheme], default) if time is not None), \
            (scheme, slow)


@pytest.mark.parametrize('argv, words', [
    (['--gear-ratio', '-3'], '--gear-ratio must be in'),
    (['--close-voltage', 'nan'], '--close-voltage must be in'),
    (['--timeout', 'soon'], 'invalid float value'),
])
def test_bad_options_end_with_one_line_and_status_2(capsys, argv, words):
    with pytest.raises(SystemExit) as exit_info:
        table1.main(argv)
    assert exit_info.value.code == 2
    error = capsys.readouterr().err
    assert error.count('\n') == 1 and words in error
