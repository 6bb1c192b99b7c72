"""
Imports run one way: no module imports a module of a higher layer.

The layers, lowest first (a module may import its own layer and the ones below):

0. utilities: where the package's files are, how documents and arguments are read
1. theory/: the paper's formulas (numpy only)
2. the hardware interface and the neutral data types every layer shares (parts, the paper's
   numbers, the contact arrays and their merging, the DC-motor model, the backend registry)
3. backends: sim/ (the pybullet engine: backend, scene, drive, part, faults, render, model and
   URDF, the RoboClaw emulator) and the rest of hardware/ (the designs' configuration and reach,
   the RoboClaw, the fake)
4. locating/: contacts or the motor model -> supports -> locating state, the stage machine
5. control/: the grasp executor, the driver loop, its clock, modes, requests and stall rule
6. experiments/ (in-process runs on a backend: simulated grasps, Table I, sweeps,
   validations) and plots/ (every picture)
7. ros/ and nodes/: conversions, clients, the nodes
8. cli/: the command line

Every import counts, also one inside a function, and so does a start of a package module in a
child process (``[sys.executable, '-m', 'adaptive_gripper.cli.main', ...]``, or the
``adaptive-gripper`` command: the command line). Importing rclpy or the interface messages is
ROS: below layer 7 a module may do neither.

A name is imported from the module that defines it, not through one that only imports it
(no re-export shims), except from a facade that docs/CONTRACT.md declares public.
"""

import ast
from pathlib import Path

import pytest

TOP = Path(__file__).resolve().parents[1]
PACKAGE = TOP / 'adaptive_gripper'

# Module name prefixes (relative to the package) and their layer; the longest prefix decides.
LAYERS = {
    'files': 0, 'documents': 0, 'arguments': 0, 'signals': 0,
    'theory': 1,
    'hardware.interface': 2, 'hardware.contacts': 2, 'hardware.registry': 2, 'hardware.motor': 2,
    'parts': 2, 'paper': 2,
    'hardware': 3, 'sim': 3,
    'locating': 4,
    'control': 5,
    'experiments': 6, 'plots': 6,
    'ros': 7, 'nodes': 7,
    'cli': 8,
}
ROS_LAYER = LAYERS['ros']
ROS_IMPORTS = ('rclpy', 'adaptive_gripper_interfaces', 'rcl_interfaces', 'std_msgs',
               'geometry_msgs', 'sensor_msgs', 'diagnostic_msgs', 'visualization_msgs',
               'rosgraph_msgs', 'std_srvs', 'builtin_interfaces', 'action_msgs')

#: Modules that gather other modules' names for users (declared in docs/CONTRACT.md).
FACADES = {'theory.rigid_jaw'}
#: The command line's executable: a child process that runs it runs cli.main.
COMMAND = 'adaptive-gripper'

# Known violations, each a (module, imported module) pair.
ALLOWED: set = set()
# Subpackages that import each other (a cycle between two folders).
ALLOWED_CYCLES: set = set()


def module_name(path: Path) -> str:
    """Return the module name of a file under the package, relative to it ('' for the top)."""
    parts = path.relative_to(PACKAGE).with_suffix('').parts
    if parts[-1] == '__init__':
        parts = parts[:-1]
    return '.'.join(parts)


MODULES = {module_name(path): path for path in sorted(PACKAGE.rglob('*.py'))}


def layer(module: str) -> 'int | None':
    """Return the layer of a module (None for the package's own ``__init__`` files)."""
    for length in range(module.count('.') + 1, 0, -1):
        prefix = '.'.join(module.split('.')[:length])
        if prefix in LAYERS:
            return LAYERS[prefix]
    return None


