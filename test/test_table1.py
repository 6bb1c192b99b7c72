"""Table I in simulation: the drive options change the drive, bad values are refused."""

from adaptive_gripper.sim import table1
import pytest


def simulated_rows(text: str) -> dict:
    """Return the printed simulated times, {scheme: [T1, T2, C, P]}."""
    rows = {}
    for line in text.splitlines():
        if line.startswith('simulation, '):
            words = line.split()
            rows[words[1]] = [float(value) for value in words[2:6]]
    return rows


def test_a_slower_drive_locates_every_part_later(capsys):
    assert table1.main(['--close-voltage', '6']) == 0
    printed = capsys.readouterr().out
    assert printed.startswith('drive: 6 V closing, gear ratio 750')
    slow = simulated_rows(printed)
    runs = table1.run_table()
    for scheme in table1.SCHEMES:
        default = [runs[part, scheme].location_time for part in table1.PARTS]
        assert all(later > time for later, time in zip(slow[scheme], default)), (scheme, slow)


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
