// Hexahedral mesh of a twisted block whose six sides are not planar, for
// tests/efg/mesh_particles.cc: its cells are neither parallelepipeds nor
// bounded by planar faces.
//   gmsh -3 -format msh41 twisted_hex.geo -o twisted_hex.msh
Point(1) = {0, 0, 0};
Point(2) = {1, 0, 0.15};
Point(3) = {1.2, 1, 0};
Point(4) = {0, 0.9, 0.25};
Point(5) = {0.1, 0, 1};
Point(6) = {1, 0.2, 1.15};
Point(7) = {1.1, 1.1, 0.85};
Point(8) = {-0.1, 1, 1};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Line(5) = {5, 6};
Line(6) = {6, 7};
Line(7) = {7, 8};
Line(8) = {8, 5};
Line(9) = {1, 5};
Line(10) = {2, 6};
Line(11) = {3, 7};
Line(12) = {4, 8};
Curve Loop(1) = {1, 2, 3, 4};
Surface(1) = {1};
Curve Loop(2) = {5, 6, 7, 8};
Surface(2) = {2};
Curve Loop(3) = {1, 10, -5, -9};
Surface(3) = {3};
Curve Loop(4) = {2, 11, -6, -10};
Surface(4) = {4};
Curve Loop(5) = {3, 12, -7, -11};
Surface(5) = {5};
Curve Loop(6) = {4, 9, -8, -12};
Surface(6) = {6};
Surface Loop(1) = {1, 2, 3, 4, 5, 6};
Volume(1) = {1};
Transfinite Curve{1:12} = 4;
Transfinite Surface{1:6};
Recombine Surface{1:6};
Transfinite Volume{1};
Physical Surface(1) = {1};
Physical Surface(2) = {2};
Physical Volume(1) = {1};
