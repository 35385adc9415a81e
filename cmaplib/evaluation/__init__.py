"""How good a model is: coverage (Eq. 9-10), qual_num (Eq. 11), precision, bytes, and the ground truth.

``quality`` the 2-D measures and the reach of a building; ``quality3d`` the
car's coverage in (x, y, theta); ``ground_truth`` the model a known
assignment of the points gives and the coverage the points allow.
"""
