"""The package layout (docs/architecture.md): imports go one way, between folders and modules.

Read from the source with ast, so a lazy import inside a function counts as much as one at
the top of the module.
"""

import ast
from collections import defaultdict

from conftest import REPO_ROOT

PACKAGES = ('walker_sim', 'cpg_controller', 'gait_supervisor', 'cpg_walker')
CORES = ('walker_sim', 'cpg_controller', 'gait_supervisor')
#: What a core may import of cpg_walker: the shared helpers (YAML reading, errors).
CORE_MAY_IMPORT = ('cpg_walker.common',)
ROS_PACKAGES = ('rclpy', 'rosidl_runtime_py', 'builtin_interfaces', 'std_msgs', 'sensor_msgs',
                'nav_msgs', 'geometry_msgs', 'diagnostic_msgs', 'rosgraph_msgs',
                'visualization_msgs', 'rcl_interfaces')
#: The places of the ROS side: every module that imports rclpy is under one of these.
RCLPY_PLACES = ('cpg_walker/nodes/', 'cpg_walker/ros/', 'cpg_walker/bringup/run.py')
NODE_FILE_LINES = 300   # a node file is wiring only


def modules():
    """Dotted module name -> path, for every module of the packages."""
    found = {}
    for package in PACKAGES:
        for path in sorted((REPO_ROOT / package).rglob('*.py')):
            parts = list(path.relative_to(REPO_ROOT).with_suffix('').parts)
            if parts[-1] == '__init__':
                parts = parts[:-1]
            found['.'.join(parts)] = path
    return found


MODULES = modules()


def imported_names(path, module):
    """Every absolute dotted name a module imports (relative imports resolved)."""
    package = module if path.name == '__init__.py' else module.rpartition('.')[0]
    names = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ''
            if node.level:
                parts = package.split('.')[:len(package.split('.')) - node.level + 1]
                base = '.'.join(parts + ([base] if base else []))
            names += [base] + [f'{base}.{alias.name}' for alias in node.names]
    return names


def resolve(name):
    """The module of the packages a dotted name lies in, or None."""
    while name and name not in MODULES:
        name = name.rpartition('.')[0]
    return name or None


def graph():
    """Module -> the modules of the packages it imports."""
    edges = defaultdict(set)
    for module, path in MODULES.items():
        for name in imported_names(path, module):
            target = resolve(name) if name.split('.')[0] in PACKAGES else None
            if target and target != module and not module.startswith(target + '.'):
                edges[module].add(target)
    return edges


def folder(module):
    return str(MODULES[module].parent.relative_to(REPO_ROOT))


def cycles(edges):
    """The strongly connected components with more than one member (Tarjan)."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(set(edges) | {w for targets in edges.values() for w in targets}):
        if v not in index:
            visit(v)
    return found


def test_the_graph_is_read():
    edges = graph()
    assert 'cpg_walker.loop.closed_loop' in edges
    assert 'walker_sim.simulator' in edges['cpg_walker.loop.closed_loop']
    assert cycles({'a': {'b'}, 'b': {'a'}, 'c': {'a'}}) == [['a', 'b']]


def test_no_import_circle_between_modules():
    assert cycles(graph()) == []


def test_no_two_folders_import_each_other():
    arrows = {(folder(a), folder(b)) for a, targets in graph().items() for b in targets
              if folder(a) != folder(b)}
    both_ways = sorted({tuple(sorted(pair)) for pair in arrows if pair[::-1] in arrows})
    assert both_ways == []


def test_the_cores_import_no_ros_and_only_the_shared_helpers():
    for module, path in MODULES.items():
        if not module.startswith(CORES):
            continue
        for name in imported_names(path, module):
            top = name.split('.')[0]
            assert top not in ROS_PACKAGES, f'{module} imports {name}'
            if top == 'cpg_walker':
                assert name.startswith(CORE_MAY_IMPORT), f'{module} imports {name}'


def test_rclpy_is_imported_only_on_the_ros_side():
    outside = []
    for module, path in MODULES.items():
        if any(name.split('.')[0] == 'rclpy' for name in imported_names(path, module)):
            relative = str(path.relative_to(REPO_ROOT))
            if not relative.startswith(RCLPY_PLACES):
                outside.append(relative)
    assert outside == []


def test_node_files_are_wiring():
    long = {str(path.relative_to(REPO_ROOT)): n for path in
            (REPO_ROOT / 'cpg_walker' / 'nodes').glob('*.py')
            if (n := len(path.read_text().splitlines())) > NODE_FILE_LINES}
    assert long == {}
