// A 2D beam [0, L] x [0, B] (0.4 x 0.08 m) with a graded mesh: uniform
// cells of size h in the middle block x0 <= x <= x1 (transfinite, where a
// coupled scene's EFG zone and overlap band lie), unstructured
// quadrilaterals (Frontal-Delaunay, Blossom recombination) in the two end
// blocks, growing from h at the middle block to q h at the beam's ends.
// The far field of parameter_files/free-vibration-coupled-graded.prm, the
// subcycling scene (Time/Subcycling). SI units (m). Quadrilaterals only.
//
// h and q are the ONELAB parameters "Parameters/h" and "Parameters/q"
// (Spall sets h from Geometry/Mesh/Mesh size). The end blocks' cells are
// larger than h by design, so the file raises Mesh.MeshSizeMax, which Spall
// sets to the mesh size, to q h.
//
// Physical groups: surface 1 "concrete" (no boundary ids: the beam is free).
DefineConstant[ h = {0.01, Min 0.0005, Max 0.1, Name "Parameters/h"} ];
DefineConstant[ q = {4, Min 1, Max 20, Name "Parameters/q"} ];
L = 0.4; B = 0.08; x0 = 0.1; x1 = 0.3;
If (!(q >= 1))
  Error("Parameters/q: the growth to the ends must be >= 1, got %g", q);
EndIf
H = q * h;
Point(1) = {0, 0, 0, H};
Point(2) = {x0, 0, 0, h};
Point(3) = {x1, 0, 0, h};
Point(4) = {L, 0, 0, H};
Point(5) = {L, B, 0, H};
Point(6) = {x1, B, 0, h};
Point(7) = {x0, B, 0, h};
Point(8) = {0, B, 0, H};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 5};
Line(5) = {5, 6}; Line(6) = {6, 7}; Line(7) = {7, 8}; Line(8) = {8, 1};
Line(9) = {2, 7}; Line(10) = {3, 6};
Curve Loop(1) = {1, 9, 7, 8};
Curve Loop(2) = {2, 10, 6, -9};
Curve Loop(3) = {3, 4, 5, -10};
Plane Surface(1) = {1};
Plane Surface(2) = {2};
Plane Surface(3) = {3};
// The 1e-6 keeps a length that is a whole number of h at that many cells.
n_m = Ceil((x1 - x0) / h - 1e-6);
n_y = Ceil(B / h - 1e-6);
Transfinite Curve{2, 6} = n_m + 1;
Transfinite Curve{9, 10} = n_y + 1;
Transfinite Surface{2};
Recombine Surface{1, 2, 3};
Mesh.MeshSizeMax = H;
Mesh.Algorithm = 6;
Mesh.RecombinationAlgorithm = 1;

Physical Surface("concrete", 1) = {1, 2, 3};
