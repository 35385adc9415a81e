"""What cmaplib reads and writes: streams of constrained points, maps, occupancy grids.

``stream`` the CSV stream of constrained points (Section 2); ``geojson`` the
map as GeoJSON, every parameter exact; ``compact`` the compact binary
encoding of a map; ``map_server`` ROS map_server grids (YAML + image), read
and written. Every file is written atomically (:mod:`cmaplib.atomic`).
"""
