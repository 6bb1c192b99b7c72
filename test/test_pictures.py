"""
The docs' pictures match the code.

Every picture is listed with the numbers it shows, and those numbers are what the code gives
now (``bench/pictures.py`` regenerates both).
"""

import csv
import importlib.util
import json
from pathlib import Path

from adaptive_gripper.experiments.sweep_spec import expand, load_spec
import pytest

ROOT = Path(__file__).resolve().parents[1]
MANIFEST = json.loads((ROOT / 'docs' / 'pictures.json').read_text())
HINT = 'the picture no longer matches the code: run .venv/bin/python bench/pictures.py'


def bench() -> object:
    """Return bench/pictures.py as a module (it computes the numbers the test compares)."""
    spec = importlib.util.spec_from_file_location('pictures', ROOT / 'bench' / 'pictures.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def entries(prefix: str) -> dict:
    """Return the manifest's entries whose path starts with ``prefix``."""
    return {path: entry for path, entry in MANIFEST.items() if path.startswith(prefix)}


def test_every_picture_of_the_docs_is_in_the_manifest_and_exists():
    pictures = {str(path.relative_to(ROOT)) for path in (ROOT / 'docs').rglob('*.png')}
    assert pictures == set(MANIFEST), (pictures ^ set(MANIFEST), HINT)


def test_the_theory_figures_show_the_analysis_of_today():
    pictures = bench()
    for path, entry in entries('docs/theory').items():
        source = 'rigid_jaw_large.yaml' if 'rigid_jaw_large' in path else None
        params = str(ROOT / 'docs' / 'theory' / source) if source else None
        assert entry['numbers'] == pictures.theory_numbers(params), (path, HINT)


@pytest.mark.slow
def test_fig10_and_the_timelines_show_todays_grasps():
    pictures = bench()
    fig10 = MANIFEST['docs/sim/fig10.png']['numbers']['location_time']
    assert fig10 == pictures.fig10_times(), HINT
    today = pictures.timeline_numbers()
    for path, entry in entries('docs/ros/timelines').items():
        assert entry['numbers'] == today[Path(path).stem], (path, HINT)


def test_a_failed_timeline_names_its_error_and_has_no_location_time():
    for path, entry in entries('docs/ros/timelines').items():
        numbers = entry['numbers']
        if numbers['success']:
            assert numbers['error'] == '' and numbers['location_time'] > 0.0, path
        else:
            assert numbers['error'] and numbers['location_time'] is None, path


def test_the_sweep_pictures_show_their_csvs():
    pictures = bench()
    for name in ('design_study', 'envelope'):
        entry = MANIFEST[f'docs/sim/{name}.png']
        assert entry['numbers'] == pictures.sweep_numbers(ROOT / 'docs' / 'sim' / f'{name}.csv'), (
            name, HINT)
    entry = MANIFEST['docs/sim/stop_signal.png']
    assert entry['numbers'] == pictures.stop_signal_numbers(
        ROOT / 'docs' / 'sim' / 'stop_signal.csv'), ('stop_signal', HINT)
    for path, entry in entries('docs/sim/rigid_area').items():
        suffix = path[len('docs/sim/rigid_area_agreement'):-len('.png')]
        if 'location_time' in path:
            suffix = ''
        csv = ROOT / 'docs' / 'sim' / f'rigid_area{suffix}.csv'
        spec = ROOT / 'config' / 'sweeps' / f'rigid_area{suffix}.yaml'
        assert entry['numbers'] == pictures.rigid_numbers(csv, spec), (path, HINT)


def test_the_optimisation_pictures_show_its_trials():
    pictures = bench()
    for _, out in pictures.OPTIMISATIONS:
        for name in ('history', 'pareto'):
            entry = MANIFEST[f'{out}/{name}.png']
            assert entry['numbers'] == pictures.optimize_numbers(ROOT / out / 'trials.csv'), (
                out, name, HINT)


def test_a_record_of_other_settings_is_reported_not_rerun(tmp_path, monkeypatch, capsys):
    pictures = bench()
    folder = tmp_path / 'optimize_table1'
    folder.mkdir()
    (folder / 'study.json').write_text('{"identity": "0123456789abcdef"}\n')

    def refuse(*args, **kwargs):
        raise AssertionError(f'ran {args}')

    monkeypatch.setattr(pictures, 'OPTIMISATIONS',
                        (('config/optimize/table1_held.yaml', str(folder)),))
    monkeypatch.setattr('subprocess.run', refuse)
    assert pictures.optimize(1) == {}
    err = capsys.readouterr().err
    assert f'{folder} was made with another specification or other engine/design settings: ' \
           'not rerun' in err
    assert sorted(path.name for path in folder.iterdir()) == ['study.json']


@pytest.mark.parametrize('spec_name, csv_name', [
    ('adaptive_design', 'design_study'), ('adaptive_envelope', 'envelope'),
    ('stop_signal', 'stop_signal'), ('rigid_area', 'rigid_area'),
    ('rigid_area_psi_max', 'rigid_area_psi_max'), ('rigid_area_yaw15', 'rigid_area_yaw15')])
def test_the_sweep_csvs_are_of_todays_settings(spec_name, csv_name):
    # Every row's key is a point of today's engine and design files: a resume runs nothing.
    keys = {point['key'] for point in expand(load_spec(
        ROOT / 'config' / 'sweeps' / f'{spec_name}.yaml'))}
    with open(ROOT / 'docs' / 'sim' / f'{csv_name}.csv', newline='') as stream:
        assert {row['key'] for row in csv.DictReader(stream)} == keys, (csv_name, HINT)
