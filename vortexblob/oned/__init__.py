"""The paper's 1D studies (Sections 5, 6 and 7): the meshes of Table 2, the operator
errors of Tables 4-5, the initial-value problems of Section 6.3 and the C1 Gaussians
of Section 7, on the 2D solver's kernels and operators.

`vortexblob paper1d --out DIR` runs them all (`report.run`).
"""
