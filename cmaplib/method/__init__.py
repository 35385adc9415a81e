"""The paper's method (Sections 3-5): primitives, the model of Eq. (4), the operations, the argmin of Eq. (7).

``primitives`` holds the constraint primitives (line, arc and cubic segments,
planar polygons) and their arithmetic; ``model`` the model G(n) and f_err;
``operations`` the operations of Tables 1 and 2 as data; ``scoring`` the
scorers of the candidate models (literal and compiled); ``neighbours`` and
``grid_index`` the closest-primitive queries; ``identify`` the identifier;
``periodic`` theta's period (Section 5.3); ``alpha`` Eq. (8); ``refine`` the
refinement beyond the paper. Nothing here knows of worlds, files or studies.
"""
