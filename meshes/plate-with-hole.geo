// A square plate with a central circular hole, in hexahedra only: the
// worked example of doc/user-guide.md §11 (parameter_files/
// plate-with-hole-coupled.prm). SI units (m).
//
// The plate occupies 0 <= x, y <= W, 0 <= z <= T; the hole of radius R is
// centred at (W/2, W/2) and goes through the thickness. An O-grid of four
// blocks joins the hole to the four sides: each block is bounded by a
// quarter of the hole, two rays along the diagonals and one side of the
// plate, so Transfinite + Recombine make it quadrilaterals in the plane,
// and the extrusion in z with Layers and Recombine makes them hexahedra
// (no tetrahedra, prisms or pyramids, which the FE far field refuses).
//
// h is the ONELAB parameter "Parameters/h" (Spall: Geometry/Mesh/Mesh
// size): each side of the plate has Ceil(W / h) cells, so has each quarter
// of the hole (there the cells are pi R / (2 W) times smaller), the rays
// Ceil((W / sqrt(2) - R) / h) cells growing by the factor q from the hole
// outwards, and the thickness Ceil(T / h) layers. W, R, T and q are ONELAB
// parameters too (Geometry/Mesh/Parameters = W=0.4, R=0.04); the defaults
// are the plate of the example, 0.3 m x 0.3 m x 5 cm with a hole of 5 cm
// radius.
//
// Boundary ids (physical surfaces):
//   1 "x-" (x = 0), 2 "x+" (x = W), 3 "y-" (y = 0), 4 "y+" (y = W),
//   5 "hole", 6 "z-" (z = 0), 7 "z+" (z = T)
// Material: volume 1 "concrete".
DefineConstant[ h = {0.01, Min 0.001, Max 0.1, Name "Parameters/h"} ];
DefineConstant[ W = {0.3, Min 0.01, Max 10, Name "Parameters/W"} ];
DefineConstant[ R = {0.05, Min 0.001, Max 5, Name "Parameters/R"} ];
DefineConstant[ T = {0.05, Min 0.001, Max 10, Name "Parameters/T"} ];
DefineConstant[ q = {1.1, Min 1, Max 2, Name "Parameters/q"} ];
If (R >= 0.45 * W)
  Error("Parameters/R: the hole radius R = %g must be below 0.45 W = %g", R, 0.45 * W);
  Abort;
EndIf

// The 1e-6 keeps a length that is a whole number of h at that number.
n_t = Ceil(W / h - 1e-6);
n_r = Ceil((W / Sqrt(2) - R) / h - 1e-6);
n_z = Ceil(T / h - 1e-6);

c = W / 2;
d = R / Sqrt(2);
Point(1) = {c, c, 0};          // centre of the hole
Point(2) = {c + d, c + d, 0};  // on the hole, at 45, 135, 225, 315 degrees
Point(3) = {c - d, c + d, 0};
Point(4) = {c - d, c - d, 0};
Point(5) = {c + d, c - d, 0};
Point(6) = {W, W, 0};          // the corners, on the same diagonals
Point(7) = {0, W, 0};
Point(8) = {0, 0, 0};
Point(9) = {W, 0, 0};

// Quarters of the hole, counter-clockwise from 45 degrees.
Circle(1) = {2, 1, 3};
Circle(2) = {3, 1, 4};
Circle(3) = {4, 1, 5};
Circle(4) = {5, 1, 2};
// Sides of the plate: y = W, x = 0, y = 0, x = W.
Line(5) = {6, 7};
Line(6) = {7, 8};
Line(7) = {8, 9};
Line(8) = {9, 6};
// Rays from the hole to the corners.
Line(9) = {2, 6};
Line(10) = {3, 7};
Line(11) = {4, 8};
Line(12) = {5, 9};

// Each block: its side of the plate first (counter-clockwise), so that the
// extrusion's lateral surfaces come side, ray, hole, ray.
Curve Loop(1) = {5, -10, -1, 9};
Curve Loop(2) = {6, -11, -2, 10};
Curve Loop(3) = {7, -12, -3, 11};
Curve Loop(4) = {8, -9, -4, 12};
For k In {1:4}
  Plane Surface(k) = {k};
EndFor
Transfinite Curve{1:8} = n_t + 1;
Transfinite Curve{9:12} = n_r + 1 Using Progression q;
Transfinite Surface{1:4};
Recombine Surface{1:4};

sides[] = {};
holes[] = {};
tops[] = {};
volumes[] = {};
For k In {1:4}
  out[] = Extrude {0, 0, T} { Surface{k}; Layers{n_z}; Recombine; };
  tops[] += out[0];
  volumes[] += out[1];
  sides[] += out[2];
  holes[] += out[4];
EndFor

Physical Volume("concrete", 1) = {volumes[]};
Physical Surface("x-", 1) = {sides[1]};
Physical Surface("x+", 2) = {sides[3]};
Physical Surface("y-", 3) = {sides[2]};
Physical Surface("y+", 4) = {sides[0]};
Physical Surface("hole", 5) = {holes[]};
Physical Surface("z-", 6) = {1:4};
Physical Surface("z+", 7) = {tops[]};
