// A cylinder of hexahedra for tests/fe/pressure_resultant.cc: radius 0.1 m,
// length 0.1 m along z, the disk meshed with quadrilaterals only
// (subdivision) and extruded in 5 layers. Physical groups (Spall's ids):
// surface 1 the lateral surface, 2 the base z = 0, 3 the top z = 0.1.
DefineConstant[ h = {0.04, Min 0.005, Max 0.1, Name "Parameters/h"} ];
R = 0.1;
L = 0.1;
Point(1) = {0, 0, 0, h};
Point(2) = {R, 0, 0, h};
Point(3) = {0, R, 0, h};
Point(4) = {-R, 0, 0, h};
Point(5) = {0, -R, 0, h};
Circle(1) = {2, 1, 3};
Circle(2) = {3, 1, 4};
Circle(3) = {4, 1, 5};
Circle(4) = {5, 1, 2};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Mesh.RecombineAll = 1;
Mesh.SubdivisionAlgorithm = 1;
Recombine Surface {1};
out[] = Extrude {0, 0, L} { Surface{1}; Layers{5}; Recombine; };
Physical Surface(1) = {out[2], out[3], out[4], out[5]};
Physical Surface(2) = {1};
Physical Surface(3) = {out[0]};
Physical Volume(1) = {out[1]};
