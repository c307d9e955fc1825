"""Random and mutated inputs for the property-based tests of every reader of user input (issue 13): the floor
plan loaders, the robot configuration, the place graph reader and the task language's parser. Each input
either loads (and then validates) or raises the project's own error; nothing else escapes."""

import copy

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from vgnav.errors import VgnavError

SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                              HealthCheck.too_slow])


scalars = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(allow_nan=True),
                    st.text(max_size=8), st.sampled_from(["m", "D1", "door", "Polygon", "exterior", ".nan"]))


values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=5),
                                                       st.dictionaries(st.text(max_size=6), inner, max_size=4)),
                      max_leaves=20)


def paths(obj, prefix=()):
    """Every (path, value) in a nested structure of dicts and lists."""
    yield prefix, obj
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from paths(v, prefix + (k,))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from paths(v, prefix + (i,))


def mutated(base, data):
    """``base`` with one value somewhere in it replaced by a random one (or a key dropped)."""
    out = copy.deepcopy(base)
    where = data.draw(st.sampled_from(list(paths(out))[1:]), label="where")[0]
    parent = out
    for k in where[:-1]:
        parent = parent[k]
    if data.draw(st.booleans(), label="drop") and isinstance(parent, dict):
        del parent[where[-1]]
    else:
        parent[where[-1]] = data.draw(values, label="value")
    return out


def loads_or_refuses(fn, *args, error=VgnavError):
    try:
        result = fn(*args)
    except error as err:
        assert str(err) and "\n" not in str(err) and len(str(err)) <= 600
        return None
    return result
