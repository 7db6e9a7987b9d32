#!/usr/bin/env python3
"""Fail when the subsystem folders of Spall include each other in a cycle.

Data flows one way (doc/architecture.md): a folder of include/spall/ and
source/ may include headers of the folders below it, never of one above.
This reads every #include <spall/<folder>/...> of include/spall/<folder>/
and source/<folder>/, builds the graph folder -> included folder, and exits
1 naming every cycle it finds (and 0 printing the folders in dependency
order otherwise).

  python3 tests/layout/check_include_layers.py SOURCE_DIR
  python3 tests/layout/check_include_layers.py --self-test

--self-test writes a small tree with a cycle (a -> b -> c -> a) and one
without, and checks that the first fails and the second passes, so that this
check cannot pass by reading nothing.
"""
import os, re, sys, tempfile

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]spall/([A-Za-z_0-9]+)/', re.M)


def include_graph(root):
    """folder -> {folder it includes}, and the number of files read."""
    graph, n_files = {}, 0
    for top in (os.path.join(root, 'include', 'spall'), os.path.join(root, 'source')):
        if not os.path.isdir(top):
            continue
        for folder in sorted(os.listdir(top)):
            path = os.path.join(top, folder)
            if not os.path.isdir(path):
                continue
            deps = graph.setdefault(folder, set())
            for base, _, files in os.walk(path):
                for f in files:
                    if not f.endswith(('.h', '.cc')):
                        continue
                    n_files += 1
                    with open(os.path.join(base, f), encoding='utf-8') as text:
                        for used in INCLUDE.findall(text.read()):
                            if used != folder:
                                deps.add(used)
    return graph, n_files


def cycles(graph):
    """The strongly connected components with more than one folder."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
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

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def order(graph):
    """Folders with their dependencies first (graph must be acyclic)."""
    done, result = set(), []

    def visit(v):
        if v in done:
            return
        done.add(v)
        for w in sorted(graph.get(v, ())):
            visit(w)
        result.append(v)

    for v in sorted(graph):
        visit(v)
    return result


def check(root, quiet=False):
    graph, n_files = include_graph(root)
    if n_files == 0:
        print('check_include_layers: no sources under %s' % root)
        return 1
    found = cycles(graph)
    for component in found:
        edges = ['%s -> %s' % (a, b) for a in component
                 for b in sorted(graph[a]) if b in component]
        print('include cycle between %s: %s' % (', '.join(component),
                                                '; '.join(edges)))
    if found:
        return 1
    if not quiet:
        print('%d files, %d folders, no include cycle; from the bottom up:'
              % (n_files, len(graph)))
        for folder in order(graph):
            print('  %-12s uses %s' % (folder, ', '.join(sorted(graph[folder])) or '-'))
    return 0


def self_test():
    def tree(edges):
        root = tempfile.mkdtemp(prefix='spall-layers-')
        for a, b in edges:
            d = os.path.join(root, 'source', a)
            os.makedirs(d, exist_ok=True)
            with open(os.path.join(d, 'x.cc'), 'a') as f:
                f.write('#include <spall/%s/y.h>\n' % b)
        return root
    if check(tree([('a', 'b'), ('b', 'c'), ('c', 'a')]), quiet=True) != 1:
        print('self-test: a cycle was not found')
        return 1
    if check(tree([('a', 'b'), ('b', 'c'), ('a', 'c')]), quiet=True) != 0:
        print('self-test: an acyclic tree was refused')
        return 1
    print('self-test passed')
    return 0


if __name__ == '__main__':
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sys.exit(self_test() if sys.argv[1] == '--self-test' else check(sys.argv[1]))