def imports(module: str) -> 'tuple[set[str], set[str]]':
    """Return the package modules and the top-level outside packages ``module`` imports."""
    tree = ast.parse(MODULES[module].read_text(), str(MODULES[module]))
    inside: set = set()
    outside: set = set()
    package = module if MODULES[module].name == '__init__.py' else module.rpartition('.')[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split('.') if package else []
                base = base[:len(base) - node.level + 1]
                tail = [node.module] if node.module else []
                source = '.'.join(['adaptive_gripper', *base, *tail])
            else:
                source = node.module
            # ``from adaptive_gripper.x import y`` imports the module x.y when there is one
            names = [f'{source}.{alias.name}' if module_name_of(f'{source}.{alias.name}')
                     else source for alias in node.names]
        elif isinstance(node, ast.Constant) and isinstance(node.value, str):
            # A child process of a package module (python -m adaptive_gripper.x) or of the
            # command line: the module runs it as surely as it would import it.
            if node.value == COMMAND:
                names = ['adaptive_gripper.cli.main']
            elif module_name_of(node.value) and node.value != 'adaptive_gripper':
                names = [node.value]
            else:
                continue
        else:
            continue
        for name in names:
            if name == 'adaptive_gripper' or name.startswith('adaptive_gripper.'):
                inside.add(module_name_of(name) or name[len('adaptive_gripper.'):])
            else:
                outside.add(name.split('.')[0])
    inside.discard('')
    return inside, outside


def module_name_of(dotted: str) -> 'str | None':
    """Return the package-relative name of ``dotted`` if it is a module of the package."""
    if dotted == 'adaptive_gripper':
        return ''
    name = dotted[len('adaptive_gripper.'):] if dotted.startswith('adaptive_gripper.') else None
    return name if name in MODULES else None


def test_every_module_has_a_layer() -> None:
    missing = [module for module in MODULES if module and layer(module) is None
               and not MODULES[module].name == '__init__.py']
    assert not missing, f'give these modules a layer in LAYERS: {missing}'


def test_no_module_imports_a_higher_layer() -> None:
    upward = []
    for module in MODULES:
        own = layer(module)
        if own is None:
            continue
        inside, _ = imports(module)
        for imported in sorted(inside):
            other = layer(imported)
            if other is not None and other > own and (module, imported) not in ALLOWED:
                upward.append(f'{module} (layer {own}) imports {imported} (layer {other})')
    assert not upward, '\n'.join(upward)


def test_every_allowed_violation_still_exists() -> None:
    # An entry the code no longer needs is removed, so that it cannot hide a new import.
    for module, imported in ALLOWED:
        assert imported in imports(module)[0], (module, imported)
        assert layer(imported) > layer(module), (module, imported)


def test_no_module_below_ros_imports_ros() -> None:
    found = []
    for module in MODULES:
        own = layer(module)
        if own is not None and own < ROS_LAYER:
            used = imports(module)[1] & set(ROS_IMPORTS)
            if used:
                found.append(f'{module} imports {sorted(used)}')
    assert not found, '\n'.join(found)


def test_no_two_subpackages_import_each_other() -> None:
    edges = set()
    for module in MODULES:
        for imported in imports(module)[0]:
            source, target = module.split('.')[0], imported.split('.')[0]
            if source != target and '.' in module and '.' in imported:
                edges.add((source, target))
    cycles = {frozenset(edge) for edge in edges if edge[::-1] in edges}
    assert cycles <= ALLOWED_CYCLES, sorted(map(sorted, cycles - ALLOWED_CYCLES))
    assert ALLOWED_CYCLES <= cycles, 'remove the allowed cycle that no longer exists'


def definitions(module: str) -> 'tuple[set[str], dict[str, str]]':
    """Return the names ``module`` defines at its top level, and those it imports (-> from)."""
    tree = ast.parse(MODULES[module].read_text())
    defined: set = set()
    imported: dict = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            defined.add(node.name)
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            defined |= {name.id for target in targets for name in ast.walk(target)
                        if isinstance(name, ast.Name)}
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            imported.update({alias.asname or alias.name: node.module for alias in node.names})
    return defined, imported


def shim_imports(path: Path) -> list[str]:
    """Return the names ``path`` imports from a package module that does not define them."""
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if not (isinstance(node, ast.ImportFrom) and node.module and not node.level):
            continue
        source = module_name_of(node.module)
        if not source or source in FACADES:
            continue
        defined, imported = definitions(source)
        for alias in node.names:
            if (alias.name not in defined and alias.name in imported
                    and not module_name_of(f'{node.module}.{alias.name}')):
                found.append(f'{path.relative_to(TOP)}: {alias.name} from {node.module} '
                             f'(defined in {imported[alias.name]})')
    return found


def test_every_name_is_imported_from_its_defining_module() -> None:
    paths = [*MODULES.values(), *sorted((TOP / 'test').glob('*.py')),
             *sorted((TOP / 'bench').glob('*.py'))]
    found = [line for path in paths for line in shim_imports(path)]
    assert not found, '\n'.join(found)


def test_a_facade_defines_nothing_and_is_declared() -> None:
    contract = (TOP / 'docs' / 'CONTRACT.md').read_text()
    for facade in FACADES:
        defined, imported = definitions(facade)
        assert not defined - {'__all__'}, (facade, defined)
        assert f'adaptive_gripper.{facade}' in contract, facade


@pytest.mark.parametrize(('source', 'expected'), [
    ('from adaptive_gripper.control.grasp import GraspConfig\n', {'control.grasp'}),
    ("run([sys.executable, '-m', 'adaptive_gripper.cli.main', 'sweep'])\n", {'cli.main'}),
    ("Popen(['adaptive-gripper', 'bringup'])\n", {'cli.main'}),
    ('from adaptive_gripper import paper\n', {'paper'}),
    ('from ..locating import observer\n', {'locating.observer'}),
    ('def f():\n    import adaptive_gripper.nodes.driver\n', {'nodes.driver'}),
])
def test_the_import_reader_sees_every_form(tmp_path, monkeypatch, source, expected) -> None:
    probe = tmp_path / 'probe.py'
    probe.write_text(source)
    monkeypatch.setitem(MODULES, 'hardware.probe', probe)
    assert imports('hardware.probe')[0] == expected
