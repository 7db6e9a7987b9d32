// Structured hexahedral mesh of [0,1] x [0,1] x [0,0.4] in two blocks, for
// tests/efg/mesh_particles.cc. Cells are boxes (graded in y).
//   gmsh -3 -format msh41 box_hex.geo -o box_hex.msh
// Physical volumes: 3 (x < 0.5), 4 (x > 0.5). Physical surfaces: 1 (x = 0),
// 2 (x = 1), 5 (z = 0); the other faces have none (boundary id 0).
Point(1) = {0, 0, 0};
Point(2) = {0.5, 0, 0};
Point(3) = {1, 0, 0};
Point(4) = {0, 1, 0};
Point(5) = {0.5, 1, 0};
Point(6) = {1, 1, 0};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {4, 5};
Line(4) = {5, 6};
Line(5) = {1, 4};
Line(6) = {2, 5};
Line(7) = {3, 6};
Curve Loop(1) = {1, 6, -3, -5};
Plane Surface(1) = {1};
Curve Loop(2) = {2, 7, -4, -6};
Plane Surface(2) = {2};
Transfinite Curve{1, 2, 3, 4} = 3;
Transfinite Curve{5, 6, 7} = 4 Using Progression 1.4;
Transfinite Surface{1, 2};
Recombine Surface{1, 2};
e[] = Extrude {0, 0, 0.4} { Surface{1, 2}; Layers{2}; Recombine; };
eps = 1e-6;
Physical Volume(3) = Volume In BoundingBox{-eps, -eps, -eps, 0.5 + eps, 1 + eps, 0.4 + eps};
Physical Volume(4) = Volume In BoundingBox{0.5 - eps, -eps, -eps, 1 + eps, 1 + eps, 0.4 + eps};
Physical Surface(1) = Surface In BoundingBox{-eps, -eps, -eps, eps, 1 + eps, 0.4 + eps};
Physical Surface(2) = Surface In BoundingBox{1 - eps, -eps, -eps, 1 + eps, 1 + eps, 0.4 + eps};
Physical Surface(5) = {1, 2};
