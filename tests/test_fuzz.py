"""Bounded fuzzing: malformed worlds and streams give documented errors, never a crash."""

import json

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cmaplib import ConstraintIdentifier
from cmaplib.errors import InputError
from cmaplib.formats.stream import read_stream
from cmaplib.sim import configuration_space, load_world

FUZZ = settings(max_examples=150, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow,
                                                                          HealthCheck.function_scoped_fixture])

numbers = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**12, 10**12))
json_values = st.recursive(
    st.one_of(st.none(), st.booleans(), numbers, st.text(max_size=8)),
    lambda children: st.one_of(st.lists(children, max_size=4),
                               st.dictionaries(st.text(max_size=8), children, max_size=4)),
    max_leaves=20,
)
rings = st.lists(st.tuples(numbers, numbers).map(list), min_size=0, max_size=6)
geometries = st.one_of(
    st.builds(lambda r: {"type": "Polygon", "coordinates": [r + r[:1]]}, rings),
    st.builds(lambda r: {"type": "LineString", "coordinates": r}, rings),
    st.builds(lambda p: {"type": "Point", "coordinates": p}, st.tuples(numbers, numbers).map(list)),
    json_values,
)
features = st.builds(lambda role, geometry: {"type": "Feature", "properties": {"role": role}, "geometry": geometry},
                     st.sampled_from(["boundary", "obstacle", "start", "door", None]), geometries)
documents = st.one_of(
    st.builds(lambda f: {"type": "FeatureCollection", "features": f}, st.lists(features, max_size=5)),
    json_values,
)


@FUZZ
@given(documents)
def test_environment_files_fail_only_with_input_error(tmp_path, document):
    path = tmp_path / "fuzz.geojson"
    path.write_text(json.dumps(document))
    try:
        world = load_world(path)
        configuration_space(world, 0.5)
    except InputError as error:
        assert str(error).startswith(str(path)) and "\n" not in str(error)


@FUZZ
@given(st.text(alphabet="xy,0123456789.-+eEnaif \n;", max_size=200))
def test_stream_files_fail_only_with_input_error(tmp_path, text):
    path = tmp_path / "fuzz.csv"
    path.write_text(text)
    try:
        stream = read_stream(path)
    except InputError as error:
        assert str(error).startswith(str(path))
    else:
        assert np.all(np.isfinite(stream.points))
        ConstraintIdentifier().fit(stream.points, stream.directions, stream.paths)
