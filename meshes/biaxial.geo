// Biaxial specimen, width 1 m x height 2 m, quadrilateral mesh (deal.II needs quads).
// gmsh -2 -format msh2 biaxial.geo -o biaxial.msh
// Boundary ids are assigned by cosmic from the geometry (left 0, right 1, bottom 2, top 3);
// the physical tags below are for gmsh users only.
W = 1.0; H = 2.0; nx = 8; ny = 16;
Point(1) = {0, 0, 0}; Point(2) = {W, 0, 0}; Point(3) = {W, H, 0}; Point(4) = {0, H, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Curve{1, 3} = nx + 1; Transfinite Curve{2, 4} = ny + 1;
Transfinite Surface{1};
Recombine Surface{1};
Physical Curve("bottom", 3) = {1}; Physical Curve("right", 2) = {2};
Physical Curve("top", 4) = {3}; Physical Curve("left", 1) = {4};
Physical Surface("specimen", 1) = {1};
